"""Creep forces for the nonlinear curving model: the ``[creep] law`` of the case, per contact.

Forces come from :func:`railcli.creep.laws.creep_forces` (thesis eq 2.4 signs: linear
Fx = −f11 ξx, Fy = −f22 ξy − f23 φ, Mz = f23 ξy − f33 φ).  The coefficients follow the normal
load of each contact: eqs 2.19-2.22 for given coefficients, Hertz + Kalker at that load for
``[creep] from = "hertz"`` (:func:`railcli.creep.coefficients.coefficients_from_case`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from railcli.creep.laws import creep_forces

if TYPE_CHECKING:  # pragma: no cover
    from railcli.case.schema import Case


@dataclass(frozen=True)
class CreepSetup:
    """Law, friction and the case the load-dependent coefficients come from."""

    law: str
    mu: float
    case: Case
    polach: Any = None
    fastsim: Any = None

    @classmethod
    def from_case(cls, case: Case) -> CreepSetup:
        cr = case.creep
        return cls(law=cr.law, mu=cr.mu, case=case, polach=cr.polach, fastsim=cr.fastsim)

    def coefficients(self, N: np.ndarray) -> tuple[np.ndarray, ...]:
        """(f11, f22, f23, f33) at the loads N (eqs 2.19-2.22 or Hertz/Kalker)."""
        from railcli.creep.coefficients import coefficients_from_case

        f = coefficients_from_case(self.case, np.maximum(N, 0.0))
        return tuple(np.asarray(v, float) for v in f)

    def ellipse(self, N: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        from railcli.creep.coefficients import ellipse_from_case

        a, b = ellipse_from_case(self.case, np.maximum(N, 0.0))
        return np.asarray(a, float), np.asarray(b, float)


def contact_forces(
    cs: CreepSetup, xi_x: np.ndarray, xi_y: np.ndarray, spin: np.ndarray, N: np.ndarray,
    f11_factor: np.ndarray | float = 1.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Fx, Fy, Mz) in the contact frame for arrays of contacts (broadcast together)."""
    Np = np.maximum(N, 0.0)
    f11, f22, f23, f33 = cs.coefficients(Np)
    f11 = f11 * f11_factor
    kw: dict[str, Any] = {}
    if cs.law in ("polach", "fastsim"):
        a, b = cs.ellipse(Np)
        kw.update(a=a, b=b, polach=cs.polach, fastsim=cs.fastsim)
    res = creep_forces(
        cs.law, xi_x, xi_y, spin, N=Np, mu=cs.mu, f11=f11, f22=f22, f23=f23, f33=f33, **kw
    )
    return res.Fx, res.Fy, res.Mz

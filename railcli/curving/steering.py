"""Perfect steering of the unsymmetric-suspension (US) truck, thesis §4.2.2.

With no cant deficiency and linear creep, both wheelsets of the 4-DOF truck are radial (ψ_1 =
−b/R, zero lateral creepage) when the unsymmetric parameter equals (eq 4.6)

    a_ps = K_b r_o / (f11 a λ),

independent of the curve radius.  Written with the trailing-axle stiffness K_x2 (eqs 3.5(a), 3.6)
this is eq 4.7, *corrected*: the thesis prints f33 where f11 belongs,

    a_ps = b K_x2 d_p² r_o / (b f11 a λ + K_x2 r_o d_p²).

A framed US truck needs |a_s| < b (eq 3.7), so perfect steering is out of reach once
K_b >= b f11 a λ / r_o (then a_ps >= b); as K_x2 grows, a_ps -> b and K_b, K_x1 saturate
(Figs 4.2, 4.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railcli.model.params import ModelParameters


def perfect_steering_index(K_b: ArrayLike, r0: float, f11: float, a: float, lam: float):
    """Eq 4.6: a_ps = K_b r_o / (f11 a λ), m."""
    return np.asarray(K_b, float) * r0 / (f11 * a * lam)


def perfect_steering_index_from_Kx2(K_x2: ArrayLike, b: float, d_p: float, r0: float,
                                    f11: float, a: float, lam: float):
    """Eq 4.7 with f11 (printed f33): a_ps in terms of the trailing-axle stiffness K_x2, m."""
    K_x2 = np.asarray(K_x2, float)
    return b * K_x2 * d_p**2 * r0 / (b * f11 * a * lam + K_x2 * r0 * d_p**2)


def bending_limit(b: float, r0: float, f11: float, a: float, lam: float) -> float:
    """K_b at which a_ps reaches b: b f11 a λ / r_o, N·m/rad."""
    return b * f11 * a * lam / r0


@dataclass(frozen=True)
class StiffnessRelations:
    """Figs 4.2-4.3 along a range of K_x2 (per axlebox, N/m)."""

    K_x2: np.ndarray
    K_x1: np.ndarray  #: eq 3.6 with a_s = a_ps, N/m
    K_b: np.ndarray  #: eq 3.5(a), N·m/rad
    a_ps: np.ndarray  #: eq 4.7 (corrected), m

    @property
    def stiffness_ratio(self) -> np.ndarray:
        return self.K_x1 / self.K_x2


def stiffness_relations(p: ModelParameters, K_x2: ArrayLike) -> StiffnessRelations:
    """K_x1, K_b and a_ps of the perfectly steering US truck versus K_x2 (Figs 4.2, 4.3)."""
    K_x2 = np.asarray(K_x2, float)
    a_ps = perfect_steering_index_from_Kx2(K_x2, p.b, p.d_p, p.r0, p.f11, p.a, p.lam)
    K_x1 = K_x2 * (p.b - a_ps) / (p.b + a_ps)
    K_b = 2.0 * K_x1 * K_x2 * p.d_p**2 / (K_x1 + K_x2)
    return StiffnessRelations(K_x2, K_x1, K_b, a_ps)


@dataclass(frozen=True)
class SteeringReport:
    a_ps: float  #: m
    reachable: bool
    K_b_limit: float  #: N·m/rad
    message: str


def steering_report(p: ModelParameters) -> SteeringReport:
    """a_ps of the parameter set and whether a framed US truck can realize it (a_ps < b)."""
    a_ps = float(perfect_steering_index(p.K_b, p.r0, p.f11, p.a, p.lam))
    lim = bending_limit(p.b, p.r0, p.f11, p.a, p.lam)
    ok = a_ps < p.b
    if ok:
        msg = f"perfect steering at a_s = a_ps = {a_ps:.4g} m (eq 4.6); case a_s = {p.a_s:.4g} m"
    else:
        msg = (f"perfect steering unreachable: a_ps = {a_ps:.4g} m >= b = {p.b:.4g} m because "
               f"K_b = {p.K_b:.4g} >= b f11 a λ / r_o = {lim:.4g} N·m/rad (eqs 4.6, 3.7)")
    return SteeringReport(a_ps, ok, lim, msg)

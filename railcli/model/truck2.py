"""Two-axle truck on tangent track (thesis Chapter 3): lateral and yaw of two wheelsets.

Coordinates: wheelset 1 leads at x = +b, wheelset 2 trails at x = -b; y positive left, yaw ψ
positive anticlockwise seen from above, so a rigid truck yawing by ψ has y1 = +bψ, y2 = -bψ.

* R, US, UW (``model = "truck"``): the frameless 4-DOF model of eqs 3.16-3.19: all
  inter-wheelset stiffness is the generalized structure of eqs 3.12-3.15 (K_b, K_s, a_s); the UW
  truck has f11 = 0 on its independently rotating axle (§3.4).
* C, CD, USD: a conventional truck cannot decouple its frame (§3.3), so the frame's lateral and
  yaw (M_t, I_tz) are coordinates, joined to each wheelset by 2 K_py laterally at ±b and 2 K_x d_p²
  in yaw (K_x1 leading, K_x2 trailing: eqs 3.6-3.8); CD and USD add the primary yaw damper
  C_pψ in series with K_dψ (eqs 3.20-3.22) as a massless coordinate per wheelset.  K_b, K_s, a_s
  are then derived quantities: condensing the massless frame out of the static stiffness gives
  exactly :func:`inter_wheelset_stiffness` with eqs 3.4, 3.5(a), 3.5(b) (tested).  An optional
  direct inter-axle shear ``k_s`` (the direct b²K_s, (bK_s − a_sK_s) y2 terms of eq 3.21) joins
  the wheelsets at the shear centre a_s (:func:`inter_axle_shear`), so the condensed stiffness
  is inter_wheelset_stiffness(K_b, K_s, a_s) with K_s = frame + k_s (tested).

The frame has no secondary suspension in this model (the thesis' Chapter 3 truck carries no car
body); :mod:`railcli.model.car17` is the full vehicle.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from railcli.model.statespace import LinearSystem, add_spring
from railcli.model.wheelset import wheelset_terms

FRAMELESS_DOFS = ("y_w1", "psi_w1", "y_w2", "psi_w2")
FRAMED_DOFS = ("y_w1", "psi_w1", "y_w2", "psi_w2", "y_t", "psi_t")
DAMPER_DOFS = ("psi_d1", "psi_d2")

#: truck types modelled with a frame in the two-axle truck model
FRAMED_TYPES = ("C", "CD", "USD")


def inter_wheelset_stiffness(K_b: Any, K_s: Any, a_s: Any, b: Any) -> np.ndarray:
    """Generalized inter-wheelset stiffness in (y1, ψ1, y2, ψ2), eqs 3.12-3.15: K = Pᵀ K_us P.

    The strain energy is ½ K_b (ψ1 - ψ2)² + ½ K_s (y1 - y2 - (b - a_s) ψ1 - (b + a_s) ψ2)²:
    bending, and shear measured at the point a_s ahead of the truck centre (eq 3.12 with
    P of eq 3.14).  a_s = 0 is the symmetric (R, C) truck.  Arguments broadcast; the result has
    shape ``(*broadcast, 4, 4)`` and is symmetric.  Eq 3.15's K_22 = K_b + K_s (b - a_s)²
    (eq 3.17 prints a² for a_s²).
    """
    K_b, K_s, a_s, b = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (K_b, K_s, a_s, b)))
    c = np.zeros((*K_b.shape, 4))
    c[..., 0] = 1.0
    c[..., 1] = -(b - a_s)
    c[..., 2] = -1.0
    c[..., 3] = -(b + a_s)
    K = np.zeros((*K_b.shape, 4, 4))
    add_spring(K, K_s, c)
    bend = np.zeros((*K_b.shape, 4))
    bend[..., 1], bend[..., 3] = 1.0, -1.0
    add_spring(K, K_b, bend)
    return K


def inter_axle_shear(k_s: Any, a_s: Any, b: Any) -> np.ndarray:
    """Direct inter-axle shear spring of a framed truck in (y1, ψ1, y2, ψ2): k_s at the point a_s
    ahead of the truck centre (strain y1 − y2 − (b − a_s)ψ1 − (b + a_s)ψ2, eq 3.12), i.e.
    ``inter_wheelset_stiffness(0, k_s, a_s, b)``; it adds to the frame's generalized shear."""
    return inter_wheelset_stiffness(0.0, k_s, a_s, b)


def _batch_shape(p: Any) -> tuple[int, ...]:
    n = getattr(p, "n", None)
    return () if n is None else (n,)


def _unit(batch: tuple[int, ...], n: int, entries: dict[int, Any]) -> np.ndarray:
    c = np.zeros((*batch, n))
    for i, v in entries.items():
        c[..., i] = v
    return c


def _add_wheelset(sysm: dict[str, np.ndarray], p: Any, iy: int, ipsi: int, f11_factor: Any) -> None:
    c_creep, c_gyro, K = wheelset_terms(p, f11_factor)
    ix = np.ix_([iy, ipsi], [iy, ipsi])
    sysm["C1"][(..., *ix)] += c_creep
    sysm["C2"][(..., *ix)] += c_gyro
    sysm["K"][(..., *ix)] += K
    sysm["M"][..., iy, iy] += p.M_w
    sysm["M"][..., ipsi, ipsi] += p.I_wz


def _empty(batch: tuple[int, ...], n: int) -> dict[str, np.ndarray]:
    return {k: np.zeros((*batch, n, n)) for k in ("M", "C0", "C1", "C2", "K")}


def damper_active(p: Any) -> bool:
    """True when the primary yaw dampers exist and have a damping coefficient (massless node).

    With C_pψ = 0 the series damper transmits no moment and its node is dropped.
    """
    if not p.has_damper:
        return False
    c = np.asarray(p.C_ppsi, dtype=float)
    if np.all(c == 0):
        return False
    if np.any(c <= 0):
        raise ValueError("a batch mixes C_ppsi = 0 with C_ppsi > 0: split it")
    return True


def truck_system(p: Any) -> LinearSystem:
    """The two-axle truck of Chapter 3 for a ``ModelParameters`` (or a ``ParameterBatch``)."""
    batch = _batch_shape(p)
    if p.truck_type not in FRAMED_TYPES:
        n = 4
        s = _empty(batch, n)
        s["K"] += inter_wheelset_stiffness(p.K_b, p.K_s, p.a_s, p.b)
        _add_wheelset(s, p, 0, 1, p.f11_lead_factor)
        _add_wheelset(s, p, 2, 3, p.f11_trail_factor)
        return LinearSystem(FRAMELESS_DOFS, s["M"], s["C0"], s["C1"], s["C2"], s["K"])

    dampers = damper_active(p)
    dofs = FRAMED_DOFS + (DAMPER_DOFS if dampers else ())
    n = len(dofs)
    s = _empty(batch, n)
    if p.K_py is None:
        raise ValueError(f"truck type {p.truck_type} needs K_py")
    b, dp2 = np.asarray(p.b, dtype=float), np.asarray(p.d_p, dtype=float) ** 2
    for iy, ipsi, x, Kx in ((0, 1, b, p.K_x1), (2, 3, -b, p.K_x2)):
        lat = _unit(batch, n, {iy: 1.0, 4: -1.0, 5: -x})
        yaw = _unit(batch, n, {ipsi: 1.0, 5: -1.0})
        add_spring(s["K"], 2.0 * np.asarray(p.K_py), lat)
        add_spring(s["C0"], 2.0 * np.asarray(p.C_py), lat)
        add_spring(s["K"], 2.0 * np.asarray(Kx) * dp2, yaw)
        add_spring(s["C0"], 2.0 * np.asarray(p.C_px) * dp2, yaw)
        if dampers:
            idm = 6 + (iy // 2)
            add_spring(s["K"], p.K_dpsi, _unit(batch, n, {ipsi: 1.0, idm: -1.0}))  # eq 3.21
            add_spring(s["C0"], p.C_ppsi, _unit(batch, n, {idm: 1.0, 5: -1.0}))  # eqs 3.20, 3.22
    if np.any(np.asarray(p.k_s) != 0):  # direct inter-axle shear besides the frame
        s["K"][..., :4, :4] += inter_axle_shear(p.k_s, p.a_s, b)
    _add_wheelset(s, p, 0, 1, p.f11_lead_factor)
    _add_wheelset(s, p, 2, 3, p.f11_trail_factor)
    s["M"][..., 4, 4] += p.M_t
    s["M"][..., 5, 5] += p.I_tz
    massless = (6, 7) if dampers else ()
    return LinearSystem(dofs, s["M"], s["C0"], s["C1"], s["C2"], s["K"], massless)

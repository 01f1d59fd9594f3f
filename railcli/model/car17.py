"""The full car on tangent track: 17 degrees of freedom (Appendix C.6, eqs C-62 to C-69).

Four wheelsets (y, ψ), two truck frames (y, ψ, φ), the car body (y, ψ, φ); wheelsets 1, 2 belong
to the front truck (1 leading), 3, 4 to the rear truck (3 leading).  Signs: x forward, y left, z
up; yaw and roll right-handed about z and x, so a point at height h above a body's c.g. moves
laterally by -h φ.  The front truck centre is at x = l_s - l_e, the rear at -(l_s + l_e), from the
car body c.g.; each truck's axles are at ±b.

Suspension matrices are built from strain energy and Rayleigh functions (one term per element),
so they are symmetric by construction; this also fixes the sign slips of the printed C-39..C-69
(e.g. the trailing-axle b ψ_t term of C-43 and the c_py b ψ̇_t sign of C-62).  Elements:

* primary, per wheelset: lateral 2 K_py (2 C_py) between the wheelset and the frame point at the
  axle (y_t + x ψ_t + h_tp φ_t), C-39..C-46; yaw 2 K_x d_p² (2 C_px d_p²) with K_x1 on leading,
  K_x2 on trailing axles (USD, eqs 3.6-3.8); roll 2 K_pz d_p² (2 C_pz d_p²) on the frame (C-66;
  the thesis neglects wheelset roll in the suspension);
* R, UW trucks: inter-axle bending k_b and shear k_s between the two wheelsets of a truck
  (eqs 3.1-3.2, with the strain energy of eq 3.12 at a_s = 0); a framed truck (C, CD, US, USD)
  may add a direct shear k_s, placed at the shear centre a_s (eq 3.12; see
  :func:`railcli.model.truck2.inter_axle_shear`) so that K_s = frame + k_s exactly;
* CD, USD: per wheelset a yaw damper C_pψ (frame side) in series with K_dψ (wheelset side); the
  node between them is a massless first-order coordinate (eqs 3.20-3.22), eliminated exactly in
  :mod:`railcli.model.statespace`;
* secondary, per truck: lateral 2 K_sy (2 C_sy) at h_ts above the truck c.g. and h_cs below the
  car body c.g. (C-47..C-52); roll 2 K_sz d_s² (2 C_sz d_s²) (C-49..C-54); yaw K_sψ (C_sψ) (C-55,
  C-56, linear: no break-away).

Wheel/rail terms per wheelset are those of :mod:`railcli.model.wheelset` (C-62, C-63), with f11
scaled by ``f11_lead_factor`` / ``f11_trail_factor`` (UW truck).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from railcli.model.statespace import LinearSystem, add_spring
from railcli.model.truck2 import _add_wheelset, _batch_shape, _empty, _unit, damper_active

CAR_DOFS = (
    "y_w1", "psi_w1", "y_w2", "psi_w2", "y_w3", "psi_w3", "y_w4", "psi_w4",
    "y_t1", "psi_t1", "phi_t1", "y_t2", "psi_t2", "phi_t2",
    "y_c", "psi_c", "phi_c",
)
CAR_DAMPER_DOFS = ("psi_d1", "psi_d2", "psi_d3", "psi_d4")

_YC, _PSIC, _PHIC = 14, 15, 16


def car_system(p: Any) -> LinearSystem:
    """The 17-DOF car (plus 4 massless damper nodes for CD, USD) for a parameter set or batch."""
    batch = _batch_shape(p)
    dampers = damper_active(p)
    dofs = CAR_DOFS + (CAR_DAMPER_DOFS if dampers else ())
    n = len(dofs)
    s = _empty(batch, n)
    if p.K_py is None:
        raise ValueError(
            f"the car model needs the primary lateral stiffness K_py for truck type {p.truck_type} "
            "(give [truck] K_py)"
        )
    u = lambda e: _unit(batch, n, e)  # noqa: E731
    ar = lambda x: np.asarray(x, dtype=float)  # noqa: E731
    b, dp2, ds2 = ar(p.b), ar(p.d_p) ** 2, ar(p.d_s) ** 2
    h_tp, h_ts, h_cs = ar(p.h_tp), ar(p.h_ts), ar(p.h_cs)
    X = (ar(p.l_s) - p.l_e, -(ar(p.l_s) + p.l_e))
    K, C = s["K"], s["C0"]
    for j in range(2):
        yt, pt, ft = 8 + 3 * j, 9 + 3 * j, 10 + 3 * j
        for k, (x, Kx, f11f) in enumerate(
            ((b, p.K_x1, p.f11_lead_factor), (-b, p.K_x2, p.f11_trail_factor))
        ):
            w = 2 * j + k  # wheelset index 0..3
            iy, ipsi = 2 * w, 2 * w + 1
            lat = u({iy: 1.0, yt: -1.0, pt: -x, ft: -h_tp})
            add_spring(K, 2.0 * ar(p.K_py), lat)
            add_spring(C, 2.0 * ar(p.C_py), lat)
            yaw = u({ipsi: 1.0, pt: -1.0})
            add_spring(K, 2.0 * ar(Kx) * dp2, yaw)
            add_spring(C, 2.0 * ar(p.C_px) * dp2, yaw)
            roll = u({ft: 1.0})
            add_spring(K, 2.0 * ar(p.K_pz) * dp2, roll)
            add_spring(C, 2.0 * ar(p.C_pz) * dp2, roll)
            if dampers:
                idm = 17 + w
                add_spring(K, p.K_dpsi, u({ipsi: 1.0, idm: -1.0}))
                add_spring(C, p.C_ppsi, u({idm: 1.0, pt: -1.0}))
            _add_wheelset(s, p, iy, ipsi, f11f)
        # inter-axle connection of R / UW trucks; direct shear of a framed truck (k_b = 0),
        # measured at the shear centre a_s (a_s = 0 for R, UW)
        w1, w2 = 4 * j, 4 * j + 2
        a_s = ar(p.a_s)
        add_spring(K, p.k_b, u({w1 + 1: 1.0, w2 + 1: -1.0}))
        add_spring(K, p.k_s, u({w1: 1.0, w2: -1.0, w1 + 1: -(b - a_s), w2 + 1: -(b + a_s)}))
        # secondary suspension
        sec = u({yt: 1.0, ft: -h_ts, _YC: -1.0, _PSIC: -X[j], _PHIC: -h_cs})
        add_spring(K, 2.0 * ar(p.K_sy), sec)
        add_spring(C, 2.0 * ar(p.C_sy), sec)
        sroll = u({_PHIC: 1.0, ft: -1.0})
        add_spring(K, 2.0 * ar(p.K_sz) * ds2, sroll)
        add_spring(C, 2.0 * ar(p.C_sz) * ds2, sroll)
        syaw = u({pt: 1.0, _PSIC: -1.0})
        add_spring(K, p.K_spsi, syaw)
        add_spring(C, p.C_spsi, syaw)
        s["M"][..., yt, yt] += p.M_t
        s["M"][..., pt, pt] += p.I_tz
        s["M"][..., ft, ft] += p.I_tx
    s["M"][..., _YC, _YC] += p.M_c
    s["M"][..., _PSIC, _PSIC] += p.I_cz
    s["M"][..., _PHIC, _PHIC] += p.I_cx
    massless = tuple(range(17, 21)) if dampers else ()
    return LinearSystem(dofs, s["M"], s["C0"], s["C1"], s["C2"], s["K"], massless)

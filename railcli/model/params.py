"""The parameter set the equations of motion are built from: a validated case, flattened to SI.

``ModelParameters.from_case`` is the single place where case fields become model symbols: creep
coefficients are scaled by the Kalker fraction, the primary suspension is resolved to both its
physical and generalized forms (eqs 3.1-3.11), and ``direction = "reverse"`` swaps the leading and
trailing axles (§3.6).  Every analysis (eigen, curving, trade-off) builds its matrices from this.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

from railcli.model.suspension import resolve_primary

if TYPE_CHECKING:  # pragma: no cover
    from railcli.case.schema import Case

G_ACC = 9.81


@dataclass(frozen=True)
class ModelParameters:
    """Symbols of the thesis (nomenclature), SI units."""

    truck_type: str
    # geometry
    a: float
    b: float
    d_p: float
    d_s: float
    h_cs: float
    h_ts: float
    h_tp: float
    h_cg: float
    l_s: float
    l_e: float
    # masses and inertias
    M_c: float
    M_t: float
    M_w: float
    I_cx: float
    I_cz: float
    I_tx: float
    I_tz: float
    I_wx: float
    I_wy: float
    I_wz: float
    # primary (per axlebox), resolved; axle 1 is the leading axle of each truck
    K_x1: float
    K_x2: float
    K_py: float | None
    k_b: float
    k_s: float
    K_b: float
    K_s: float
    a_s: float
    K_pz: float
    C_px: float
    C_py: float
    C_pz: float
    C_ppsi: float
    K_dpsi: float
    #: True when the trailing axle's dampers are locked (switched dampers, Fig 3.9)
    switched_dampers: bool
    direction: str
    # secondary (per truck side / per truck)
    K_sy: float
    K_sz: float
    C_sy: float
    C_sz: float
    K_spsi: float
    C_spsi: float
    T_spsi: float
    # wheel/rail (linear geometry, eqs 2.1-2.3)
    r0: float
    lam: float
    delta0: float
    Delta: float
    Gamma: float
    flange_clearance: float
    # creep coefficients actually used (Kalker fraction applied), eq 2.4
    f11: float
    f22: float
    f23: float
    f33: float
    mu: float
    #: f11 multiplier of the trailing axle: 0 for the UW truck's independently rotating wheels
    f11_trail_factor: float
    # loads
    N_w: float

    @property
    def W_A(self) -> float:
        """Axle load, N."""
        return 2.0 * self.N_w

    @property
    def has_damper(self) -> bool:
        return self.truck_type in ("CD", "USD")

    def replace(self, **changes: float) -> ModelParameters:
        """A copy with some symbols changed (design sweeps)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_case(cls, case: Case) -> ModelParameters:
        v, t, wr, cr = case.vehicle, case.truck, case.wheel_rail, case.creep
        p = resolve_primary(
            t.type, b=v.b, d_p=v.d_p, K_b=t.K_b, K_s=t.K_s, a_s=t.a_s, K_px=t.K_px,
            K_x1=t.K_x1, K_x2=t.K_x2, K_py=t.K_py, k_b=t.k_b, k_s=t.k_s,
        )
        if cr.source == "given":
            f11, f22, f23, f33 = cr.coefficients()
        else:  # computed from Hertz/Kalker for the static wheel load
            from railcli.creep.coefficients import coefficients_from_case

            f11, f22, f23, f33 = coefficients_from_case(case)
        K_x1, K_x2, a_s = p.K_x1, p.K_x2, p.a_s
        if t.direction == "reverse" and not t.switched_dampers:
            # Running backwards, the stiff axle leads; switched dampers (Fig 3.9) restore the
            # soft leading axle, so with them the truck behaves as in forward running.
            K_x1, K_x2, a_s = K_x2, K_x1, -a_s
        return cls(
            truck_type=t.type,
            a=v.a, b=v.b, d_p=v.d_p, d_s=v.d_s, h_cs=v.h_cs, h_ts=v.h_ts, h_tp=v.h_tp,
            h_cg=v.h_cg, l_s=v.l_s, l_e=v.l_e,
            M_c=v.M_c, M_t=v.M_t, M_w=v.M_w, I_cx=v.I_cx, I_cz=v.I_cz, I_tx=v.I_tx,
            I_tz=v.I_tz, I_wx=v.I_wx, I_wy=v.I_wy, I_wz=v.I_wz,
            K_x1=K_x1, K_x2=K_x2, K_py=p.K_py, k_b=p.k_b, k_s=p.k_s, K_b=p.K_b, K_s=p.K_s,
            a_s=a_s, K_pz=v.K_pz, C_px=v.C_px, C_py=v.C_py, C_pz=v.C_pz,
            C_ppsi=t.C_ppsi or 0.0, K_dpsi=t.K_dpsi or 0.0,
            switched_dampers=t.switched_dampers, direction=t.direction,
            K_sy=v.K_sy, K_sz=v.K_sz, C_sy=v.C_sy, C_sz=v.C_sz, K_spsi=v.K_spsi,
            C_spsi=v.C_spsi, T_spsi=v.T_spsi,
            r0=wr.r0, lam=wr.conicity, delta0=wr.delta0, Delta=wr.Delta, Gamma=wr.Gamma,
            flange_clearance=wr.flange_clearance,
            f11=f11, f22=f22, f23=f23, f33=f33, mu=cr.mu,
            f11_trail_factor=0.0 if t.type == "UW" else 1.0,
            N_w=v.wheel_load,
        )

"""The 8-DOF truck + half car of thesis Ch. 4 / App. C.7 with nonlinear wheel/rail terms (Ch. 6).

Frame: track-following, x forward, y toward the LEFT rail, z up.  Signed curvature κ > 0 for a
right-hand curve (centre at −y); the high (outer) rail is then the left one.  Yaw angles ψ are
absolute in the tangent frame at the truck centre; the local track tangent at the wheelset at x_i
is −κ x_i, so the wheelset's yaw relative to the track is ψ_rel = ψ + κ x_i (positive angle of
attack of the lead axle: nose outward, ``aoa = sign(κ) ψ_rel``).

Unknowns (14): per wheelset (lead, trail) y, ψ, β̂ = β r0 / V (spin perturbation, eq 2.29),
N_l, N_r (normal loads); truck y_t, ψ_t; car y_c, φ_c (half car, car yaw fixed).  Equations:
per wheelset lateral (2.50), vertical, roll, yaw (2.51) and axle torque (B-42); truck lateral and
yaw (C-74, C-75 with the secondary yaw break-away of C-55); car lateral and roll (C-76, C-77).

Wheel/rail terms per contact: creepages of eqs 2.29-2.34 derived for the rolled, yawed wheelset
(lateral ξ_y = −ψ_rel / cos γ with γ the track-frame contact angle), contact forces resolved with
eqs 2.35-2.40 (normal force along the contact normal: gravitational stiffness 2.41-2.44), creep
coefficients scaled with the load of each contact (2.19-2.22).  Primary and secondary suspension
are the linear springs of App. C.4 (C-39..C-56); yaw dampers carry no steady force.
Simplifications (CHOSEN): truck frame roll and the primary lateral lever h_tp are left out (the
thesis' k_py h_tp Γ/a terms); the car roll has no gravity (pendulum) term, as in C-77.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railcli.curving.nonlinear_creep import CreepSetup, contact_forces
from railcli.curving.nonlinear_geometry import SIDE, Geometry
from railcli.model.params import G_ACC, ModelParameters

#: names of the unknowns, in order
UNKNOWNS = (
    "y_w1", "psi_w1", "beta_w1", "N_l1", "N_r1",
    "y_w2", "psi_w2", "beta_w2", "N_l2", "N_r2",
    "y_t", "psi_t", "y_c", "phi_c",
)
#: names of the equations, in order
EQUATIONS = (
    "w1_lateral", "w1_vertical", "w1_roll", "w1_yaw", "w1_spin",
    "w2_lateral", "w2_vertical", "w2_roll", "w2_yaw", "w2_spin",
    "truck_lateral", "truck_yaw", "car_lateral", "car_roll",
)
N_UNKNOWNS = len(UNKNOWNS)


@dataclass
class ContactDetail:
    """Everything about the contacts of both wheelsets; arrays ``S + (2 ws, 2 sides, K)``."""

    r: np.ndarray
    delta: np.ndarray
    gamma: np.ndarray
    w: np.ndarray
    flange: np.ndarray
    N: np.ndarray
    xi_x: np.ndarray
    xi_y: np.ndarray
    spin: np.ndarray
    Fx: np.ndarray
    Fy: np.ndarray
    Mz: np.ndarray
    #: track-frame force on the wheel, components (x, y, z), each ``S + (2, 2, K)``
    force: tuple[np.ndarray, np.ndarray, np.ndarray]
    #: track-frame moment on the wheel about the wheelset centre (x, y, z)
    moment: tuple[np.ndarray, np.ndarray, np.ndarray]
    roll: np.ndarray  #: S + (2,)
    psi_rel: np.ndarray  #: S + (2,)


@dataclass
class BodyForces:
    """Force and moment sums on every body, ``S + (14,)`` in equation order, SI."""

    residual: np.ndarray
    contacts: ContactDetail
    primary_lateral: np.ndarray  #: force on each wheelset from the primary, S + (2,)
    primary_yaw: np.ndarray  #: moment on each wheelset from the primary, S + (2,)
    secondary_yaw: np.ndarray  #: centre-plate moment on the truck, S
    secondary_lateral: np.ndarray  #: secondary lateral force on the truck, S


class TruckHalfCarModel:
    """Residual of the steady-state curving equilibrium (eq 6.1, KY = F(Y))."""

    def __init__(
        self, p: ModelParameters, geometry: Geometry, creep: CreepSetup, *,
        cant_deficiency: float = 0.0, hand: float = 1.0,
    ) -> None:
        if p.K_py is None:
            raise ValueError(
                f"truck type {p.truck_type}: the half-car model needs the primary lateral "
                "stiffness; give truck.K_py"
            )
        self.p = p
        self.geom = geometry
        self.creep = creep
        self.phi_d = cant_deficiency
        self.hand = 1.0 if hand >= 0 else -1.0
        self.x = np.array([p.b, -p.b])  # lead, trail axle positions
        self.K_x = np.array([p.K_x1, p.K_x2])
        # f11 per axle: 0 on the UW truck's independently rotating wheelset, which trails in
        # forward running and leads in reverse (ModelParameters.from_case)
        self.f11_factor = np.array([p.f11_lead_factor, p.f11_trail_factor])[:, None, None]
        self.P = p.W_A  # axle load incl. the wheelset's own weight (thesis W_A = 2 N_w)
        N_w = p.N_w
        #: unknown scales: y, ψ, β̂ in 1e-3; loads in N_w
        self.x_scale = np.array([1e-3, 1e-3, 1e-3, N_w, N_w] * 2 + [1e-3] * 4)
        self.r_scale = np.array([N_w, N_w, N_w * p.a, N_w * p.a, N_w * p.r0] * 2
                                + [N_w, N_w * p.b, N_w, N_w * p.a])

    # ---------------------------------------------------------------------------------------
    def initial_state(self) -> np.ndarray:
        """Tangent-track state with the static loads and the load shift of eqs 2.17-2.18."""
        p = self.p
        X = np.zeros(N_UNKNOWNS)
        dN = p.N_w * p.h_cg / p.a * self.phi_d * self.hand
        for i in (0, 5):
            X[i + 3] = p.N_w + dN
            X[i + 4] = p.N_w - dN
        return X

    def contacts(self, X: np.ndarray, kappa: np.ndarray | float) -> ContactDetail:
        p, g = self.p, self.geom
        kappa = np.asarray(kappa, float)[..., None]  # S + (1,) over wheelsets
        yw = np.stack([X[..., 0], X[..., 5]], -1)  # S + (2,)
        psi = np.stack([X[..., 1], X[..., 6]], -1)
        bsp = np.stack([X[..., 2], X[..., 7]], -1)
        NL = np.stack([X[..., 3], X[..., 8]], -1)
        NR = np.stack([X[..., 4], X[..., 9]], -1)
        psi_rel = psi + kappa * self.x
        cs = g.evaluate(yw)  # arrays S + (2 ws, 2 sides, K)
        phi = cs.roll[..., None, None]
        s = SIDE[:, None]  # (2 sides, 1)
        gamma = cs.delta + s * phi
        cg, sg = np.cos(gamma), np.sin(gamma)
        N = cs.w * np.stack([NL, NR], -1)[..., None]
        k = kappa[..., None, None]
        pr = psi_rel[..., None, None]
        b1 = 1.0 + bsp[..., None, None]
        xi_x = 1.0 - cs.r / p.r0 * b1 + s * k * cs.lat
        xi_y = -pr / cg
        spin = -s * b1 / p.r0 * np.sin(cs.delta) - k * cg
        Fx, Fy, Mz = contact_forces(self.creep, xi_x, xi_y, spin, N, self.f11_factor)
        # contact frame: x̂, t = (0, cos γ, s sin γ), n = (0, −s sin γ, cos γ)
        fx = Fx
        fy = Fy * cg - N * s * sg
        fz = Fy * s * sg + N * cg
        # contact point relative to the wheelset centre, rolled by φ, shifted by the yaw
        cphi, sphi = np.cos(phi), np.sin(phi)
        py = s * cs.lat * cphi + cs.r * sphi
        pz = s * cs.lat * sphi - cs.r * cphi
        px = -py * pr
        # moment = p × F + Mz n
        mx = py * fz - pz * fy  # n has no x component: Mz adds nothing here
        my = pz * fx - px * fz + Mz * (-s * sg)
        mz = px * fy - py * fx + Mz * cg
        return ContactDetail(
            r=cs.r, delta=cs.delta, gamma=gamma, w=cs.w, flange=np.asarray(cs.flange), N=N,
            xi_x=xi_x, xi_y=xi_y, spin=spin, Fx=Fx, Fy=Fy, Mz=Mz, force=(fx, fy, fz),
            moment=(mx, my, mz), roll=cs.roll, psi_rel=psi_rel,
        )

    def forces(self, X: np.ndarray, kappa: np.ndarray | float) -> BodyForces:
        """Net force/moment on every body for the state(s) ``X`` (shape S + (14,))."""
        p = self.p
        X = np.asarray(X, float)
        c = self.contacts(X, kappa)
        kap = np.asarray(kappa, float)
        ay = self.hand * G_ACC * self.phi_d  # lateral unbalance acceleration (outward), m/s²
        yw = np.stack([X[..., 0], X[..., 5]], -1)
        psi = np.stack([X[..., 1], X[..., 6]], -1)
        bsp = np.stack([X[..., 2], X[..., 7]], -1)
        yt, pt, yc, phic = X[..., 10], X[..., 11], X[..., 12], X[..., 13]
        # primary (C-39..C-46): lateral 2 K_py per wheelset, yaw 2 K_x d_p²
        dy = yw - yt[..., None] - self.x * pt[..., None]
        Fpy = -2.0 * p.K_py * dy
        Mpz = -2.0 * self.K_x * p.d_p**2 * (psi - pt[..., None])
        # inter-axle (R, UW; direct shear of a framed truck at its shear centre a_s, eq 3.12):
        # shear e_s = y1 − y2 − (b − a_s)ψ1 − (b + a_s)ψ2, bending e_b = ψ1 − ψ2 (a_s = 0: R)
        b1, b2 = p.b - p.a_s, p.b + p.a_s
        es = yw[..., 0] - yw[..., 1] - b1 * psi[..., 0] - b2 * psi[..., 1]
        eb = psi[..., 0] - psi[..., 1]
        Fiy = np.stack([-p.k_s * es, p.k_s * es], -1)
        Miz = np.stack([p.k_s * b1 * es - p.k_b * eb, p.k_s * b2 * es + p.k_b * eb], -1)
        # wheelset balances: sums over sides and slots
        fx, fy, fz = (np.sum(v, axis=(-1, -2)) for v in c.force)
        mx, my, mz = (np.sum(v, axis=(-1, -2)) for v in c.moment)
        R_lat = fy + Fpy + Fiy + p.M_w * ay
        R_vert = fz - self.P
        sprung = self.P - p.M_w * G_ACC
        M_ab = -(p.h_cg - p.r0) * sprung * ay / G_ACC
        R_roll = mx + M_ab
        R_yaw = mz + Mpz + Miz
        axle_y, axle_z = np.cos(c.roll), np.sin(c.roll)
        R_spin = my * axle_y + mz * axle_z
        irw = self.f11_factor[:, 0, 0] == 0.0  # UW: independently rotating wheels, no spin DOF
        if irw.any():
            R_spin = np.where(irw, bsp * p.N_w * p.r0, R_spin)
        # secondary (C-47..C-56): lateral 2 K_sy, roll 2 K_sz d_s², yaw with break-away
        e = yt - yc - p.h_cs * phic
        Fsy = -2.0 * p.K_sy * e  # on the truck
        dpsi = pt - kap * p.l_s
        Ms = -np.clip(p.K_spsi * dpsi, -p.T_spsi, p.T_spsi)
        R_tl = -np.sum(Fpy, -1) + Fsy + p.M_t * ay
        R_ty = -np.sum(self.x * Fpy, -1) - np.sum(Mpz, -1) + Ms
        R_cl = -Fsy + 0.5 * p.M_c * ay
        R_cr = 2.0 * p.K_sy * p.h_cs * e - 2.0 * p.K_sz * p.d_s**2 * phic
        res = np.stack(
            [R_lat[..., 0], R_vert[..., 0], R_roll[..., 0], R_yaw[..., 0], R_spin[..., 0],
             R_lat[..., 1], R_vert[..., 1], R_roll[..., 1], R_yaw[..., 1], R_spin[..., 1],
             R_tl, R_ty, R_cl, R_cr], -1,
        )
        return BodyForces(
            residual=res, contacts=c, primary_lateral=Fpy + Fiy, primary_yaw=Mpz + Miz,
            secondary_yaw=Ms, secondary_lateral=Fsy,
        )

    # --- scaled residual for the solver -----------------------------------------------------
    def residual_scaled(self, Z: np.ndarray, kappa: float) -> np.ndarray:
        """Residual in units of N_w (forces) and N_w·length (moments); Z = X / x_scale."""
        X = np.asarray(Z) * self.x_scale
        return self.forces(X, kappa).residual / self.r_scale

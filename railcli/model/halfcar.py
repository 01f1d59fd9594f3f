"""Steady-state curving models: the 4-DOF two-axle truck (eqs 4.2-4.3) and the 8-DOF truck with a
half car body (Appendix C.7, eqs C-70 to C-77), in the form of eq 4.1, ``K X = E {1/R, φ_d}``.

Both models share one wheel/rail description (:func:`wheelrail_terms`): per wheel the normal load
with the load shift of eqs 2.17-2.18, creep coefficients scaled with the load (eqs 2.19-2.22), the
linear curving creepages of eqs 2.23-2.28 / B-44..B-48 and the gravitational stiffness of eqs
2.47-2.49 / C-59..C-61.  Each wheel's creep coefficients may carry a *secant factor* so that the
curving solver (:mod:`railcli.curving.linear`) can saturate the forces by iteration: the system
stays linear in X for given factors, and every function here is batched over leading axes.

Sign conventions (thesis): y positive towards the outer rail (the left wheel is the outer one on a
right-hand curve, 1/R > 0); ψ_i is measured from the tangent at the truck centre, so wheelset i is
radial when ψ_i + b*_i/R = 0 with b* = +b (leading), −b (trailing) (Appendix A).  Angle of attack
= ψ_i + b*_i/R.  Forces are on the body; rows of ``K X = F`` are force balances.

Suspension: the 4-DOF truck's inter-wheelset structure is eq 3.15 (``inter_wheelset_stiffness``
of :mod:`railcli.model.truck2`).  The half car has wheelsets, truck frame (y_t, ψ_t; frame roll
follows the wheelsets, φ_t = Γ (y_1 + y_2)/(2a), as C-39 assumes) and car body (y_c, φ_c; the
body yaw ψ_c is the chord between the truck centres, the reference, so the truck yaws l_s/R
relative to it: C-55).  Printed typos fixed here (each checked by deriving the row from the
forces of C.4): C-72 has y_w2 twice where the first is y_w1's coupling, C-43 and C-72 give the
trailing axle +b ψ_t where it sits at −b, C-71 lacks the factor a in W_A a δ_o b/R, and C-74
carries ψ_c terms although ψ_c is not a DOF of the half car (ψ_c = 0).  The car body carried by
one truck is half the car, M_c/2 (C-76 prints M_c).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railcli.creep.kalker import scale_to_load  # eqs 2.19-2.22
from railcli.model.params import G_ACC, ModelParameters
from railcli.model.truck2 import inter_wheelset_stiffness  # eq 3.15
from railcli.model.wheelset import creep_stiffness  # wheelset rows of eqs 4.2-4.3, C-62, C-63

TRUCK_DOFS = ("y_w1", "psi_w1", "y_w2", "psi_w2")
HALFCAR_DOFS = ("y_w1", "psi_w1", "y_w2", "psi_w2", "y_t", "psi_t", "y_c", "phi_c")


@dataclass(frozen=True)
class WheelRail:
    """Wheel/rail constants of the linear curving model (eqs 2.17-2.28, 2.47-2.49), SI."""

    a: float
    r0: float
    lam: float
    delta0: float
    Delta: float
    Gamma: float
    N_w: float
    h_cg: float
    M_w: float
    f11: float
    f22: float
    f23: float
    f33: float
    mu: float
    #: f11 multiplier per axle (0 on the UW truck's independently rotating trailing axle)
    f11_axle: tuple[float, float] = (1.0, 1.0)
    #: include the contact-angle (δ_o, Δ, Γ) gravitational stiffness terms
    gravity: bool = True
    #: include spin creep (f23, f33) terms
    spin: bool = True
    #: spin creepage enters the lateral force (f23 φ in F_y, eq 2.4); False for laws without it
    spin_in_lateral: bool = True

    @property
    def W_A(self) -> float:
        return 2.0 * self.N_w


def wheel_loads(N_w, h_cg: float, a: float, phi_d):
    """Eqs 2.17-2.18 / B-35, B-36: (N_l, N_r) = N_w (1 ± h_cg φ_d / a); l is the outer wheel."""
    phi_d = np.asarray(phi_d, float)
    e = h_cg * phi_d / a
    return N_w * (1.0 + e), N_w * (1.0 - e)


def load_scaled_coefficients(f11, f22, f23, f33, N, N_w):
    """Eqs 2.19-2.22: creep coefficients at wheel load N (Hertz: f11, f22 ∝ N^(2/3), f23 ∝ N,
    f33 ∝ N^(4/3)); a negative load (lifted wheel) counts as 0.
    :func:`railcli.creep.kalker.scale_to_load` with the load clipped."""
    return scale_to_load(f11, f22, f23, f33, np.maximum(np.asarray(N, float), 0.0), N_w)


@dataclass
class WheelState:
    """Per-wheel quantities at one solution, arrays of shape (..., 2 axles, 2 wheels [l, r])."""

    N: np.ndarray
    xi_x: np.ndarray
    xi_y: np.ndarray
    spin: np.ndarray
    Fx: np.ndarray
    Fy: np.ndarray
    Mz: np.ndarray
    #: linear forces of eq 2.4 with the load-scaled, unsaturated coefficients (the law's linear
    #: limit: f23 spin in F_y only when ``spin_in_lateral``) at the same creepages
    Fx0: np.ndarray
    Fy0: np.ndarray
    Mz0: np.ndarray


def unit_secants(shape: tuple[int, ...]) -> np.ndarray:
    """Secant factors (s_x, s_y, s_m) = 1 for every wheel: shape (..., 2 axles, 2 wheels, 3)."""
    return np.ones(shape + (2, 2, 3))


def _coeffs(wr: WheelRail, phi_d, secants):
    """Effective per-wheel coefficients (..., 2 axles, 2 wheels) with load and secant scaling."""
    N_l, N_r = wheel_loads(wr.N_w, wr.h_cg, wr.a, phi_d)
    N = np.stack([N_l, N_r], axis=-1)[..., None, :]  # (..., 1, 2)
    c11, c22, c23, c33 = load_scaled_coefficients(wr.f11, wr.f22, wr.f23, wr.f33, N, wr.N_w)
    ax = np.array(wr.f11_axle)[:, None]
    sx, sy, sm = secants[..., 0], secants[..., 1], secants[..., 2]
    spin = 1.0 if wr.spin else 0.0
    lat23 = spin if wr.spin_in_lateral else 0.0
    return dict(
        N=np.broadcast_to(N, sx.shape),
        fx=c11 * ax * sx, g=c22 * sy, h=c23 * sy * lat23, k=c23 * sm * spin, q=c33 * sm * spin,
        c11=np.broadcast_to(c11 * ax, sx.shape), c22=np.broadcast_to(c22, sx.shape),
        c23=np.broadcast_to(c23 * spin, sx.shape), c33=np.broadcast_to(c33 * spin, sx.shape),
    )


def _harmonic(fl, fr):
    s = fl + fr
    return np.where(s > 0, 2.0 * fl * fr / np.where(s > 0, s, 1.0), 0.0)


def wheelrail_terms(wr: WheelRail, b: float, kappa, phi_d, secants):
    """Wheel/rail stiffness blocks and forcing of both axles (C-70..C-73 wheel/rail parts).

    Returns ``(Kw, Fw)``: ``Kw`` (..., 2, 2, 2) the 2×2 block on (y_i, ψ_i) of axle i and ``Fw``
    (..., 2, 2) the forcing, such that the wheel/rail lateral force and yaw moment on axle i are
    ``Fw[i] − Kw[i] @ (y_i, ψ_i)`` (the wheelset weight's lateral component m_w g φ_d included).
    ``kappa`` = 1/R (signed), ``phi_d`` cant deficiency (signed like kappa).
    """
    kappa = np.asarray(kappa, float)
    phi_d = np.asarray(phi_d, float)
    c = _coeffs(wr, phi_d, secants)
    a, r0, lam = wr.a, wr.r0, wr.lam
    d0 = wr.delta0 if wr.gravity else 0.0
    Dl = wr.Delta if wr.gravity else 0.0
    Gm = wr.Gamma if wr.gravity else 0.0
    bstar = np.array([b, -b])
    kap = kappa[..., None]
    phi = phi_d[..., None]
    fl, fr = c["fx"][..., 0], c["fx"][..., 1]
    H = _harmonic(fl, fr)  # torque balance about the axle (B-42, B-43)
    G = c["g"].sum(-1)
    hl, hr = c["h"][..., 0], c["h"][..., 1]
    kk = c["k"].sum(-1)
    ql, qr = c["q"][..., 0], c["q"][..., 1]
    N_l, N_r = c["N"][..., 0], c["N"][..., 1]
    W = N_l + N_r
    # Displacement terms: the wheelset creep / gravitational stiffness of the eigen model
    # (eqs 4.2-4.3, C-62, C-63) with the load-shifted, secant-scaled coefficients of each axle:
    # 2 f11 -> 2H (torque balance), 2 f22 -> G, 2 f23 -> k (yaw) and h (lateral), 2 f33 -> q.
    Kw = creep_stiffness(H, G / 2.0, a, r0, lam, f23=kk / 2.0, f33=(ql + qr) / 2.0, Delta=Dl,
                         W_A=W, Gamma=Gm, delta0=d0)
    Kw = np.array(Kw)
    Kw[..., 0, 0] += (kk - (hl + hr)) * Dl / (a * r0)  # lateral spin uses h (law-dependent)
    # lateral row: F_y = G(ψ + b*κ) + h_l(κ + δ0/r0 + Δy/(a r0)) + h_r(κ − δ0/r0 + Δy/(a r0))
    #              − (N_l − N_r) δ0 − W (Δ + Γ) y / a + m_w g φ_d          (eqs 2.24-2.28, 2.47)
    # yaw row: M_z = 2aH(aκ − λy/r0) − k(ψ + b*κ) + q_l(κ + δ0/r0 + Δy/(a r0))
    #              + q_r(κ − δ0/r0 + Δy/(a r0)) + W a δ0 (ψ + b*κ)        (eqs 2.23, 2.26, 2.49)
    Fy0 = (G * bstar * kap + (hl + hr) * kap + (hl - hr) * d0 / r0 - (N_l - N_r) * d0
           + wr.M_w * G_ACC * phi)
    Mz0 = (2.0 * a * a * H * kap - kk * bstar * kap + (ql + qr) * kap + (ql - qr) * d0 / r0
           + W * a * d0 * bstar * kap)
    Fw = np.stack([Fy0, Mz0], axis=-1)
    return Kw, Fw


def wheel_state(wr: WheelRail, b: float, kappa, phi_d, secants, y, psi, law: str | None):
    """Creepages and creep forces of the four wheels at displacements y, ψ (..., 2 axles).

    ``law`` None: the linear forces of eq 2.4 with the effective (secant-scaled) coefficients,
    i.e. the forces the linear system carries; otherwise the saturated forces of the law
    (:func:`railcli.creep.laws.creep_forces`) evaluated with the load-scaled coefficients.
    """
    kappa = np.asarray(kappa, float)[..., None]
    phi_d = np.asarray(phi_d, float)
    c = _coeffs(wr, phi_d, secants)
    a, r0, lam = wr.a, wr.r0, wr.lam
    d0 = wr.delta0 if wr.gravity else 0.0
    Dl = wr.Delta if wr.gravity else 0.0
    bstar = np.array([b, -b])
    fl, fr = c["fx"][..., 0], c["fx"][..., 1]
    H = _harmonic(fl, fr)
    A = a * kappa - lam * y / r0
    with np.errstate(divide="ignore", invalid="ignore"):
        xl = np.where(fl > 0, H * A / np.where(fl > 0, fl, 1.0), 0.0)
        xr = np.where(fr > 0, -H * A / np.where(fr > 0, fr, 1.0), 0.0)
    xi_x = np.stack([xl, xr], -1)
    xi_y = np.broadcast_to((-(psi + bstar * kappa))[..., None], xi_x.shape)
    if wr.spin:
        dl = d0 + Dl * y / a
        dr = d0 - Dl * y / a
        spin = np.stack([-(kappa + dl / r0), -(kappa - dr / r0)], -1)  # B-47, B-48
    else:
        spin = np.zeros_like(xi_x)
    lat = 1.0 if wr.spin_in_lateral else 0.0
    Fx0 = -c["c11"] * xi_x
    Fy0 = -c["c22"] * xi_y - lat * c["c23"] * spin
    Mz0 = c["c23"] * xi_y - c["c33"] * spin
    if law is None:
        Fx = -c["fx"] * xi_x
        Fy = -c["g"] * xi_y - c["h"] * spin
        Mz = c["k"] * xi_y - c["q"] * spin
    else:
        from railcli.creep.laws import creep_forces

        f = creep_forces(law, xi_x, xi_y, spin, N=c["N"], mu=wr.mu, f11=c["c11"], f22=c["c22"],
                         f23=c["c23"], f33=c["c33"])
        Fx, Fy, Mz = f.Fx, f.Fy, f.Mz
    return WheelState(N=c["N"], xi_x=xi_x, xi_y=np.array(xi_y), spin=spin, Fx=Fx, Fy=Fy, Mz=Mz,
                      Fx0=Fx0, Fy0=Fy0, Mz0=Mz0)


def axle_forces(wr: WheelRail, st: WheelState, y, psi, b: float, kappa, phi_d):
    """Lateral force and yaw moment of the wheel/rail forces on each axle, from wheel forces
    (independent of the matrix assembly; used to check equilibrium, eq 6.3)."""
    a = wr.a
    d0 = wr.delta0 if wr.gravity else 0.0
    Dl = wr.Delta if wr.gravity else 0.0
    Gm = wr.Gamma if wr.gravity else 0.0
    bstar = np.array([b, -b])
    kappa = np.asarray(kappa, float)[..., None]
    phi = np.asarray(phi_d, float)[..., None]
    N_l, N_r = st.N[..., 0], st.N[..., 1]
    Ny = -(N_l - N_r) * d0 - (N_l + N_r) * (Dl + Gm) * y / a  # eq 2.47
    F = st.Fy.sum(-1) + Ny + wr.M_w * G_ACC * phi
    M = (a * (st.Fx[..., 1] - st.Fx[..., 0]) + st.Mz.sum(-1)
         + (N_l + N_r) * a * d0 * (psi + bstar * kappa))  # eq 2.49
    return F, M


# --------------------------------------------------------------------------- suspension


@dataclass
class Suspension:
    """The suspension part of eq 4.1 for one model, batched over design points.

    ``K`` (..., n, n) suspension stiffness; ``e_kappa`` (..., n) suspension forcing per unit
    curvature (secondary yaw, C-75); ``e_phi`` (..., n) body weights' lateral components per unit
    cant deficiency (wheelset weights are in :func:`wheelrail_terms`).  ``K_spsi_idx`` is the ψ_t
    index (None for the 4-DOF truck), whose centre-plate spring may break away at ``T_spsi``.
    """

    dofs: tuple[str, ...]
    K: np.ndarray
    e_kappa: np.ndarray
    e_phi: np.ndarray
    K_spsi: float = 0.0
    T_spsi: float = np.inf
    l_s: float = 0.0
    psi_t: int | None = None
    wheel_rows: tuple[int, int, int, int] = (0, 1, 2, 3)
    notes: list[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return len(self.dofs)


def truck_suspension(p: ModelParameters, K_b=None, K_s=None, a_s=None) -> Suspension:
    """4-DOF truck (eqs 4.2, 4.3): eq 3.15 only; the car weight per axle rides on each wheelset.

    ``K_b``, ``K_s``, ``a_s`` (arrays, broadcast) override the parameter set for design maps.
    """
    K_b = p.K_b if K_b is None else K_b
    K_s = p.K_s if K_s is None else K_s
    a_s = p.a_s if a_s is None else a_s
    K = inter_wheelset_stiffness(K_b, K_s, a_s, p.b)
    shape = K.shape[:-2]
    e_k = np.zeros(shape + (4,))
    e_p = np.zeros(shape + (4,))
    # F_c/2 of eqs 4.2-4.3: the lateral unbalance of the load each axle carries, less the
    # wheelset's own weight (added with the wheel/rail terms).
    e_p[..., 0] = e_p[..., 2] = p.W_A - p.M_w * G_ACC
    return Suspension(TRUCK_DOFS, K, e_k, e_p)


def frame_lateral_stiffness(p: ModelParameters, K_b, K_s, chosen_K_py: float, k_b=0.0):
    """K_py per axlebox and inter-axle k_s of a frameless (R, UW) truck in the half car.

    The frame is needed to carry the car body; it takes ``chosen_K_py`` (or the case's K_py)
    unless K_s is below what that frame path alone gives (eq 3.2), in which case the frame alone
    realizes K_s (eq 3.10) and k_s = 0.  K_b and K_s of the wheelset pair are kept exactly; the
    primary yaw springs carry K_b − k_b (eq 3.1, ``k_b`` the direct inter-axle bending).
    """
    from railcli.model.suspension import shear_from_physical

    K_b, K_s = np.broadcast_arrays(np.asarray(K_b, float) - k_b, np.asarray(K_s, float))
    kpx = K_b / p.d_p**2
    kpy = np.full(K_b.shape, p.K_py if p.K_py is not None else chosen_K_py)
    frame = shear_from_physical(kpx, kpx, kpy, p.d_p, p.b)
    low = K_s < frame
    with np.errstate(divide="ignore", invalid="ignore"):
        kpy_c = K_s * K_b / (K_b - K_s * p.b**2)  # eq 3.10 with a_s = 0
    kpy = np.where(low, kpy_c, kpy)
    k_s = np.where(low, 0.0, K_s - frame)
    return kpy, k_s


def halfcar_suspension(p: ModelParameters, K_b=None, K_s=None, a_s=None,
                       chosen_K_py: float = 3.884e6) -> Suspension:
    """8-DOF truck + half car (C-70..C-77 suspension parts, forces of C.39-C.56).

    DOFs (y_w1, ψ_w1, y_w2, ψ_w2, y_t, ψ_t, y_c, φ_c).  Framed trucks (C, US, CD, USD): axlebox
    stiffnesses K_x1, K_x2, K_py from (K_b, K_s − k_s, a_s) by eqs 3.7, 3.10, where k_s is the
    parameter set's direct inter-axle shear (0 unless given; it stays the case's value when
    design arrays vary K_s, which is then the total shear: points with K_s ≤ k_s or beyond eq
    3.11 are NaN), placed at the shear centre a_s (eq 3.15).  R and UW: primary yaw springs
    K_px = K_b/d_p² (eq 3.1) and the rest of K_s as inter-axle k_s (eq 3.15 with a_s = 0), see
    :func:`frame_lateral_stiffness`.  Design arrays override the parameter set.
    """
    notes: list[str] = []
    given = K_b is not None or K_s is not None or a_s is not None
    K_b = np.asarray(p.K_b if K_b is None else K_b, float)
    K_s = np.asarray(p.K_s if K_s is None else K_s, float)
    a_s = np.asarray(p.a_s if a_s is None else a_s, float)
    K_b, K_s, a_s = np.broadcast_arrays(K_b, K_s, a_s)
    b, d_p = p.b, p.d_p
    framed = p.truck_type in ("C", "US", "CD", "USD")
    if not given:
        kx1 = np.full(K_b.shape, p.K_x1)
        kx2 = np.full(K_b.shape, p.K_x2)
        if framed or p.K_py is not None:
            kpy = np.full(K_b.shape, p.K_py)
            k_b = np.full(K_b.shape, p.k_b)
            k_s = np.full(K_b.shape, p.k_s)
        else:
            kpy, k_s = frame_lateral_stiffness(p, K_b, K_s, chosen_K_py, p.k_b)
            k_b = np.full(K_b.shape, p.k_b)
            notes.append(f"frame lateral primary K_py = {float(np.ravel(kpy)[0]):.4g} N/m per "
                         f"axlebox, inter-axle k_s = {float(np.ravel(k_s)[0]):.4g} N/m")
    elif framed:
        k_s = np.full(K_b.shape, p.k_s)  # direct inter-axle shear: the case's value
        K_f = K_s - k_s  # the frame's part of the total shear
        with np.errstate(divide="ignore", invalid="ignore"):
            kx1 = b * K_b / (d_p**2 * (b + a_s))
            kx2 = b * K_b / (d_p**2 * (b - a_s))
            kpy = K_f * K_b / (K_b - K_f * (b**2 - a_s**2))
        bad = ~(np.abs(a_s) < b) | ~(kpy > 0) | ~(K_f > 0)
        kpy = np.where(bad, np.nan, kpy)  # infeasible points (eqs 3.3, 3.11): NaN results
        k_b = np.zeros(K_b.shape)
    else:
        kx1 = kx2 = K_b / d_p**2
        kpy, k_s = frame_lateral_stiffness(p, K_b, K_s, chosen_K_py)
        k_b = np.zeros(K_b.shape)
    shape = K_b.shape
    n = 8
    K = np.zeros(shape + (n, n))
    c = p.Gamma / (2.0 * p.a)  # truck roll per unit (y1 + y2), C-39
    # force rows: F_row = -sum(K[row, col] x_col); write each force as coefficient vectors
    # primary lateral on wheelset i: P_i = -2K_py (y_i - y_t - b_i ψ_t - h_tp c (y1 + y2))
    for row, bi in ((0, b), (2, -b)):
        dv = np.zeros(n)
        dv[row] += 1.0
        dv[0] -= p.h_tp * c
        dv[2] -= p.h_tp * c
        dv[4] -= 1.0
        dv[5] -= bi
        k2 = 2.0 * kpy
        # on wheelset i (row), on frame lateral (4, opposite), on frame yaw (5: -b_i P_i)
        K[..., row, :] += k2[..., None] * dv
        K[..., 4, :] -= k2[..., None] * dv
        K[..., 5, :] -= bi * k2[..., None] * dv
    # primary yaw on wheelset i: Q_i = -2 K_xi d_p² (ψ_i - ψ_t)
    for row, kx in ((1, kx1), (3, kx2)):
        kk = 2.0 * kx * d_p**2
        K[..., row, row] += kk
        K[..., row, 5] -= kk
        K[..., 5, row] -= kk
        K[..., 5, 5] += kk
    # inter-axle bending/shear: R, UW (a_s = 0) and a framed truck's direct shear at the shear
    # centre a_s (eq 3.15)
    a_i = a_s if framed else np.zeros(shape)
    K[..., :4, :4] += inter_wheelset_stiffness(k_b, k_s, a_i, b)
    # secondary lateral (2 sides): S = -2K_sy (y_t - h_ts φ_t - y_c - h_cs φ_c) on the frame
    sv = np.zeros(n)
    sv[4] += 1.0
    sv[0] -= p.h_ts * c
    sv[2] -= p.h_ts * c
    sv[6] -= 1.0
    sv[7] -= p.h_cs
    ksy = 2.0 * p.K_sy
    K[..., 4, :] += ksy * sv
    K[..., 6, :] -= ksy * sv          # -S on the car body (C-76)
    K[..., 7, :] -= p.h_cs * ksy * sv  # its roll moment about the body c.g. (C-77)
    # secondary vertical (roll): -2 K_sz d_s² (φ_c - φ_t) on the car body (C-77)
    kz = 2.0 * p.K_sz * p.d_s**2
    K[..., 7, 7] += kz
    K[..., 7, 0] -= kz * c
    K[..., 7, 2] -= kz * c
    # secondary yaw (centre plate): -K_sψ (ψ_t - l_s/R) on the frame (C-55, C-75)
    K[..., 5, 5] += p.K_spsi
    e_k = np.zeros(shape + (n,))
    e_k[..., 5] = p.K_spsi * p.l_s
    e_p = np.zeros(shape + (n,))
    e_p[..., 4] = p.M_t * G_ACC
    e_p[..., 6] = 0.5 * p.M_c * G_ACC
    return Suspension(HALFCAR_DOFS, K, e_k, e_p, K_spsi=p.K_spsi, T_spsi=p.T_spsi, l_s=p.l_s,
                      psi_t=5, notes=notes)


def wheelrail_from_params(p: ModelParameters, *, gravity: bool, spin: bool,
                          spin_in_lateral: bool = True) -> WheelRail:
    return WheelRail(
        a=p.a, r0=p.r0, lam=p.lam, delta0=p.delta0, Delta=p.Delta, Gamma=p.Gamma, N_w=p.N_w,
        h_cg=p.h_cg, M_w=p.M_w, f11=p.f11, f22=p.f22, f23=p.f23, f33=p.f33, mu=p.mu,
        f11_axle=(getattr(p, "f11_lead_factor", 1.0), p.f11_trail_factor), gravity=gravity, spin=spin,
        spin_in_lateral=spin_in_lateral,
    )


def assemble(sus: Suspension, wr: WheelRail, b: float, kappa, phi_d, secants, cp_secant=None):
    """Full ``K`` (..., n, n) and forcing ``F`` (..., n) of eq 4.1 at curvature ``kappa`` and
    cant deficiency ``phi_d`` (arrays broadcast with the design points), for given secant
    factors of the creep coefficients (and of the centre-plate spring, ``cp_secant``)."""
    kappa = np.asarray(kappa, float)
    phi_d = np.asarray(phi_d, float)
    Kw, Fw = wheelrail_terms(wr, b, kappa, phi_d, secants)
    shape = np.broadcast_shapes(sus.K.shape[:-2], Kw.shape[:-3])
    K = np.array(np.broadcast_to(sus.K, shape + sus.K.shape[-2:]))
    F = (np.broadcast_to(sus.e_kappa, shape + (sus.n,)) * kappa[..., None]
         + np.broadcast_to(sus.e_phi, shape + (sus.n,)) * phi_d[..., None])
    if sus.psi_t is not None and cp_secant is not None:
        j = sus.psi_t
        dk = (np.asarray(cp_secant) - 1.0) * sus.K_spsi
        K[..., j, j] += dk
        F[..., j] += dk * sus.l_s * kappa
    r = sus.wheel_rows
    for i in range(2):
        iy, ip = r[2 * i], r[2 * i + 1]
        K[..., iy, iy] += Kw[..., i, 0, 0]
        K[..., iy, ip] += Kw[..., i, 0, 1]
        K[..., ip, iy] += Kw[..., i, 1, 0]
        K[..., ip, ip] += Kw[..., i, 1, 1]
        F[..., iy] += Fw[..., i, 0]
        F[..., ip] += Fw[..., i, 1]
    return K, F


def curving_matrices(sus: Suspension, wr: WheelRail, b: float, phi_d: float = 0.0):
    """``K`` and ``E`` of eq 4.1 (linear creep, no saturation): ``K X = E (1/R, φ_d)``.

    With the load shift the coefficients depend on φ_d; ``K`` is evaluated at ``phi_d`` and the
    second column of ``E`` is the forcing per unit cant deficiency linearized there.  Batched over
    the suspension's design points; solve for many curvatures at once with
    ``np.linalg.solve(K, E @ [[κ...], [φ_d...]])``.
    """
    sec = unit_secants(())
    K, F1 = assemble(sus, wr, b, 1.0, phi_d, sec)
    _, F0 = assemble(sus, wr, b, 0.0, phi_d, sec)
    h = 1e-6
    _, Fp = assemble(sus, wr, b, 0.0, phi_d + h, sec)
    _, Fm = assemble(sus, wr, b, 0.0, phi_d - h, sec)
    E = np.stack([F1 - F0, (Fp - Fm) / (2 * h)], axis=-1)
    return K, E

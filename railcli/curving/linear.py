"""Linear steady-state curving (thesis Chapter 4): equilibrium of eq 4.1 off and on the flange.

``K X = E {1/R, φ_d}`` is solved for the 4-DOF two-axle truck (eqs 4.2, 4.3) or the 8-DOF truck +
half car (Appendix C.7), batched over curvatures and design points.  Creep forces are saturated
by iteration with the law ``[creep] law`` names (Vermeulen–Johnson by default, Appendix D): each
wheel's coefficients get a secant factor F_law(ξ)/F_lin(ξ) at the current creepages, the linear
system is re-solved, until the factors settle.  The centre-plate (secondary yaw) spring of the
half car breaks away at T_sψ (C-55, C-56) the same way.

Off the flange the lead wheelset is free; on the flange (§4.4) its lateral displacement is
pinned at the flange clearance and the flange force is the constraint force.  The off-flange limit
(§4.3) is the curvature at which the free lead wheelset reaches the clearance.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from railcli.analyses.base import SolverError
from railcli.model.halfcar import (
    Suspension,
    WheelRail,
    WheelState,
    assemble,
    axle_forces,
    halfcar_suspension,
    truck_suspension,
    unit_secants,
    wheel_state,
    wheelrail_from_params,
)
from railcli.model.params import ModelParameters

Flange = Literal["free", "pinned", "auto"]


def law_has_lateral_spin(law: str) -> bool:
    """Whether the law's linear limit carries f23 φ in F_y (probed numerically)."""
    from railcli.creep.laws import creep_forces

    f = creep_forces(law, 0.0, 0.0, 1e-6, N=1e5, mu=1e6, f11=1e7, f22=1e7, f23=1e4, f33=1e2)
    return bool(abs(float(f.Fy)) > 0.0)


@dataclass
class CurvingModel:
    """One curving model of one parameter set (optionally with arrays of design points)."""

    p: ModelParameters
    sus: Suspension
    wr: WheelRail
    #: creep law used to saturate, or None for linear creep
    law: str | None
    #: centre-plate break-away at T_sψ (half car only)
    breakaway: bool = True
    tol: float = 1e-10
    max_iter: int = 300

    @property
    def b(self) -> float:
        return self.p.b

    @classmethod
    def build(cls, p: ModelParameters, *, model: str = "halfcar", saturation: bool = True,
              law: str = "vermeulen_johnson", gravity: bool | None = None,
              spin: bool | None = None, breakaway: bool = True, frame_K_py: float = 3.884e6,
              K_b=None, K_s=None, a_s=None) -> CurvingModel:
        """``gravity``/``spin`` None: as the thesis' model (off for the truck, eqs 4.2-4.3; on
        for the half car, C-70..C-73)."""
        thesis = model == "halfcar"
        gravity = thesis if gravity is None else gravity
        spin = thesis if spin is None else spin
        lat = law_has_lateral_spin(law) if saturation else True
        wr = wheelrail_from_params(p, gravity=gravity, spin=spin, spin_in_lateral=lat)
        if model == "truck":
            sus = truck_suspension(p, K_b, K_s, a_s)
        elif model == "halfcar":
            sus = halfcar_suspension(p, K_b, K_s, a_s, chosen_K_py=frame_K_py)
        else:
            raise ValueError(f"unknown curving model {model!r}")
        return cls(p, sus, wr, law if saturation else None, breakaway and thesis)


@dataclass
class CurvingSolution:
    """Equilibrium at an array of points (shape ``shape``)."""

    X: np.ndarray  #: (..., n) displacements (m, rad)
    kappa: np.ndarray  #: signed curvature 1/R, 1/m
    phi_d: np.ndarray
    flange_force: np.ndarray  #: constraint force on the lead wheelset, N (signed, 0 when free)
    on_flange: np.ndarray  #: bool
    #: constraint force of the low-rail flange on the trailing wheelset, N (0 when free)
    trail_flange_force: np.ndarray
    trail_on_flange: np.ndarray  #: bool
    wheels: WheelState
    centre_plate_moment: np.ndarray  #: secondary yaw moment on the frame, N·m (0 for the truck)
    iterations: int
    dofs: tuple[str, ...] = field(default_factory=tuple)

    @property
    def y(self) -> np.ndarray:
        return self.X[..., [0, 2]]

    @property
    def psi(self) -> np.ndarray:
        return self.X[..., [1, 3]]

    def aoa(self, b: float) -> np.ndarray:
        """Angle of attack ψ_i + b*_i/R of both axles, rad (Appendix A)."""
        return self.psi + np.array([b, -b]) * self.kappa[..., None]


def _solve_system(K, F, pins=()):
    """Solve K X = F with some displacements prescribed: ``pins`` is a sequence of
    (dof index, value, mask); where ``mask`` holds, X[dof] = value and the unknown on that
    column becomes the constraint (flange) force acting on row ``dof``.  Returns X and the
    constraint force of every pin (0 where its mask is False)."""
    pins = [(i, v, m) for i, v, m in pins if np.any(m)]
    if not pins:
        return np.linalg.solve(K, F[..., None])[..., 0], [np.zeros(F.shape[:-1])]
    A = K.copy()
    rhs = F.copy()
    for i, value, mask in pins:
        col = np.zeros(F.shape[-1])
        col[i] = -1.0
        rhs = np.where(mask[..., None], rhs - K[..., :, i] * value[..., None], rhs)
        A[..., :, i] = np.where(mask[..., None], col, A[..., :, i])
    Z = np.linalg.solve(A, rhs[..., None])[..., 0]
    X = Z.copy()
    forces = []
    for i, value, mask in pins:
        forces.append(np.where(mask, Z[..., i], 0.0))
        X[..., i] = np.where(mask, value, Z[..., i])
    return X, forces


def _pin_forces(pins, forces, shape):
    """Constraint forces of the lead (dof 0) and trailing (dof 2) wheelsets."""
    out = {0: np.zeros(shape), 2: np.zeros(shape)}
    for (i, _, _), f in zip([p for p in pins if np.any(p[2])], forces, strict=False):
        out[i] = f
    return out[0], out[2]


def solve(model: CurvingModel, kappa, phi_d=0.0, *, flange: Flange = "auto",
          relax: float = 1.0) -> CurvingSolution:
    """Equilibrium at signed curvatures ``kappa`` (1/m) and cant deficiencies ``phi_d`` (rad),
    broadcast against the model's design points.  Raises SolverError if the saturation
    iteration does not settle."""
    sus, wr, b = model.sus, model.wr, model.b
    shape = np.broadcast_shapes(np.shape(kappa), np.shape(phi_d), sus.K.shape[:-2])
    kappa = np.broadcast_to(np.asarray(kappa, float), shape)
    phi_d = np.broadcast_to(np.asarray(phi_d, float), shape)
    clearance = model.p.flange_clearance
    pin_value = np.sign(kappa) * clearance  # lead wheelset: flange at the high rail
    pin_trail = -pin_value  # trailing wheelset: flange at the low rail
    sec = unit_secants(shape)
    cp = np.ones(shape)
    use_cp = model.breakaway and sus.psi_t is not None and np.isfinite(sus.T_spsi)
    iterate = model.law is not None or use_cp
    pinned = np.zeros(shape, bool) if flange != "pinned" else np.ones(shape, bool)
    trail = np.zeros(shape, bool)
    n_it = 0
    for n_it in range(1, model.max_iter + 1):  # noqa: B007
        K, F = assemble(sus, wr, b, kappa, phi_d, sec, cp if use_cp else None)
        pins = [(0, pin_value, pinned), (2, pin_trail, trail)]
        X, forces = _solve_system(K, F, pins)
        if flange != "free":
            newly = False
            if flange == "auto":
                over = np.sign(kappa) * X[..., 0] > clearance
                newly = np.any(over & ~pinned)
                pinned = pinned | over
            over_t = -np.sign(kappa) * X[..., 2] > clearance  # trailing axle on the low rail
            newly = newly or np.any(over_t & ~trail)
            trail = trail | over_t
            if newly:
                continue
        if not iterate:
            break
        y, psi = X[..., [0, 2]], X[..., [1, 3]]
        st = wheel_state(wr, b, kappa, phi_d, sec, y, psi, model.law)
        change = 0.0
        if model.law is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                new = np.stack([
                    np.where(np.abs(st.Fx0) > 1e-9, st.Fx / st.Fx0, 1.0),
                    np.where(np.abs(st.Fy0) > 1e-9, st.Fy / st.Fy0, 1.0),
                    np.where(np.abs(st.Mz0) > 1e-12, st.Mz / st.Mz0, 1.0),
                ], axis=-1)
            new = np.clip(new, 1e-6, 1.0)
            change = float(np.nanmax(np.abs(new - sec))) if new.size else 0.0
            sec = sec + relax * (new - sec)
        if use_cp:
            j = sus.psi_t
            M = sus.K_spsi * (X[..., j] - sus.l_s * kappa)  # linear spring moment K δ
            # secant: the spring carries cp K δ = sat(K δ), |sat| <= T_sψ (C-55, C-56)
            cp_new = np.minimum(1.0, sus.T_spsi / np.maximum(np.abs(M), 1e-300))
            change = max(change, float(np.nanmax(np.abs(cp_new - cp))) if cp.size else 0.0)
            cp = cp + relax * (cp_new - cp)
        if change < model.tol:
            break
    else:
        raise SolverError(
            f"linear curving: creep saturation / centre-plate iteration did not converge in "
            f"{model.max_iter} iterations (friction μ = {wr.mu} too low for the curvature?)")
    if np.any(~np.isfinite(X) & np.isfinite(np.asarray(sus.K).sum(axis=(-1, -2)))[..., None]):
        raise SolverError("linear curving: singular equilibrium matrix")
    y, psi = X[..., [0, 2]], X[..., [1, 3]]
    st = wheel_state(wr, b, kappa, phi_d, sec, y, psi, model.law)
    if sus.psi_t is not None:
        Mcp = -(cp if use_cp else 1.0) * sus.K_spsi * (X[..., sus.psi_t] - sus.l_s * kappa)
    else:
        Mcp = np.zeros(shape)
    Ff, Ft = _pin_forces(pins, forces, shape)
    return CurvingSolution(X=X, kappa=kappa, phi_d=phi_d, flange_force=Ff, on_flange=pinned,
                           trail_flange_force=Ft, trail_on_flange=trail,
                           wheels=st, centre_plate_moment=Mcp, iterations=n_it, dofs=sus.dofs)


def offflange_curvature(model: CurvingModel, phi_d=0.0, *, tol: float = 1e-9,
                        max_iter: int = 60) -> np.ndarray:
    """Curvature 1/R (1/m) at which the free lead wheelset reaches the flange clearance (§4.3),
    batched over design points.  With linear creep and φ_d = 0 the displacement is proportional
    to 1/R; with saturation (or cant deficiency) a batched secant iteration finds the root.
    NaN where the lead wheelset moves inwards (no flange contact)."""
    c = model.p.flange_clearance
    lin = CurvingModel(model.p, model.sus, model.wr, None, False)
    k1 = 1.0e-3
    y0 = solve(lin, 0.0, phi_d, flange="free").X[..., 0]
    y1 = solve(lin, k1, phi_d, flange="free").X[..., 0]
    slope = (y1 - y0) / k1
    with np.errstate(divide="ignore", invalid="ignore"):
        k_lin = np.where(slope > 0, (c - y0) / slope, np.nan)
    if model.law is None and not model.breakaway:
        return k_lin
    ka = np.where(np.isfinite(k_lin), k_lin, 1e-3)
    fa = solve(model, ka, phi_d, flange="free").X[..., 0] - c
    kb = ka * 0.9
    fb = solve(model, kb, phi_d, flange="free").X[..., 0] - c
    for _ in range(max_iter):
        with np.errstate(divide="ignore", invalid="ignore"):
            step = fb * (kb - ka) / (fb - fa)
        step = np.where(np.isfinite(step), step, 0.0)
        kn = np.clip(kb - step, 0.2 * kb, 5.0 * kb)
        ka, fa = kb, fb
        kb = kn
        fb = solve(model, kb, phi_d, flange="free").X[..., 0] - c
        if np.nanmax(np.abs(fb)) < tol * max(c, 1e-3):
            break
    else:
        raise SolverError("off-flange limit: secant iteration on the curvature did not converge")
    return np.where(np.isfinite(k_lin), kb, np.nan)


def moment_balance(model: CurvingModel, sol: CurvingSolution) -> np.ndarray:
    """Residual of the centre-plate moment balance, eq 6.3: M_cp + b (F_1 − F_2) + M_w1 + M_w2,
    N·m, from the wheel forces at the solution, flange forces included."""
    b = model.b
    F, M = axle_forces(model.wr, sol.wheels, sol.y, sol.psi, b, sol.kappa, sol.phi_d)
    F1 = F[..., 0] + sol.flange_force
    F2 = F[..., 1] + sol.trail_flange_force
    return sol.centre_plate_moment + b * (F1 - F2) + M[..., 0] + M[..., 1]

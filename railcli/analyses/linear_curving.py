"""``analysis = "linear_curving"``: steady curving with linear wheel/rail geometry (Chapter 4).

Off the flange (§4.3): lead wheelset lateral displacement versus curvature (Fig 4.4), the
curvature at which it reaches the flange clearance (``offflange_curvature_deg``) and the tread wear
index of the lead outer wheel (Fig 4.5).  On the flange (§4.4): the lead wheelset pinned at the
clearance, the flange force as the constraint force, angle of attack and flange wear index
(Figs 4.15-4.18).  Model: ``[analysis.linear_curving] model`` = 'halfcar' (8 DOF, App. C.7) or
'truck' (4 DOF, eqs 4.2-4.3); creep saturated by ``[creep] law`` (Appendix D by default).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from railcli.analyses.base import AnalysisResult, AnalysisSpec, Figure, RunContext, Scalar, Table
from railcli.case.schema import Case
from railcli.curving.common import (
    curvature_grid,
    elkins_allen_wear,
    flange_wear_index,
    radius_to_degrees,
    tread_wear_index,
)
from railcli.curving.linear import CurvingModel, moment_balance, offflange_curvature, solve
from railcli.curving.steering import steering_report
from railcli.model.params import ModelParameters

EQUATIONS = ["4.1", "4.2", "4.3", "3.15", "2.17", "2.18", "2.19", "2.20", "2.21", "2.22", "2.23",
             "2.24", "2.25", "2.26", "2.27", "2.28", "2.47", "2.48", "2.49", "C-70", "C-71",
             "C-72", "C-73", "C-74", "C-75", "C-76", "C-77", "D-1", "D-7", "4.6", "6.3"]


def build_model(case: Case, p: ModelParameters | None = None, **design) -> CurvingModel:
    """The curving model a case asks for (``design``: K_b, K_s, a_s arrays for maps)."""
    p = p or ModelParameters.from_case(case)
    o = case.analysis.linear_curving
    return CurvingModel.build(
        p, model=o.model, saturation=o.saturation, law=case.creep.law,
        gravity=o.gravitational_stiffness, spin=o.spin_creep,
        breakaway=o.centre_plate_breakaway, frame_K_py=o.frame_K_py, **design)


def _hand(case: Case) -> float:
    return 1.0 if case.track.hand == "right" else -1.0


def run(case: Case, ctx: RunContext) -> AnalysisResult:
    o = case.analysis.linear_curving
    p = ModelParameters.from_case(case)
    model = build_model(case, p)
    s = _hand(case)
    phi = s * case.track.cant_deficiency
    D, R = curvature_grid(o.curvature_min_deg, o.curvature_max_deg, o.n_curvatures)
    with np.errstate(divide="ignore"):
        kappa = s / R
    res = AnalysisResult("linear_curving", equations=list(EQUATIONS),
                         citations=["narayanaswamy1998", "wickens1965", "vermeulen1964"])
    res.warnings.extend(model.sus.notes)
    ctx.log(f"linear curving: {o.model} model, {o.n_curvatures} curvatures")
    free = solve(model, kappa, phi, flange="free")
    sol = solve(model, kappa, phi, flange="auto")
    b = p.b
    aoa = sol.aoa(b)
    outer = 0 if s > 0 else 1  # the outer wheel: left on a right-hand curve
    st = sol.wheels
    tread = tread_wear_index(st.N[:, 0, outer], st.xi_x[:, 0, outer], st.xi_y[:, 0, outer])
    ff = -s * sol.flange_force  # pressing force of the flange, N (>= 0)
    fwi = flange_wear_index(ff, aoa[:, 0])
    ea = elkins_allen_wear(st.Fx[:, 0, outer], st.Fy[:, 0, outer], st.xi_x[:, 0, outer],
                           st.xi_y[:, 0, outer])
    res.tables.append(Table("offflange", {
        "curvature_deg": D, "radius_m": R,
        "y_lead_mm": 1e3 * s * free.y[:, 0], "y_trail_mm": 1e3 * s * free.y[:, 1],
        "aoa_lead_mrad": 1e3 * s * free.aoa(b)[:, 0],
        "aoa_trail_mrad": 1e3 * s * free.aoa(b)[:, 1],
        "flange_clearance_mm": np.full(D.shape, 1e3 * p.flange_clearance),
    }))
    res.tables.append(Table("curving", {
        "curvature_deg": D, "radius_m": R,
        "on_flange": sol.on_flange.astype(int),
        "y_lead_mm": 1e3 * s * sol.y[:, 0], "y_trail_mm": 1e3 * s * sol.y[:, 1],
        "psi_lead_mrad": 1e3 * s * sol.psi[:, 0], "psi_trail_mrad": 1e3 * s * sol.psi[:, 1],
        "aoa_lead_mrad": 1e3 * s * aoa[:, 0], "aoa_trail_mrad": 1e3 * s * aoa[:, 1],
        "flange_force_N": ff,
        "lateral_creep_force_lead_N": s * st.Fy[:, 0].sum(-1),
        "tread_wear_index_N": tread,
        "flange_wear_index_N_rad": fwi,
        "elkins_allen_lead_outer_N": ea,
        "centre_plate_moment_N_m": s * sol.centre_plate_moment,
        "moment_balance_residual_N_m": moment_balance(model, sol),
    }))
    k_off = float(offflange_curvature(model, phi))
    if np.isfinite(k_off):
        res.scalars["offflange_curvature_deg"] = float(radius_to_degrees(1.0 / k_off))
        res.scalars["offflange_radius_m"] = 1.0 / k_off
    else:
        res.scalars["offflange_curvature_deg"] = None
        res.scalars["offflange_radius_m"] = None
        res.warnings.append("the lead wheelset does not move towards the flange: no limit")
    rep = steering_report(p)
    res.scalars["a_ps_m"] = rep.a_ps
    res.scalars["perfect_steering_reachable"] = rep.reachable
    if p.truck_type in ("US", "USD") and not rep.reachable:
        res.warnings.append(rep.message)
    if case.track.R is not None:
        k = s / case.track.R
        one = solve(model, k, phi, flange="auto")
        res.scalars["track_curvature_deg"] = float(radius_to_degrees(case.track.R))
        res.scalars["y_lead_mm"] = float(1e3 * s * one.y[0])
        res.scalars["aoa_lead_mrad"] = float(1e3 * s * one.aoa(b)[0])
        res.scalars["flange_force_N"] = float(-s * one.flange_force)
        res.scalars["flange_wear_index_N_rad"] = float(
            flange_wear_index(-s * one.flange_force, one.aoa(b)[0]))
    if np.any(s * sol.y[:, 1] < -p.flange_clearance):
        res.warnings.append("the trailing wheelset passes the inner flange clearance somewhere "
                            "in the range (not modelled: only the lead wheelset is pinned)")
    res.solver = {"model": o.model, "saturation": o.saturation, "law": case.creep.law,
                  "max_iterations": int(max(free.iterations, sol.iterations)),
                  "gravitational_stiffness": model.wr.gravity, "spin_creep": model.wr.spin,
                  "centre_plate_breakaway": model.breakaway}
    res.extra["truck_type"] = p.truck_type
    return res


def run_batch(cases: Sequence[Case]) -> list[dict[str, Scalar]]:
    """Off-flange limit (and a_ps) of many cases at once: cases that differ only in K_b, K_s,
    a_s are solved in one vectorized call; others in groups."""
    out: list[dict[str, Scalar] | None] = [None] * len(cases)
    groups: dict[tuple, list[int]] = {}
    params = []
    for i, c in enumerate(cases):
        p = ModelParameters.from_case(c)
        params.append(p)
        # a framed truck's direct inter-axle k_s is an input (kept in the key); for R / UW it
        # follows from K_s
        framed = p.truck_type in ("C", "CD", "US", "USD")
        key_p = p.replace(K_b=0.0, K_s=0.0, a_s=0.0, K_x1=0.0, K_x2=0.0, K_py=None,
                          k_s=p.k_s if framed else 0.0)
        key = (key_p, c.analysis.linear_curving.model_dump_json(), c.creep.law,
               c.track.cant_deficiency, c.track.hand)
        groups.setdefault(key, []).append(i)
    for idx in groups.values():
        c0, p0 = cases[idx[0]], params[idx[0]]
        Kb = np.array([params[i].K_b for i in idx])
        Ks = np.array([params[i].K_s for i in idx])
        As = np.array([params[i].a_s for i in idx])
        s = _hand(c0)
        if p0.K_py is not None and p0.truck_type in ("R", "UW"):
            # physical lateral primary given: per-case suspensions (rare in maps)
            k = np.array([float(offflange_curvature(build_model(cases[i], params[i]),
                                                     s * c0.track.cant_deficiency)) for i in idx])
        else:
            model = build_model(c0, p0, K_b=Kb, K_s=Ks, a_s=As)
            k = offflange_curvature(model, s * c0.track.cant_deficiency)
        D = radius_to_degrees(1.0 / k)
        a_ps = Kb * p0.r0 / (p0.f11 * p0.a * p0.lam)
        for j, i in enumerate(idx):
            ok = bool(np.isfinite(k[j]))
            out[i] = {"offflange_curvature_deg": float(D[j]) if ok else None,
                      "offflange_radius_m": float(1.0 / k[j]) if ok else None,
                      "a_ps_m": float(a_ps[j])}
    return out  # type: ignore[return-value]


def plot(result: AnalysisResult, case: Case) -> list[Figure]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs: list[Figure] = []
    t = result.table("offflange").columns
    cv = result.table("curving").columns
    typ = result.extra.get("truck_type", "")
    D = np.asarray(t["curvature_deg"])

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(D, t["y_lead_mm"], label=f"{typ} truck, lead wheelset")
    ax.axhline(t["flange_clearance_mm"][0], color="k", ls="--", lw=0.8, label="flange clearance")
    lim = result.scalars.get("offflange_curvature_deg")
    if lim is not None:
        ax.axvline(lim, color="C3", ls=":", lw=1, label=f"off-flange limit {lim:.2f}°")
    ax.set(xlabel="curvature (degrees, 100 ft chord)", ylabel="lateral displacement (mm)",
           title="Lead wheelset lateral displacement (Fig 4.4)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs.append(Figure("lead_lateral_displacement", fig, "offflange"))

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(cv["curvature_deg"], cv["tread_wear_index_N"], label=f"{typ} truck")
    ax.set(xlabel="curvature (degrees)", ylabel="tread wear index N·|ξ| (N)",
           title="Tread wear index, lead outer wheel (Fig 4.5)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs.append(Figure("tread_wear_index", fig, "curving"))

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(cv["curvature_deg"], cv["aoa_lead_mrad"], label="lead")
    ax.plot(cv["curvature_deg"], cv["aoa_trail_mrad"], label="trail")
    ax.set(xlabel="curvature (degrees)", ylabel="angle of attack (mrad)",
           title=f"Angle of attack, {typ} truck (Figs 4.15, 4.17)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs.append(Figure("angle_of_attack", fig, "curving"))

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(cv["curvature_deg"], cv["flange_wear_index_N_rad"], label=f"{typ} truck")
    ax2 = ax.twinx()
    ax2.plot(cv["curvature_deg"], np.asarray(cv["flange_force_N"]) / 1e3, "C1--",
             label="flange force")
    ax.set(xlabel="curvature (degrees)", ylabel="flange wear index (N·rad)",
           title="Flange wear index (Figs 4.16, 4.18)")
    ax2.set_ylabel("flange force (kN)")
    ax.grid(True, alpha=0.3)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left")
    figs.append(Figure("flange_wear_index", fig, "curving"))
    return figs


SPEC = AnalysisSpec(
    name="linear_curving",
    description="linear steady-state curving: off-flange limit, on-flange AOA and wear (Ch. 4)",
    run=run, plot=plot, run_batch=run_batch,
)

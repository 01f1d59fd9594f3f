"""Equivalent conicity (EN 15302) and the linearized geometry of thesis eqs 2.1-2.3.

* :func:`equivalent_conicity` with ``method="harmonic"`` (alias ``"integration"``; EN 15302
  Annex B): the wheelset's kinematic (Klingel) equation with the nonlinear Δr function,
  y'' = −Δr(y) / (2 e0 r0), is integrated exactly through its energy integral.  A motion of
  amplitude ŷ about the equilibrium y_eq (Δr(y_eq) = 0) has the wavelength
  L = 2π √(e0 r0 / tan γe) of the Klingel formula (facts.md §5a), which gives
  tan γe = π² / I², I = ∫ dy / √(V(y_eq+ŷ) − V(y)),  V(y) = ∫_{y_eq}^{y} Δr;
  e0 r0 cancels.  A cone gives tan γe = λ exactly.
* ``method="regression"`` (Annex C): linear regression of Δr(y) = 2 tan γe · y + c over
  y_eq ± ŷ, each point weighted by the time a sinusoid of amplitude ŷ spends there
  (1/√(ŷ² − y²)), i.e. the regression over a harmonic oscillation sampled evenly in time.
  (The standard's text was not at hand: this weighting is railcli's reading of Annex C.)
* :func:`linearize`: λ, δ0, Δ, Γ of eqs 2.1-2.3 by least squares over |y| ≤ fit_amplitude:
  r_l − r_r = 2λy, (δ_l − δ_r)/2 = (Δ/a) y, φ_w = (Γ/a) y; δ0 = (δ_l + δ_r)/2 at y = 0.
* :func:`flange_clearance`: the smallest |y| at which a contact angle reaches
  ``flange_angle`` (default 45°): the start of flange contact.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from railcli.contact.geometry import ContactTable

N_QUAD = 400  #: quadrature points per amplitude


@dataclass(frozen=True)
class LinearGeometry:
    """Linearized wheel/rail geometry (thesis eqs 2.1-2.3), SI units."""

    conicity: float  #: λ, -
    delta0: float  #: δ0, rad
    Delta: float  #: Δ, -
    Gamma: float  #: Γ, -
    a: float  #: half contact distance used for Δ and Γ, m
    fit_amplitude: float  #: half-range of the fit, m


def _fit_slope(y: np.ndarray, v: np.ndarray) -> float:
    A = np.column_stack([y, np.ones_like(y)])
    return float(np.linalg.lstsq(A, v, rcond=None)[0][0])


def linearize(table: ContactTable, fit_amplitude: float, a: float | None = None) -> LinearGeometry:
    """λ, δ0, Δ, Γ fitted over |y| ≤ ``fit_amplitude`` (``a`` defaults to ``table.a``)."""
    if fit_amplitude <= 0 or fit_amplitude > np.max(np.abs(table.y)) + 1e-12:
        raise ValueError(
            f"fit_amplitude {fit_amplitude * 1e3:g} mm is outside the table "
            f"(|y| ≤ {np.max(np.abs(table.y)) * 1e3:g} mm)"
        )
    a = table.a if a is None else a
    y = np.linspace(-fit_amplitude, fit_amplitude, 201)
    v = table.at(y)
    lam = 0.5 * _fit_slope(y, v["delta_r"])
    Delta = a * _fit_slope(y, 0.5 * (v["delta_left"] - v["delta_right"]))
    Gamma = a * _fit_slope(y, v["roll"])
    c = table.at(np.array([0.0]))
    delta0 = float(0.5 * (c["delta_left"][0] + c["delta_right"][0]))
    return LinearGeometry(lam, delta0, Delta, Gamma, a, fit_amplitude)


def _equilibrium(y: np.ndarray, dr: np.ndarray) -> float:
    i = np.nonzero(np.diff(np.sign(dr)) > 0)[0]
    if i.size == 0:
        return 0.0
    j = i[np.argmin(np.abs(y[i]))]
    return float(np.interp(0.0, [dr[j], dr[j + 1]], [y[j], y[j + 1]]))


def equivalent_conicity(
    table: ContactTable,
    amplitudes: np.ndarray,
    method: Literal["harmonic", "integration", "regression"] = "harmonic",
) -> np.ndarray:
    """tan γe at each amplitude (m) by EN 15302 Annex B or C; NaN beyond the table."""
    amp = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    yf = np.linspace(table.y[0], table.y[-1], max(4001, 20 * len(table.y)))
    dr = np.interp(yf, table.y, table.delta_r)
    y_eq = _equilibrium(yf, dr)
    theta = (np.arange(N_QUAD) + 0.5) / N_QUAD * np.pi - 0.5 * np.pi  # midpoints
    if method == "regression":
        ys = y_eq + amp[:, None] * np.sin(theta)[None, :]  # evenly spaced in time
        ok = (ys.min(axis=1) >= table.y[0]) & (ys.max(axis=1) <= table.y[-1])
        d = np.interp(ys, table.y, table.delta_r)
        u = ys - ys.mean(axis=1, keepdims=True)
        slope = (u * (d - d.mean(axis=1, keepdims=True))).sum(1) / (u * u).sum(1)
        return np.where(ok, 0.5 * slope, np.nan)
    if method not in ("harmonic", "integration"):
        raise ValueError(f"unknown method {method!r}")
    V = np.concatenate([[0.0], np.cumsum(0.5 * (dr[1:] + dr[:-1]) * np.diff(yf))])
    V = V - np.interp(y_eq, yf, V)
    y_top = y_eq + amp
    ok = y_top <= yf[-1]
    E = np.interp(y_top, yf, V)
    # lower turning point: V decreasing on [y[0], y_eq]
    left = yf <= y_eq
    yl, Vl = yf[left][::-1], V[left][::-1]  # V increasing with distance from y_eq
    ok &= E <= Vl[-1]
    y_bot = np.interp(E, Vl, yl)
    mid, half = 0.5 * (y_top + y_bot), 0.5 * (y_top - y_bot)
    yy = mid[:, None] + half[:, None] * np.sin(theta)[None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        dv = np.maximum(E[:, None] - np.interp(yy, yf, V), 1e-300)
        integ = (half[:, None] * np.cos(theta)[None, :] / np.sqrt(dv)).sum(1) * (np.pi / N_QUAD)
        tg = np.pi**2 / integ**2
    return np.where(ok, tg, np.nan)


def flange_clearance(table: ContactTable, flange_angle: float = np.pi / 4) -> float:
    """Smallest |y| (m) where a wheel's contact angle reaches ``flange_angle``; NaN if never."""
    out = []
    for sign, d in ((1.0, table.delta_left), (-1.0, table.delta_right)):
        sel = sign * table.y >= 0
        ys, ds = sign * table.y[sel], d[sel]
        order = np.argsort(ys)
        ys, ds = ys[order], ds[order]
        hit = np.nonzero(ds >= flange_angle)[0]
        if hit.size:
            j = hit[0]
            out.append(
                float(ys[0]) if j == 0 else float(np.interp(flange_angle, ds[j - 1 : j + 1],
                                                            ys[j - 1 : j + 1]))
            )
    return min(out) if out else float("nan")

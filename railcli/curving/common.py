"""Helpers shared by the linear and nonlinear curving analyses.

- curvature grids: degree of curve (100 ft chord, thesis Fig 4.1) <-> radius, vectorized;
- wheel-load shift under cant deficiency (eqs 2.17-2.18 / B-34..B-36) and the load scaling of the
  creep coefficients (eqs 2.19-2.22);
- wear indices: tread (normal load × resultant creepage, §4.3 / Fig 4.5), flange (flange force ×
  angle of attack, §4.4 / Fig 4.16) and Elkins–Allen's work F·ξ (eq 6.2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from railcli.case.schema import FOOT
from railcli.model.halfcar import load_scaled_coefficients, wheel_loads

__all__ = [
    "degrees_to_radius", "radius_to_degrees", "curvature_grid", "wheel_loads",
    "load_scaled_coefficients", "load_shift_ratio", "tread_wear_index", "flange_wear_index",
    "elkins_allen_wear",
]

HALF_CHORD = 50.0 * FOOT  #: half of the 100 ft chord, m


def degrees_to_radius(D_deg: ArrayLike) -> np.ndarray:
    """R = 50 ft / sin(D/2) (US railroad chord definition), m; D in degrees."""
    return HALF_CHORD / np.sin(np.radians(np.asarray(D_deg, float)) / 2.0)


def radius_to_degrees(R: ArrayLike) -> np.ndarray:
    """Inverse of :func:`degrees_to_radius`; R = inf gives 0."""
    R = np.asarray(R, float)
    with np.errstate(divide="ignore"):
        return np.degrees(2.0 * np.arcsin(np.clip(HALF_CHORD / R, -1.0, 1.0)))


def curvature_grid(D_min: float, D_max: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Evenly spaced degrees of curve and their radii (m)."""
    D = np.linspace(D_min, D_max, n)
    return D, degrees_to_radius(D)


def load_shift_ratio(h_cg: float, a: float, phi_d: ArrayLike) -> np.ndarray:
    """Eq B-34: (N_l − N_w)/N_w = h_cg φ_d / a."""
    return h_cg * np.asarray(phi_d, float) / a


def tread_wear_index(N: ArrayLike, xi_x: ArrayLike, xi_y: ArrayLike) -> np.ndarray:
    """§4.3: normal wheel load × resultant creepage √(ξx² + ξy²), N."""
    return np.asarray(N, float) * np.hypot(xi_x, xi_y)


def flange_wear_index(flange_force: ArrayLike, aoa: ArrayLike) -> np.ndarray:
    """§4.4: flange force × angle of attack (magnitudes), N·rad."""
    return np.abs(np.asarray(flange_force, float)) * np.abs(np.asarray(aoa, float))


def elkins_allen_wear(Fx: ArrayLike, Fy: ArrayLike, xi_x: ArrayLike, xi_y: ArrayLike,
                      Mz: ArrayLike | None = None, spin: ArrayLike | None = None) -> np.ndarray:
    """Eq 6.2: work in the contact patch W = F·ξ = |Fx ξx + Fy ξy (+ Mz φ)|, N (per metre run).

    Creep forces oppose creepage, so the dot product is negative; its magnitude is returned.
    """
    w = np.asarray(Fx, float) * xi_x + np.asarray(Fy, float) * xi_y
    if Mz is not None and spin is not None:
        w = w + np.asarray(Mz, float) * spin
    return np.abs(w)

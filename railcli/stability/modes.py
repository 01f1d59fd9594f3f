"""Eigenvalues to modes: frequency and damping ratio (eqs 3.26-3.28), tracking, labels.

Modes are followed across speed by eigenvector similarity (the modal assurance criterion of the
state vectors) together with the distance to the eigenvalue predicted from the two previous
speeds, solved as an assignment problem, so crossing and veering branches keep their identity
instead of being re-sorted at every speed.  Of each complex-conjugate pair one branch is kept.
Each mode is labelled by the bodies and coordinates that hold most of its energy.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from railcli.model.statespace import LinearSystem


def frequency_hz(ev: np.ndarray) -> np.ndarray:
    """Natural frequency ω_n/(2π) with ω_n = |ζ_i| = √(α² + β²), eq 3.27, Hz."""
    return np.abs(ev) / (2.0 * np.pi)


def damping_ratio(ev: np.ndarray) -> np.ndarray:
    """ξ = -α/ω_n, eq 3.28 (1 for a decaying real root, -1 for a growing one)."""
    ev = np.asarray(ev)
    mag = np.abs(ev)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mag > 0, -ev.real / np.where(mag > 0, mag, 1.0), 0.0)


@dataclass
class ModeTracks:
    """Modes of one system over a speed range."""

    speeds: np.ndarray  #: (s,) m/s
    eigenvalues: np.ndarray  #: (s, m) complex, 1/s
    #: (s, n, m) complex displacement shapes (inertial and massless coordinates, system order)
    shapes: np.ndarray
    labels: list[str]
    dofs: tuple[str, ...]
    extra: dict = field(default_factory=dict)

    @property
    def damping(self) -> np.ndarray:
        return damping_ratio(self.eigenvalues)

    @property
    def frequency(self) -> np.ndarray:
        return frequency_hz(self.eigenvalues)

    def nearest(self, speed: float, eigenvalue: complex) -> int:
        """Index of the mode whose eigenvalue at the table speed nearest ``speed`` is closest."""
        k = int(np.argmin(np.abs(self.speeds - speed)))
        lam = self.eigenvalues[k]
        return int(np.argmin(np.abs(lam - eigenvalue) + np.abs(lam - np.conj(eigenvalue))))


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|aᴴ b|² / (|a|² |b|²) for all column pairs: (N, m) x (N, m) -> (m, m)."""
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, 0), np.sum(np.abs(b) ** 2, 0))
    return num / np.where(den > 0, den, 1.0)


def _displacements(system: LinearSystem, vecs: np.ndarray) -> np.ndarray:
    """Rows of the state eigenvectors that are coordinates, in system DOF order."""
    ii, dd = system.inertial, system.massless
    ni = len(ii)
    out = np.zeros((*vecs.shape[:-2], system.n, vecs.shape[-1]), dtype=complex)
    out[..., list(ii), :] = vecs[..., ni:2 * ni, :]
    if dd:
        out[..., list(dd), :] = vecs[..., 2 * ni:, :]
    return out


def track_modes(system: LinearSystem, speeds: np.ndarray) -> ModeTracks:
    """Eigen-solution over ``speeds`` with continuous mode identity (one system, no batch)."""
    speeds = np.asarray(speeds, dtype=float)
    if system.batch_shape:
        raise ValueError("track_modes takes a single system, not a batch")
    A = system.state_matrix(speeds)
    w, v = np.linalg.eig(A)  # (s, N), (s, N, N)
    v = v / np.linalg.norm(v, axis=-2, keepdims=True)
    s, N = w.shape
    order = np.zeros((s, N), dtype=int)
    order[0] = np.lexsort((w[0].real, -w[0].imag))
    for k in range(1, s):
        prev = order[k - 1]
        pred = w[k - 1, prev] if k < 2 else 2 * w[k - 1, prev] - w[k - 2, order[k - 2]]
        scale = np.abs(w[k - 1, prev])[:, None] + np.abs(w[k])[None, :] + 1e-9
        cost = (1.0 - _mac(v[k - 1][:, prev], v[k])) + np.abs(pred[:, None] - w[k][None, :]) / scale
        _, cols = linear_sum_assignment(cost)
        order[k] = cols
    ws = np.take_along_axis(w, order, axis=1)
    vs = np.take_along_axis(v, order[:, None, :], axis=2)
    keep = np.where(ws.imag.mean(axis=0) >= -1e-9)[0]
    # sort kept modes by their frequency at the lowest speed (stable, readable numbering)
    keep = keep[np.argsort(np.abs(ws[0, keep]), kind="stable")]
    ws, vs = ws[:, keep], vs[:, :, keep]
    shapes = _displacements(system, vs)
    ref = s // 2
    labels = [label_mode(system, shapes[ref, :, j], ws[ref, j]) for j in range(len(keep))]
    return ModeTracks(speeds, ws, shapes, _unique(labels), system.dofs)


def _unique(labels: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for lab in labels:
        seen[lab] = seen.get(lab, 0) + 1
        out.append(lab if seen[lab] == 1 else f"{lab} #{seen[lab]}")
    return out


_MOTION = {"y": "lateral", "psi": "yaw", "phi": "roll"}


def _body(dof: str) -> tuple[str, str]:
    """('w1' | 't1' | 't' | 'c' | 'd1', 'y' | 'psi' | 'phi') from a DOF name like 'psi_w3'."""
    motion, _, body = dof.partition("_")
    return body, motion


def _truck_of(body: str) -> int:
    """Truck number (1, 2) of a body; 1 for a two-axle truck model."""
    if body.startswith("w") or body.startswith("d"):
        return 1 if int(body[1:]) <= 2 else 2
    if body.startswith("t") and len(body) > 1:
        return int(body[1:])
    return 1


def label_mode(system: LinearSystem, shape: np.ndarray, eigenvalue: complex) -> str:
    """A readable name from where the mode's energy is (e.g. 'truck 1 hunting', 'car body yaw').

    Energy of coordinate i: |q_i|² (M_ii + |K_ii| / |λ|²) (kinetic plus a potential-energy
    proxy, which also weighs the massless damper nodes).
    """
    M = np.diag(system.M) if system.M.ndim == 2 else np.diag(system.M[0])
    K = np.abs(np.diag(system.K) if system.K.ndim == 2 else np.diag(system.K[0]))
    lam2 = max(abs(eigenvalue) ** 2, 1e-12)
    e = np.abs(shape) ** 2 * (M + K / lam2)
    total = e.sum()
    if total <= 0:
        return "mode"
    e = e / total
    groups: dict[str, float] = {}
    for dof, ei in zip(system.dofs, e, strict=True):
        body, motion = _body(dof)
        if body == "c":
            g = "car"
        elif body.startswith("d"):
            g = "damper"
        else:
            g = f"truck{_truck_of(body)}"
        groups[g] = groups.get(g, 0.0) + float(ei)
    oscill = abs(eigenvalue.imag) > 1e-6 * max(abs(eigenvalue), 1e-12)
    suffix = "" if oscill else " (real)"
    two_trucks = "truck2" in groups
    top = max(groups, key=groups.get)
    if top == "car":
        car = {m: e[i] for i, d in enumerate(system.dofs) for b, m in [_body(d)] if b == "c"}
        return f"car body {_MOTION[max(car, key=car.get)]}{suffix}"
    if top == "damper":
        return f"yaw damper relaxation{suffix}"
    j = int(top[-1])
    name = f"truck {j}" if two_trucks else "truck"
    if two_trucks and min(groups.get("truck1", 0.0), groups.get("truck2", 0.0)) > 0.25:
        name = "trucks 1+2"
    members = [
        (d, e[i]) for i, d in enumerate(system.dofs)
        if not d.endswith("_c") and not _body(d)[0].startswith("d")
        and (name == "trucks 1+2" or _truck_of(_body(d)[0]) == j)
    ]
    wheel = sum(ei for d, ei in members if _body(d)[0].startswith("w"))
    frame = sum(ei for d, ei in members if _body(d)[0].startswith("t"))
    if frame > wheel:
        fm: dict[str, float] = {}
        for d, ei in members:
            b, m = _body(d)
            if b.startswith("t"):
                fm[m] = fm.get(m, 0.0) + ei
        return f"{name} frame {_MOTION[max(fm, key=fm.get)]}{suffix}"
    if not two_trucks:
        w1 = sum(ei for d, ei in members if _body(d)[0] == "w1")
        w2 = sum(ei for d, ei in members if _body(d)[0] == "w2")
        if w1 > 4 * w2:
            return f"leading wheelset{suffix}" if oscill else f"leading wheelset{suffix}"
        if w2 > 4 * w1:
            return f"trailing wheelset{suffix}"
    return f"{name} hunting{suffix}" if oscill else f"{name} wheelsets{suffix}"

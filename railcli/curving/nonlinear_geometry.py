"""Wheel/rail contact geometry as the nonlinear curving model sees it (thesis §2.2.2).

A geometry maps the wheelset lateral displacement y (m, +y toward the LEFT rail) to the contact
state of both wheels.  Each wheel has ``K`` contact slots (K = 2 for tread + flange, two-point
contact); a slot carries a share ``w`` of the wheel's normal load (shares of one wheel sum to 1).

Arrays returned by :meth:`evaluate` have shape ``y.shape + (2, K)`` (side 0 = left, 1 = right):

- ``r``: rolling radius, m;
- ``delta``: contact angle relative to the wheelset axle, rad, positive toward the flange of that
  wheel (thesis Fig 2.1; the track-frame angle is δ_l + φ on the left, δ_r − φ on the right);
- ``lat``: lateral distance of the contact point from the wheelset centre, m (positive);
- ``w``: load share;
and ``roll`` (wheelset roll angle φ_w, rad, left side up positive) with shape ``y.shape``.

Two implementations:

- :class:`TableGeometry` — interpolated from the contact-geometry table of the case's profiles
  (``railcli.contact.geometry.contact_table_from_case``), the role of WHRAILA in the thesis;
- :class:`ConeFlangeGeometry` — the linearized geometry of eqs 2.1-2.3 (λ, δ0, Δ, Γ) on the tread
  and, past the flange clearance, a flange of constant angle: load moves from the tread to the
  flange over ``transfer`` (a regularized two-point contact) and beyond it the wheel climbs the
  flange (r grows with tan δ_f).  Used when the case names no profiles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from railcli.case.schema import Case

SIDE = np.array([1.0, -1.0])  #: +1 left, -1 right


@dataclass
class ContactState:
    """Contact state of both wheels for an array of lateral displacements."""

    r: np.ndarray
    delta: np.ndarray
    lat: np.ndarray
    w: np.ndarray
    roll: np.ndarray
    #: True for slots that are flange contacts (for flags), same shape as ``w``
    flange: np.ndarray


class Geometry(Protocol):
    """What the curving model needs from contact geometry."""

    r0: float
    #: largest contact angle of the flange, rad (Nadal limit)
    flange_angle: float
    n_slots: int

    def evaluate(self, y: np.ndarray) -> ContactState: ...

    def describe(self) -> dict[str, Any]: ...


@dataclass(frozen=True)
class ConeFlangeGeometry:
    """Eqs 2.1-2.3 on the tread plus a constant-angle flange past the flange clearance."""

    r0: float
    lam: float
    delta0: float
    Delta: float
    Gamma: float
    a: float
    flange_clearance: float
    flange_angle: float = math.radians(70.0)
    #: rolling radius step from tread to flange contact point, m (CHOSEN: AAR 1:20 flange root
    #: contact about 10 mm below the rail top)
    flange_dr: float = 0.010
    #: flange contact point this much nearer the track centre than the tread point, m (CHOSEN)
    flange_dlat: float = 0.025
    #: lateral travel over which the load moves from tread to flange, m (two-point contact)
    transfer: float = 1.0e-4
    n_slots: int = 2

    def evaluate(self, y: np.ndarray) -> ContactState:
        y = np.asarray(y, float)
        s = SIDE  # (2,)
        ys = y[..., None] * s  # displacement toward each wheel's own flange, (..., 2)
        tread_r = self.r0 + self.lam * ys
        tread_d = self.delta0 + self.Delta * ys / self.a
        over = ys - self.flange_clearance
        share = np.clip(over / self.transfer, 0.0, 1.0)
        climb = np.maximum(over - self.transfer, 0.0)
        flange_r = self.r0 + self.lam * self.flange_clearance + self.flange_dr + math.tan(
            self.flange_angle
        ) * climb
        flange_d = np.full_like(flange_r, self.flange_angle)
        r = np.stack([tread_r, flange_r], axis=-1)
        delta = np.stack([tread_d, flange_d], axis=-1)
        lat = np.stack(
            [np.full_like(tread_r, self.a), np.full_like(tread_r, self.a - self.flange_dlat)], -1
        )
        w = np.stack([1.0 - share, share], axis=-1)
        t = math.tan(self.flange_angle)
        roll = self.Gamma * y / self.a + t * (climb[..., 0] - climb[..., 1]) / (2.0 * self.a)
        flange = np.broadcast_to(np.array([False, True]), w.shape)
        return ContactState(r=r, delta=delta, lat=lat, w=w, roll=roll, flange=flange)

    def describe(self) -> dict[str, Any]:
        return {
            "geometry": "cone_flange",
            "conicity": self.lam, "delta0_rad": self.delta0, "Delta": self.Delta,
            "Gamma": self.Gamma, "flange_clearance_m": self.flange_clearance,
            "flange_angle_deg": math.degrees(self.flange_angle),
        }


@dataclass(frozen=True)
class TableGeometry:
    """Contact geometry interpolated linearly in a profile contact table (one slot per wheel)."""

    y: np.ndarray
    r_left: np.ndarray
    r_right: np.ndarray
    delta_left: np.ndarray
    delta_right: np.ndarray
    roll_tab: np.ndarray
    lat_left: np.ndarray
    lat_right: np.ndarray
    r0: float
    flange_angle: float
    #: contact angles above this are flange contacts, rad
    flange_flag_angle: float = math.radians(30.0)
    n_slots: int = 1

    def evaluate(self, y: np.ndarray) -> ContactState:
        y = np.asarray(y, float)
        lo, hi = self.y[0], self.y[-1]
        if np.any((y < lo) | (y > hi)):
            # outside the table the wheel has climbed or the table is too short: clamp and let
            # the residual see a stiff wall (the solution is then checked against the range)
            y = np.clip(y, lo, hi)

        def f(v: np.ndarray) -> np.ndarray:
            return np.interp(y, self.y, v)

        r = np.stack([f(self.r_left), f(self.r_right)], axis=-1)[..., None]
        delta = np.stack([f(self.delta_left), f(self.delta_right)], axis=-1)[..., None]
        lat = np.stack([f(self.lat_left), f(self.lat_right)], axis=-1)[..., None]
        w = np.ones_like(r)
        roll = f(self.roll_tab)
        flange = delta > self.flange_flag_angle
        return ContactState(r=r, delta=delta, lat=lat, w=w, roll=roll, flange=flange)

    def describe(self) -> dict[str, Any]:
        return {
            "geometry": "profile_table",
            "y_range_mm": [float(self.y[0] * 1e3), float(self.y[-1] * 1e3)],
            "flange_angle_deg": math.degrees(self.flange_angle),
        }


def _col(d: dict[str, Any], *names: str) -> np.ndarray | None:
    for n in names:
        if n in d and d[n] is not None:
            return np.asarray(d[n], float)
    return None


def table_geometry(table: Any, r0: float, a: float, y_max: float = 0.015) -> TableGeometry:
    """Wrap a :class:`railcli.contact.geometry.ContactTable` (SI, +y toward the left rail)."""
    ys = np.asarray(getattr(table, "y", None), float) if hasattr(table, "y") else None
    if ys is None or ys.ndim != 1:
        ys = np.linspace(-y_max, y_max, 301)
    d = table.at(ys)
    rl, rr = _col(d, "r_left"), _col(d, "r_right")
    dl, dr = _col(d, "delta_left"), _col(d, "delta_right")
    roll = _col(d, "roll")
    if rl is None or rr is None or dl is None or dr is None or roll is None:
        raise ValueError("contact table lacks r_left/r_right/delta_left/delta_right/roll")
    # lateral position of the contact point on each wheel relative to the wheelset centre
    yl = _col(d, "ycp_wheel_left", "ycp_wheel_left_m")
    yr = _col(d, "ycp_wheel_right", "ycp_wheel_right_m")
    lat_l = a + yl if yl is not None and np.all(np.abs(yl) < 0.2) else np.full_like(ys, a)
    lat_r = a + yr if yr is not None and np.all(np.abs(yr) < 0.2) else np.full_like(ys, a)
    dmax = float(max(np.max(np.abs(dl)), np.max(np.abs(dr))))
    return TableGeometry(
        y=ys, r_left=rl, r_right=rr, delta_left=np.abs(dl), delta_right=np.abs(dr),
        roll_tab=roll, lat_left=lat_l, lat_right=lat_r, r0=r0, flange_angle=dmax,
    )


def geometry_from_case(
    case: Case, case_dir: Path | None, flange_angle: float = math.radians(70.0)
) -> tuple[Geometry, list[Path]]:
    """The case's geometry: profile table when profiles are named, else eqs 2.1-2.3 + flange."""
    wr, v = case.wheel_rail, case.vehicle
    if wr.wheel_profile and wr.rail_profile:
        from railcli.contact.geometry import contact_table_from_case

        table, files = contact_table_from_case(case, case_dir)
        return table_geometry(table, wr.r0, v.a), list(files)
    geom = ConeFlangeGeometry(
        r0=wr.r0, lam=wr.conicity, delta0=wr.delta0, Delta=wr.Delta, Gamma=wr.Gamma, a=v.a,
        flange_clearance=wr.flange_clearance, flange_angle=flange_angle,
    )
    return geom, []

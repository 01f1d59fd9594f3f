"""Wheel and rail profiles: one internal convention, readers for the common file formats.

Internal convention (applied once, on reading; everything downstream relies on it):

* units: metres;
* ``s``: lateral coordinate of the profile, positive toward the FIELD side (away from the track
  centre line), strictly increasing.  The wheel flange and the rail gauge face therefore lie at
  negative ``s``.  The same side-neutral curve serves for the left and the right wheel (rail);
  :mod:`railcli.contact.geometry` mirrors it for the right side;
* ``z``: vertical, positive UP;
* wheel: origin at the tape (nominal rolling) circle, so the rolling radius at ``s`` is
  ``r0 - z(s)``; the flange tip has ``z`` ≈ -28 mm (S1002);
* rail: origin as in the file (usually the crown); ``z`` is the height of the running surface.

This is the frame of the EN 15302 reference data.  File formats and what is done to them:

* SIMPACK ``.prw`` / ``.prr``: ``header.type`` 1 = wheel, 0 = rail; ``spline`` keys ``shift.y``,
  ``shift.z``, ``mirror.y``, ``mirror.z``, ``units.len.f`` (length units per metre) are applied in
  SIMPACK's order (shift, mirror, units; ``rotate`` ≠ 0 is refused).  The processed SIMPACK frame
  has the flange / gauge face at negative y and z DOWNWARD (as CONTACT reads these files), so
  ``s = y``, ``z = -z_file``.
* MiniProf ``.whl`` / ``.ban`` (``Key=Value`` header, blank line, columns named by
  ``ColumnDef``; the legacy header without ``=`` is accepted too): millimetres.  Rail (``.ban``):
  X positive toward the gauge side, Y downward, so ``s = -X``, ``z = -Y``.  Wheel (``.whl``):
  X from the flange back toward the field, Y positive toward a larger radius, tape circle at
  X = 70 mm (the MiniProf convention), so ``s = X - 70 mm``, ``z = -Y``.  ``XOffset`` and
  ``YOffset`` are added to X and Y.
* Plain text / CSV (``.txt``, ``.dat``, ``.csv`` and anything else): two columns ``y z`` in mm,
  already in the internal frame (EN 15302 reference files); lines that are not two numbers
  (headers, ``#``/``%``/``!`` comments) are skipped.

Checks (a :class:`ProfileError` naming the file and the fault): NaN or fewer than
:data:`MIN_POINTS` points; a self-intersecting polyline; a lateral coordinate that reverses
inside the profile (near-vertical or undercut END segments, e.g. a rail gauge face below the
gauge corner or a wheel flange back, are trimmed because a vertical contact search cannot see
them); a lateral extent that cannot be millimetres; and a wheel given as a rail (or a rail as a
wheel), detected from the header and from the shape (a wheel has an interior minimum, the flange
tip, with both ends well above it; a rail head an interior maximum with both ends well below).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from scipy.interpolate import Akima1DInterpolator, CubicSpline

Kind = Literal["wheel", "rail"]

MM = 1e-3
MIN_POINTS = 5
#: plausible lateral extent of a profile in millimetres
EXTENT_MM = (8.0, 400.0)
#: end segments steeper than this (from the horizontal) are trimmed, rad
TRIM_ANGLE = math.radians(89.0)
#: tape circle position in MiniProf wheel files, measured from the flange back, m
MINIPROF_TAPE_X = 0.070
#: shape test: the flange / head must stand this far beyond both profile ends, m
SHAPE_MARGIN = 3e-3


def _INTERP(s, z):  # noqa: N802  (CubicSpline; RAILCLI_INTERP=akima for makima)
    import os
    if os.environ.get("RAILCLI_INTERP") == "akima":
        return Akima1DInterpolator(s, z, method="makima")
    return CubicSpline(s, z)


class ProfileError(ValueError):
    """A profile file that cannot be used; the message names the file and the fault."""


@dataclass(frozen=True)
class Profile:
    """A wheel or rail profile in the internal convention (see the module docstring)."""

    kind: Kind
    s: np.ndarray  #: lateral coordinate, m, strictly increasing toward the field side
    z: np.ndarray  #: height, m, positive up
    source: str = ""  #: file it came from (or generator name)
    comment: str = ""
    _interp: Akima1DInterpolator = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        s = np.asarray(self.s, dtype=float)
        z = np.asarray(self.z, dtype=float)
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "z", z)
        object.__setattr__(self, "_interp", _INTERP(s, z))

    @property
    def s_min(self) -> float:
        return float(self.s[0])

    @property
    def s_max(self) -> float:
        return float(self.s[-1])

    def height(self, s: np.ndarray | float, nu: int = 0) -> np.ndarray:
        """z(s) (``nu`` = 0), slope dz/ds (1) or d²z/ds² (2); NaN outside the profile."""
        s = np.asarray(s, dtype=float)
        out = self._interp(s, nu=nu)
        return np.where((s >= self.s[0]) & (s <= self.s[-1]), out, np.nan)

    def curvature(self, s: np.ndarray | float) -> np.ndarray:
        """Signed curvature z''/(1+z'²)^1.5, 1/m (positive: concave up)."""
        d1 = self.height(s, 1)
        d2 = self.height(s, 2)
        return d2 / (1.0 + d1 * d1) ** 1.5

    def mm(self) -> tuple[np.ndarray, np.ndarray]:
        return self.s / MM, self.z / MM


# --------------------------------------------------------------------------------------------
# checks


def _segments_intersect(p: np.ndarray) -> tuple[int, int] | None:
    """First pair of non-adjacent segments of polyline ``p`` (n×2) that cross, or None."""
    a, b = p[:-1], p[1:]
    n = len(a)
    if n < 3:
        return None
    d = b - a
    # chunked O(n²) test, fine for the few thousand points of a profile
    for i0 in range(0, n, 512):
        ai, di = a[i0 : i0 + 512, None, :], d[i0 : i0 + 512, None, :]
        aj, dj = a[None, :, :], d[None, :, :]
        den = di[..., 0] * dj[..., 1] - di[..., 1] * dj[..., 0]
        w = aj - ai
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[..., 0] * dj[..., 1] - w[..., 1] * dj[..., 0]) / den
            u = (w[..., 0] * di[..., 1] - w[..., 1] * di[..., 0]) / den
        ii = np.arange(i0, i0 + ai.shape[0])[:, None]
        jj = np.arange(n)[None, :]
        hit = (jj > ii + 1) & (np.abs(den) > 0) & (t > 1e-9) & (t < 1 - 1e-9)
        hit &= (u > 1e-9) & (u < 1 - 1e-9)
        if hit.any():
            i, j = np.argwhere(hit)[0]
            return int(i + i0), int(j)
    return None


def _trim_ends(s: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop near-vertical, backward or duplicate segments at both ends."""
    ds, dz = np.diff(s), np.diff(z)
    bad = (ds <= 0) | (np.abs(dz) > np.tan(TRIM_ANGLE) * ds)
    lo, hi = 0, len(ds)
    while lo < hi and bad[lo]:
        lo += 1
    while hi > lo and bad[hi - 1]:
        hi -= 1
    return s[lo : hi + 1], z[lo : hi + 1]


def _shape(s: np.ndarray, z: np.ndarray) -> Kind | None:
    """'wheel' (interior flange minimum), 'rail' (interior head maximum) or None."""
    i_lo, i_hi = int(np.argmin(z)), int(np.argmax(z))
    wheel = 0 < i_lo < len(z) - 1 and min(z[0], z[-1]) - z[i_lo] > SHAPE_MARGIN
    rail = 0 < i_hi < len(z) - 1 and z[i_hi] - max(z[0], z[-1]) > SHAPE_MARGIN
    if wheel and not rail:
        return "wheel"
    if rail and not wheel:
        return "rail"
    return None


def make_profile(
    s_mm: np.ndarray,
    z_mm: np.ndarray,
    kind: Kind | None,
    source: str = "",
    comment: str = "",
    declared: Kind | None = None,
) -> Profile:
    """Validate points given in millimetres in the internal frame and build a :class:`Profile`.

    ``kind`` is what the caller wants; ``declared`` what the file says (header / extension).
    """
    where = source or "profile"
    s = np.asarray(s_mm, dtype=float).ravel()
    z = np.asarray(z_mm, dtype=float).ravel()
    if s.shape != z.shape:
        raise ProfileError(f"{where}: y and z columns differ in length")
    if len(s) < MIN_POINTS:
        raise ProfileError(f"{where}: {len(s)} points, at least {MIN_POINTS} are needed")
    bad = ~(np.isfinite(s) & np.isfinite(z))
    if bad.any():
        i = int(np.argmax(bad))
        raise ProfileError(f"{where}: NaN or infinite value at point {i + 1}")
    extent = float(s.max() - s.min())
    if not EXTENT_MM[0] <= extent <= EXTENT_MM[1]:
        hint = " (is the file in metres?)" if extent < EXTENT_MM[0] else ""
        raise ProfileError(
            f"{where}: lateral extent {extent:g} file units cannot be millimetres "
            f"(expected {EXTENT_MM[0]:g}-{EXTENT_MM[1]:g} mm){hint}"
        )
    if float(np.ptp(z)) > 2 * EXTENT_MM[1]:
        raise ProfileError(f"{where}: vertical extent {np.ptp(z):g} mm is not a profile")
    cross = _segments_intersect(np.column_stack([s, z]))
    if cross is not None:
        i, j = cross
        raise ProfileError(
            f"{where}: the profile intersects itself (segment at y = {s[i]:.3f} mm crosses "
            f"the one at y = {s[j]:.3f} mm)"
        )
    if s[-1] < s[0]:
        s, z = s[::-1], z[::-1]
    s, z = _trim_ends(s, z)
    if len(s) < MIN_POINTS:
        raise ProfileError(f"{where}: fewer than {MIN_POINTS} points left after trimming")
    ds = np.diff(s)
    back = ds < -1e-9
    if back.any():
        i = int(np.argmax(back))
        raise ProfileError(
            f"{where}: lateral coordinate is not monotonic: it turns back at y = {s[i]:.4f} mm "
            f"(point {i + 2} of the trimmed profile)"
        )
    keep = np.concatenate([[True], ds > 1e-6])  # drop duplicate points (< 1 nm apart)
    s, z = s[keep], z[keep]
    shape = _shape(s, z)
    if declared is not None and kind is not None and declared != kind:
        raise ProfileError(f"{where}: the file is a {declared} profile, a {kind} was expected")
    want = kind or declared or shape
    if want is None:
        raise ProfileError(
            f"{where}: cannot tell whether this is a wheel or a rail profile; give the kind"
        )
    if shape is not None and shape != want:
        raise ProfileError(
            f"{where}: a {want} profile was expected but the shape is that of a {shape} "
            f"({'an interior flange minimum' if shape == 'wheel' else 'a head with a crown'}) "
            f"- a {shape} file given as a {want}?"
        )
    return Profile(kind=want, s=s * MM, z=z * MM, source=source, comment=comment)


# --------------------------------------------------------------------------------------------
# readers

_KEY = re.compile(r"^\s*([A-Za-z][\w.]*)\s*=\s*('([^']*)'|[^!%\s]+)")


def _floats(line: str) -> list[float] | None:
    parts = line.replace(",", " ").replace(";", " ").split()
    try:
        return [float(p) for p in parts]
    except ValueError:
        return None


def _read_simpack(path: Path, kind: Kind | None) -> Profile:
    text = path.read_text(errors="replace").splitlines()
    keys: dict[str, str] = {}
    pts: list[list[float]] = []
    section = ""
    for raw in text:
        line = raw.strip()
        if not line or line[0] in "!%":
            continue
        low = line.lower()
        if low.startswith(("header.begin", "spline.begin", "point.begin")):
            section = low.split(".")[0]
            continue
        if low.startswith(("header.end", "spline.end", "point.end")):
            section = "spline" if low.startswith("point") else ""
            continue
        if section == "point":
            vals = _floats(line.split("!")[0])
            if vals is None or len(vals) < 2:
                raise ProfileError(f"{path}: cannot read the point line {line!r}")
            pts.append(vals[:2])
            continue
        m = _KEY.match(line)
        if m:
            key = ("header." if section == "header" else "") + m.group(1).lower()
            keys[key] = m.group(3) if m.group(3) is not None else m.group(2)
    if not pts:
        raise ProfileError(f"{path}: no point.begin ... point.end block")

    def num(key: str, default: float) -> float:
        try:
            return float(keys.get(key, default))
        except ValueError:
            raise ProfileError(f"{path}: {key} = {keys[key]!r} is not a number") from None

    if num("rotate", 0.0) != 0.0:
        raise ProfileError(f"{path}: 'rotate' = {keys['rotate']} is not supported")
    p = np.array(pts, dtype=float)
    y = p[:, 0] + num("shift.y", 0.0)
    z = p[:, 1] + num("shift.z", 0.0)
    if int(num("mirror.y", 0)) == 1:
        y = -y
    if int(num("mirror.z", 0)) == 1:
        z = -z
    to_mm = 1000.0 / num("units.len.f", 1000.0)
    declared_type = keys.get("header.type")
    declared: Kind | None = None
    if declared_type is not None:
        declared = "wheel" if int(float(declared_type)) == 1 else "rail"
    else:
        declared = "wheel" if path.suffix.lower() == ".prw" else "rail"
    return make_profile(
        y * to_mm, -z * to_mm, kind, str(path), keys.get("comment", ""), declared=declared
    )


def _read_miniprof(path: Path, kind: Kind | None) -> Profile:
    lines = path.read_text(errors="replace").splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip():
        if "=" in lines[i]:
            k, _, v = lines[i].partition("=")
            header[k.strip().lower()] = v.strip()
        i += 1
    cols = [c.strip().upper() for c in header.get("columndef", "X,Y").split(",")]
    try:
        ix, iy = cols.index("X"), cols.index("Y")
    except ValueError:
        raise ProfileError(f"{path}: ColumnDef={header.get('columndef')} lacks X or Y") from None
    data: list[tuple[float, float]] = []
    for line in lines[i:]:
        line = line.strip().lstrip('"').strip()
        if not line:
            continue
        vals = _floats(line)
        if vals is None or len(vals) <= max(ix, iy):
            raise ProfileError(f"{path}: cannot read the data line {line!r}")
        data.append((vals[ix], vals[iy]))
    if not data:
        raise ProfileError(f"{path}: no data after the header")
    xy = np.array(data)

    def off(key: str) -> float:
        try:
            return float(header.get(key) or 0.0)
        except ValueError:
            return 0.0

    x = xy[:, 0] + off("xoffset")
    y = xy[:, 1] + off("yoffset")
    declared: Kind = "wheel" if path.suffix.lower() == ".whl" else "rail"
    if declared == "wheel":
        return make_profile(x - MINIPROF_TAPE_X / MM, -y, kind, str(path), declared=declared)
    return make_profile(-x, -y, kind, str(path), declared=declared)


def _read_columns(path: Path, kind: Kind | None) -> Profile:
    rows = []
    for line in path.read_text(errors="replace").splitlines():
        vals = _floats(line.strip())
        if vals is None or not line.strip() or line.strip()[0] in "#%!":
            continue
        if len(vals) < 2:
            raise ProfileError(f"{path}: the line {line.strip()!r} has fewer than two columns")
        rows.append(vals[:2])
    if not rows:
        raise ProfileError(f"{path}: no numeric two-column data")
    p = np.array(rows)
    return make_profile(p[:, 0], p[:, 1], kind, str(path))


def read_profile(path: str | Path, kind: Kind | None = None) -> Profile:
    """Read a wheel or rail profile file into the internal convention (module docstring).

    ``kind`` ('wheel' | 'rail') is what the caller expects; a mismatch with the file header
    or with the profile's shape raises :class:`ProfileError`.
    """
    path = Path(path)
    if kind not in (None, "wheel", "rail"):
        raise ValueError(f"kind must be 'wheel' or 'rail', not {kind!r}")
    if not path.is_file():
        raise ProfileError(f"{path}: no such profile file")
    ext = path.suffix.lower()
    if ext in (".prw", ".prr"):
        return _read_simpack(path, kind)
    if ext in (".whl", ".ban"):
        return _read_miniprof(path, kind)
    return _read_columns(path, kind)


def write_simpack(profile: Profile, path: Path, header_lines: list[str]) -> None:
    """Write ``profile`` as a SIMPACK file (mm, flange/gauge face at -y, z downward)."""
    s, z = profile.mm()
    typ = 1 if profile.kind == "wheel" else 0
    out = [f"! {line}" for line in header_lines]
    out += [
        "header.begin",
        "  version = 1",
        f"  type = {typ}   ! 0=rail profile, 1=wheel profile",
        "header.end",
        "spline.begin",
        f"  comment = '{profile.comment}'",
        "  mirror.y = 0",
        "  mirror.z = 0",
        "  units.len.f = +1.0e+03   ! mm",
        "  point.begin",
    ]
    out += [f"    {a:+.7e}  {-b:+.7e}" for a, b in zip(s, z, strict=True)]
    out += ["  point.end", "spline.end", ""]
    path.write_text("\n".join(out))

"""Profile readers, checks, and generated profiles against the published reference files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from railcli.contact import generate
from railcli.contact.geometry import _rotate
from railcli.contact.profile import ProfileError, read_profile, write_simpack

SHARED = Path(__file__).resolve().parents[2] / "shared" / "reference"
needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/reference missing")


def _write(tmp_path: Path, name: str, rows) -> Path:
    p = tmp_path / name
    p.write_text("\n".join(f"{a} {b}" for a, b in rows))
    return p


def _max_distance(ref_s, ref_z, prof, lo, hi) -> float:
    """Largest distance (mm) from reference points in [lo, hi] mm to the profile curve."""
    sel = (ref_s >= lo) & (ref_s <= hi)
    s = np.arange(prof.s_min, prof.s_max, 2e-6)
    z = prof.height(s)
    d = np.hypot(ref_s[sel, None] * 1e-3 - s[None, :], ref_z[sel, None] * 1e-3 - z[None, :])
    return float(np.nanmin(d, axis=1).max() * 1e3)


def test_round_trip_simpack(tmp_path):
    w = generate.s1002()
    p = tmp_path / "w.prw"
    write_simpack(w, p, ["test"])
    back = read_profile(p)
    assert back.kind == "wheel"
    assert np.allclose(back.s, w.s, atol=1e-9) and np.allclose(back.z, w.z, atol=1e-9)


@pytest.mark.parametrize(
    "rows, fault",
    [
        ([(0, 0), (1, 1), (2, float("nan")), (3, 0), (4, 1), (40, 0)], "NaN"),
        ([(0, 0), (10, 1), (20, 0)], "at least"),
        ([(-0.03, 0), (-0.01, 0.001), (0, 0.002), (0.01, 0.001), (0.03, 0)], "millimetres"),
        ([(-30, -10), (-10, 0), (0, 0.5), (-5, 0.2), (10, 0), (30, -10)], "monotonic"),
        ([(-30, -10), (-10, 0), (0, 0), (-5, 1), (-5, -1), (10, 0), (30, -10)], "intersects"),
        ([(-30, -10), (-10, -1), (0, 0), (-2, 0), (-1, 0.1), (10, -1), (30, -10)],
         "intersects|monotonic"),
    ],
)
def test_malformed_profiles(tmp_path, rows, fault):
    p = _write(tmp_path, "bad.txt", rows)
    with pytest.raises(ProfileError, match=fault) as e:
        read_profile(p, "rail")
    assert str(p) in str(e.value)


def test_non_monotonic_without_crossing(tmp_path):
    rows = [(-30, -10), (-10, -1), (0, 0), (-2, 3), (10, 4), (30, 5)]
    with pytest.raises(ProfileError, match="monotonic|intersects"):
        read_profile(_write(tmp_path, "zig.txt", rows), "rail")


@needs_shared
def test_wheel_given_as_rail():
    with pytest.raises(ProfileError, match="wheel"):
        read_profile(SHARED / "en15302" / "wheel_A.dat", "rail")
    with pytest.raises(ProfileError, match="rail"):
        read_profile(SHARED / "en15302" / "rail_A.dat", "wheel")
    with pytest.raises(ProfileError, match="wheel profile, a rail"):
        read_profile(SHARED / "profiles" / "MBench_S1002_v3.prw", "rail")


@needs_shared
def test_miniprof_ban_matches_simpack(tmp_path):
    prr = read_profile(SHARED / "profiles" / "MBench_UIC60_v3.prr")
    s, z = prr.mm()
    body = "\n".join(f'{"" if i % 7 else chr(34)}{-a:.7e}\t{-b:.7e}' for i, (a, b) in
                     enumerate(zip(s, z, strict=True)))
    ban = tmp_path / "r.ban"
    ban.write_text(f"Filename=r.ban\nXYPoints={len(s)}\nColumnDef=X,Y\n\n{body}\n")
    got = read_profile(ban)
    assert got.kind == "rail"
    assert np.allclose(got.s, prr.s) and np.allclose(got.z, prr.z)


@needs_shared
def test_generated_s1002_against_references(capsys):
    gen = generate.s1002()
    mb = read_profile(SHARED / "profiles" / "MBench_S1002_v3.prw")
    s, z = mb.mm()
    d_mb = _max_distance(s, z, gen, -69.0, 59.9)
    a = np.loadtxt(SHARED / "en15302" / "wheel_A.dat")
    d_a = _max_distance(a[:, 0], a[:, 1], gen, -69.0, 59.9)
    with capsys.disabled():
        print(f"\nS1002 generated vs MBench_S1002_v3.prw: max deviation {d_mb:.4f} mm; "
              f"vs EN 15302 wheel A: {d_a:.4f} mm")
    assert d_mb < 0.02


@needs_shared
def test_generated_uic60_against_reference(capsys):
    gen = generate.uic60()
    s, z = _rotate(gen.s, gen.z, np.arctan(1 / 40))
    from railcli.contact.profile import Profile

    top = int(np.argmax(z))  # MBench origin: the top of the canted rail
    canted = Profile("rail", s - s[top], z - z[top])
    mb = read_profile(SHARED / "profiles" / "MBench_UIC60_v3.prr")
    ms, mz = mb.mm()
    d = _max_distance(ms, mz, canted, -37.0, 25.0)
    d_field = _max_distance(ms, mz, canted, 25.0, 30.0)
    with capsys.disabled():
        print(f"\nUIC60 generated (canted 1:40, origin moved to the canted top) vs "
              f"MBench_UIC60_v3.prr: max deviation {d:.4f} mm from the gauge face to +25 mm; "
              f"{d_field:.4f} mm on the field-side corner (+25 ... +30 mm)")
    assert d < 0.1

"""Primary suspension conversions, eqs 3.1-3.11: round trips and limits."""

from __future__ import annotations

import pytest

from railcli.model.suspension import InfeasibleSuspension, resolve_primary

B, DP = 1.295, 0.5852


@pytest.mark.parametrize("a_s", [0.0, 0.2, 0.518, -0.4])
def test_generalized_to_physical_round_trip(a_s: float) -> None:
    kind = "US" if a_s else "C"
    gen = resolve_primary(kind, b=B, d_p=DP, K_b=1.5e6, K_s=3e5, a_s=a_s)
    phys = resolve_primary(kind, b=B, d_p=DP, K_x1=gen.K_x1, K_x2=gen.K_x2, K_py=gen.K_py)
    assert phys.K_b == pytest.approx(1.5e6)
    assert phys.K_s == pytest.approx(3e5)
    assert phys.a_s == pytest.approx(a_s, abs=1e-12)


def test_soft_leading_axle_for_positive_asymmetry() -> None:
    p = resolve_primary("US", b=B, d_p=DP, K_b=1e6, K_s=1e5, a_s=0.5)
    assert p.K_x1 < p.K_x2
    assert (p.K_x2 - p.K_x1) / (p.K_x1 + p.K_x2) == pytest.approx(0.5 / B)


def test_shear_limit_eq_3_3_and_3_11() -> None:
    K_b = 2e6
    lim_c = K_b / B**2
    resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=0.999 * lim_c)
    with pytest.raises(InfeasibleSuspension, match="3.3"):
        resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=1.001 * lim_c)
    lim_us = K_b / (B**2 - 0.6**2)
    resolve_primary("US", b=B, d_p=DP, K_b=K_b, K_s=0.999 * lim_us, a_s=0.6)
    with pytest.raises(InfeasibleSuspension, match="3.11"):
        resolve_primary("US", b=B, d_p=DP, K_b=K_b, K_s=1.001 * lim_us, a_s=0.6)


def test_lateral_stiffness_diverges_at_the_limit() -> None:
    K_b = 2e6
    lim = K_b / B**2
    k1 = resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=0.9 * lim).K_py
    k2 = resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=0.99 * lim).K_py
    assert k2 > 9 * k1


def test_radial_truck_splits_shear() -> None:
    p = resolve_primary("R", b=B, d_p=DP, K_b=1.75e6, K_s=1e7, K_py=5e6)
    frame = resolve_primary("C", b=B, d_p=DP, K_px=p.K_x1, K_py=5e6)
    assert p.k_s == pytest.approx(1e7 - frame.K_s)
    assert frame.K_b == pytest.approx(1.75e6)


# --- framed truck with an additional direct inter-axle shear k_s ------------------------------


@pytest.mark.parametrize("kind,a_s", [("C", 0.0), ("CD", 0.0), ("US", 0.518), ("USD", -0.3)])
def test_framed_truck_with_direct_shear_generalized_form(kind: str, a_s: float) -> None:
    """K_s is the total shear: the frame carries K_s - k_s with eq 3.10's K_py, k_s the rest."""
    K_b, K_frame, k_s = 1.5e6, 3e5, 5e6
    p = resolve_primary(kind, b=B, d_p=DP, K_b=K_b, K_s=K_frame + k_s, a_s=a_s, k_s=k_s)
    frame_only = resolve_primary(kind, b=B, d_p=DP, K_b=K_b, K_s=K_frame, a_s=a_s)
    assert (p.K_x1, p.K_x2, p.K_py) == pytest.approx(
        (frame_only.K_x1, frame_only.K_x2, frame_only.K_py))
    assert (p.k_b, p.k_s, p.K_b, p.K_s, p.a_s) == pytest.approx((0.0, k_s, K_b, K_frame + k_s, a_s))
    # physical form of the same truck: eqs 3.5(a,b) + k_s, eq 3.4 -> the same generalized triple
    phys = resolve_primary(kind, b=B, d_p=DP, K_x1=p.K_x1, K_x2=p.K_x2, K_py=p.K_py, k_s=k_s)
    assert (phys.K_b, phys.K_s, phys.a_s, phys.k_s) == pytest.approx(
        (K_b, K_frame + k_s, a_s, k_s), abs=1e-9)


def test_framed_truck_with_direct_shear_may_exceed_the_frame_limit() -> None:
    """Eqs 3.3 / 3.11 bound the frame part only: the total K_s may lie above K_b/b²."""
    K_b = 2e6
    lim = K_b / B**2
    p = resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=0.5 * lim + 1e7, k_s=1e7)
    assert p.K_s > lim
    assert p.K_py == pytest.approx(resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=0.5 * lim).K_py)
    with pytest.raises(InfeasibleSuspension, match="frame part.*3.3"):
        resolve_primary("C", b=B, d_p=DP, K_b=K_b, K_s=1.001 * lim + 1e7, k_s=1e7)
    lim_us = K_b / (B**2 - 0.6**2)
    with pytest.raises(InfeasibleSuspension, match="frame part.*3.11"):
        resolve_primary("US", b=B, d_p=DP, K_b=K_b, K_s=1.001 * lim_us + 1e6, a_s=0.6, k_s=1e6)


def test_framed_truck_direct_shear_errors() -> None:
    with pytest.raises(InfeasibleSuspension, match="must exceed the direct inter-axle k_s"):
        resolve_primary("CD", b=B, d_p=DP, K_b=1e6, K_s=5e6, k_s=5e6)
    with pytest.raises(InfeasibleSuspension, match="k_b must be 0"):
        resolve_primary("C", b=B, d_p=DP, K_b=1e6, K_s=4e5, k_b=1e5)
    with pytest.raises(InfeasibleSuspension, match="k_b must be 0"):
        resolve_primary("USD", b=B, d_p=DP, K_x1=1e6, K_x2=3e6, K_py=2e6, k_b=1e5)
    # k_s = 0 (or absent) is the purely framed truck, unchanged
    a = resolve_primary("C", b=B, d_p=DP, K_b=1e6, K_s=4e5, k_s=0.0)
    assert a == resolve_primary("C", b=B, d_p=DP, K_b=1e6, K_s=4e5)

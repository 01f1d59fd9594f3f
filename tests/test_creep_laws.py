"""Saturation laws: linear Kalker limit, μN limit, oddness, the friction bound (hypothesis)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railcli.case.schema import FastsimParams, PolachParams
from railcli.creep.fastsim import flexibilities, linear_moments
from railcli.creep.hertz import hertz_from_radii
from railcli.creep.kalker import creep_coefficients, shear_modulus
from railcli.creep.laws import LAWS, creep_forces

N = 68.7e3
MU = 0.5
_h = hertz_from_radii(N, 0.4572, 0.254, -0.6)
G = float(shear_modulus(2.1e11, 0.28))
_f = creep_coefficients(_h.a, _h.b, G, 0.28)
C = dict(N=N, mu=MU, f11=float(_f.f11), f22=float(_f.f22), f23=float(_f.f23),
         f33=float(_f.f33), a=float(_h.a), b=float(_h.b))
P99 = PolachParams(kA=1.0, kS=1.0)


def forces(law, xx, xy, sp, **kw):
    args = {**C, **kw}
    if law == "polach":
        args.setdefault("polach", P99)
    return creep_forces(law, xx, xy, sp, **args)


def linear(xx, xy, sp):
    return (-C["f11"] * xx, -C["f22"] * xy - C["f23"] * sp, C["f23"] * xy - C["f33"] * sp)


def rel(x, y):
    return abs(float(x) - y) / abs(y)


@pytest.mark.parametrize("law", LAWS)
def test_small_creepage_tends_to_linear_kalker(law):
    e = 1e-5
    Fx, _, _ = forces(law, e, 0.0, 0.0)
    assert rel(Fx, -C["f11"] * e) < 0.01
    Fy, Mz = forces(law, 0.0, e, 0.0)[1:]
    assert rel(Fy, -C["f22"] * e) < 0.01
    if law == "fastsim":  # the simplified theory's own moment (one flexibility per direction)
        L = flexibilities(C["a"], C["b"], C["f11"], C["f22"], C["f23"])
        m23, m33 = linear_moments(C["a"], C["b"], L[1], L[2])
        assert rel(Mz, float(m23) * e) < 0.01
    else:
        assert rel(Mz, C["f23"] * e) < 0.01
    _, Fy, Mz = forces(law, 0.0, 0.0, e)
    if law == "vermeulen_johnson":  # Appendix D without spin in the lateral force (see laws.py)
        assert float(Fy) == 0.0
    else:
        assert rel(Fy, -C["f23"] * e) < 0.01
    if law == "fastsim":
        assert rel(Mz, -float(m33) * e) < 0.01
    else:
        assert rel(Mz, -C["f33"] * e) < 0.01


@pytest.mark.parametrize("law", ["vermeulen_johnson", "shen_hedrick_elkins", "fastsim"])
def test_combined_small_creepage_is_linear_kalker(law):
    xx, xy, sp = 1e-5, -0.7e-5, 0.0 if law == "vermeulen_johnson" else 1e-4
    F = forces(law, xx, xy, sp)
    lin = linear(xx, xy, sp)
    assert rel(F.Fx, lin[0]) < 0.01 and rel(F.Fy, lin[1]) < 0.01


def test_polach_combined_small_creepage_uses_its_directional_stiffness():
    # Polach: resultant along the creepage, stiffness sqrt((f11 sx/s)² + (f22 sy/s)²)
    xx = xy = 1e-5
    F = forces("polach", xx, xy, 0.0)
    fjj = np.hypot(C["f11"], C["f22"]) / np.sqrt(2)
    assert rel(F.Fx, -fjj * xx) < 1e-3 and rel(F.Fy, -fjj * xy) < 1e-3
    # ... which is Kalker's only when f11 = f22: the gap is bounded by the coefficient spread
    assert abs(float(F.Fx) / (-C["f11"] * xx) - 1) < abs(C["f22"] / C["f11"] - 1)


def test_polach_2005_initial_slope_is_mean_of_ka_ks():
    p = PolachParams(kA=0.8, kS=0.3)
    Fx = forces("polach", 1e-6, 0.0, 0.0, polach=p).Fx
    assert rel(Fx, -(0.8 + 0.3) / 2 * C["f11"] * 1e-6) < 1e-3


def test_polach_falling_friction_needs_speed_and_lowers_force():
    p = PolachParams(kA=1.0, kS=0.4, A=0.4, B=0.6)
    with pytest.raises(ValueError, match="speed"):
        forces("polach", 0.1, 0.0, 0.0, polach=p)
    slow = forces("polach", 0.5, 0.0, 0.0, polach=p, V=1.0).Fx
    fast = forces("polach", 0.5, 0.0, 0.0, polach=p, V=50.0).Fx
    assert abs(float(fast)) < abs(float(slow)) < MU * N
    # at w -> inf, μ -> A μ0
    assert abs(float(forces("polach", 1.0, 0.0, 0.0, polach=p, V=1e4).Fx)) == pytest.approx(
        0.4 * MU * N, rel=0.01)


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("direction", [(1, 0), (0, 1), (0.6, -0.8)])
def test_large_creepage_tends_to_mu_n(law, direction):
    s = 1.0 if law != "polach" else 100.0  # Polach's arctan approaches μN slowly (1/ε)
    F = forces(law, s * direction[0], s * direction[1], 0.0)
    assert float(np.hypot(F.Fx, F.Fy)) == pytest.approx(MU * N, rel=0.01)
    # and opposes the creepage
    assert float(F.Fx) * direction[0] <= 0 and float(F.Fy) * direction[1] <= 0


def test_vermeulen_johnson_is_appendix_d_cubic():
    xx, xy = 3e-3, -2e-3
    Fl = np.hypot(C["f11"] * xx, C["f22"] * xy)
    Fp = Fl / (MU * N)  # D-3
    alpha = (Fp - Fp**2 / 3 + Fp**3 / 27) / Fp if Fp <= 3 else 1 / Fp  # D-4, D-5
    F = forces("vermeulen_johnson", xx, xy, 0.7)
    assert float(F.Fx) == pytest.approx(-alpha * C["f11"] * xx, rel=1e-12)  # D-6
    assert float(F.Fy) == pytest.approx(-alpha * C["f22"] * xy, rel=1e-12)  # D-7, no spin
    assert float(F.Mz) == pytest.approx(alpha * (C["f23"] * xy - C["f33"] * 0.7), rel=1e-12)


def test_zero_load_gives_zero_force():
    for law in LAWS:
        F = forces(law, 0.01, 0.01, 0.5, N=0.0)
        assert float(F.Fx) == 0.0 and float(F.Fy) == 0.0 and float(F.Mz) == 0.0


def test_unknown_law():
    with pytest.raises(ValueError, match="unknown creep law"):
        forces("kalker", 0.0, 0.0, 0.0)


def test_derived_ellipse_matches_hertz_one():
    # a, b omitted: derived from the (100 %) coefficients -> same forces as with the Hertz ellipse
    kw = {k: v for k, v in C.items() if k not in ("a", "b")}
    for law in ("polach", "fastsim"):
        F1 = creep_forces(law, 2e-3, 1e-3, 0.5, polach=P99, **kw)
        F2 = creep_forces(law, 2e-3, 1e-3, 0.5, polach=P99, **C)
        np.testing.assert_allclose(np.array(F1), np.array(F2), rtol=1e-5)


creep = st.floats(-0.05, 0.05, allow_nan=False)
spin = st.floats(-5.0, 5.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(law=st.sampled_from(LAWS), xx=creep, xy=creep, sp=spin,
       mu=st.floats(0.05, 0.8), load=st.floats(1e3, 2e5),
       kA=st.floats(0.2, 1.0), kS_frac=st.floats(0.1, 1.0))
def test_odd_and_bounded_by_mu_n(law, xx, xy, sp, mu, load, kA, kS_frac):
    p = PolachParams(kA=kA, kS=kA * kS_frac)
    kw = dict(N=load, mu=mu, polach=p, fastsim=FastsimParams(nx=12, ny=12))
    F = forces(law, xx, xy, sp, **kw)
    R = forces(law, -xx, -xy, -sp, **kw)
    np.testing.assert_allclose(np.array(R), -np.array(F), rtol=1e-9, atol=1e-9 * mu * load)
    assert float(np.hypot(F.Fx, F.Fy)) <= mu * load * (1 + 1e-12)


def test_vectorized_equals_pointwise():
    rng = np.random.default_rng(1)
    xx, xy, sp = rng.normal(0, 3e-3, 7), rng.normal(0, 3e-3, 7), rng.normal(0, 0.5, 7)
    loads = rng.uniform(2e4, 9e4, 7)
    for law in LAWS:
        Fv = forces(law, xx, xy, sp, N=loads)
        for i in range(7):
            Fi = forces(law, xx[i], xy[i], sp[i], N=loads[i])
            np.testing.assert_allclose([float(v[i]) for v in Fv], [float(v) for v in Fi],
                                       rtol=1e-12)

"""Hertz contact: the facts.md §1d worked example, the m, n table, the sphere limit, scaling."""

import numpy as np
import pytest

from railcli.creep.hertz import hertz_contact, hertz_contact_table, hertz_from_radii


def test_worked_example_facts_1d():
    # 50 kN, E 210 GPa, nu 0.3, wheel R 0.46 m (flat tread) on a 300 mm crown
    h = hertz_from_radii(50e3, 0.46, 0.300, np.inf, 210e9, 0.3)
    assert float(h.a) == pytest.approx(5.684e-3, abs=0.005e-3)
    assert float(h.b) == pytest.approx(4.276e-3, abs=0.005e-3)
    assert float(h.p0) == pytest.approx(982e6, rel=2e-3)


@pytest.mark.parametrize("k_roll,k_wt,k_rt", [
    (1 / 0.46, 0.0, 1 / 0.3), (1 / 0.4572, -1 / 0.6, 1 / 0.254), (1 / 0.5, 0.0, 1 / 0.08),
    (1 / 0.4, -1 / 0.35, 1 / 0.3), (1 / 0.45, 0.0, 1 / 0.6),
])
def test_elliptic_form_agrees_with_mn_table(k_roll, k_wt, k_rt):
    e = hertz_contact(80e3, k_roll, k_wt, k_rt, 2.1e11, 0.28)
    t = hertz_contact_table(80e3, k_roll, k_wt, k_rt, 2.1e11, 0.28)
    assert float(e.a) == pytest.approx(float(t.a), rel=0.01)
    assert float(e.b) == pytest.approx(float(t.b), rel=0.01)


def test_sphere_limit_is_the_circular_hertz_formula():
    R, N, E, nu = 0.3, 50e3, 2.1e11, 0.28
    h = hertz_contact(N, 1 / R, 0.0, 1 / R, E, nu)  # A = B: circle, A + B = 1/R
    E_star = E / (2 * (1 - nu**2))
    r = (3 * N * R / (4 * E_star)) ** (1 / 3)
    assert float(h.a) == pytest.approx(r, rel=1e-9)
    assert float(h.b) == pytest.approx(r, rel=1e-9)


def test_vectorized_cube_root_scaling_and_axis_orientation():
    N = np.array([10e3, 80e3, 640e3])
    h = hertz_from_radii(N, 0.46, 0.3)
    np.testing.assert_allclose(h.a[1:] / h.a[:-1], 2.0, rtol=1e-10)
    np.testing.assert_allclose(h.a / h.b, h.a[0] / h.b[0], rtol=1e-10)
    # a crown sharper than the wheel: contact long in the rolling direction; flatter: the reverse
    assert float(hertz_from_radii(1e5, 0.46, 0.2).a) > float(hertz_from_radii(1e5, 0.46, 0.2).b)
    assert float(hertz_from_radii(1e5, 0.46, 0.8).a) < float(hertz_from_radii(1e5, 0.46, 0.8).b)
    # normal force recovered from the pressure: ∫ p = (2/3) π a b p0
    assert np.allclose(2 / 3 * np.pi * h.a * h.b * h.p0, N)


def test_conformal_contact_is_rejected():
    with pytest.raises(ValueError, match="Hertz"):
        hertz_from_radii(1e5, 0.46, 0.3, -0.25)  # concave tread tighter than the crown

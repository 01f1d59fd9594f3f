"""Case coefficients (given / Hertz), Appendix E consistency, and the creep analysis end to end."""

from pathlib import Path

import numpy as np
import pytest

from railcli.analyses.base import RunContext
from railcli.analyses.registry import get
from railcli.case.loader import load_case
from railcli.creep.coefficients import coefficients_from_case, ellipse_from_case
from railcli.creep.kalker import creep_coefficients, shear_modulus

CASES = Path(__file__).resolve().parents[1] / "cases"


@pytest.fixture(scope="module")
def base():
    return load_case(CASES / "creep" / "creep_laws.toml").case


@pytest.fixture(scope="module")
def hertz():
    return load_case(CASES / "creep" / "creep_hertz.toml").case


def test_given_coefficients_at_static_load_and_scaled(base):
    f = coefficients_from_case(base)
    assert tuple(float(v) for v in f) == pytest.approx(base.creep.coefficients())
    Nw = base.vehicle.wheel_load
    g = coefficients_from_case(base, np.array([0.5 * Nw, Nw, 2 * Nw]))
    np.testing.assert_allclose(g.f11, 6.1e6 * np.array([0.5, 1, 2]) ** (2 / 3))  # eq 2.19
    np.testing.assert_allclose(g.f23, base.creep.coefficients()[2] * np.array([0.5, 1, 2]))
    np.testing.assert_allclose(g.f33, 121.9 * np.array([0.5, 1, 2]) ** (4 / 3))  # eq 2.22


def test_appendix_e_f11_f22_from_hertz(hertz):
    # Appendix E: 50 % Kalker f11 = 6.1e6 N, f22 = 5.27e6 N at N_w = 68.7 kN, r0 = 0.4572 m.
    # Geometry (not fitted per number): worn AAR tread of -0.6 m on a 10 in crown, E 210 GPa,
    # ν 0.28; one transverse curvature must produce both f11 and f22.
    assert hertz.creep.kalker_fraction == 0.5
    f = coefficients_from_case(hertz)
    assert float(f.f11) == pytest.approx(6.1e6, rel=0.03)
    assert float(f.f22) == pytest.approx(5.27e6, rel=0.03)


def test_hertz_source_is_hertz_times_fraction(hertz):
    a, b = ellipse_from_case(hertz)
    f = creep_coefficients(a, b, shear_modulus(2.1e11, 0.28), 0.28)
    g = coefficients_from_case(hertz)
    for x, y in zip(g, f, strict=True):
        assert float(x) == pytest.approx(0.5 * float(y))


def test_given_ellipse_reproduces_the_100_percent_coefficients(base):
    a, b = ellipse_from_case(base)
    f = creep_coefficients(a, b, shear_modulus(base.creep.E, base.creep.nu), base.creep.nu)
    assert float(f.f11) == pytest.approx(12.2e6, rel=1e-6)
    assert float(f.f22) == pytest.approx(10.54e6, rel=1e-6)


@pytest.mark.parametrize("name", ["creep_laws", "creep_hertz"])
def test_creep_analysis_runs_and_plots(name):
    case = load_case(CASES / "creep" / f"{name}.toml").case
    spec = get("creep")
    r = spec.run(case, RunContext())
    t = r.table("creep_curves")
    assert t.n_rows == case.analysis.creep.n_points
    muN = case.creep.mu * r.scalars["normal_load_N"]
    for k, v in t.columns.items():
        if k.endswith("_N") and not k.startswith("kalker"):
            assert np.max(np.abs(v)) <= muN * (1 + 1e-9), k
    assert 0 < r.scalars["fastsim_map_slip_fraction"] < 1
    figs = spec.plot(r, case)
    assert {f.data for f in figs} <= {t.name for t in r.tables}
    import matplotlib.pyplot as plt

    for f in figs:
        plt.close(f.figure)

"""Leg models: normalisation (eq. 17-19), the J polynomial (Table 1), validation."""

import math

import numpy as np
import pytest
from legs import leg_for
from reference import TABLE1, RefLeg

import springlegs as sl
from springlegs import equations as eq

BETA0S = (115.0, 140.0, 165.0)


@pytest.mark.parametrize("model", sl.MODELS)
@pytest.mark.parametrize("beta0", BETA0S)
@pytest.mark.parametrize("k_tilde", [0.5, 18.25, 41.2698])
def test_force_at_ten_percent_is_normalised(model, beta0, k_tilde):
    m = leg_for(model, k_tilde, beta0)
    expected = k_tilde * m.m * m.g * 0.1  # k~ m g / l0 * 0.1 l0 with l0 = 1
    assert m.force(0.1) == pytest.approx(expected, rel=1e-13)
    assert m.force(0.0) == 0.0


def test_j_polynomial_passes_table1():
    for x, p in TABLE1:
        assert eq.j_curve(x) == pytest.approx(p, abs=1e-15)


def test_j_polynomial_matches_eq8_coefficients():
    # eq. 8 with F_max = l_max = 1: a4..a1 = -16/25, 48/25, -11/25, 4/25
    xs = np.linspace(-0.5, 1.5, 9)
    expected = np.polyval(np.array([-16, 48, -11, 4, 0]) / 25.0, xs)
    got = np.array([eq.j_curve(x) for x in xs])
    np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("model", ["constant", "jcurve"])
@pytest.mark.parametrize("beta0", BETA0S)
def test_two_segment_force_matches_independent_formula(model, beta0):
    m = leg_for(model, 20.0, beta0)
    ref = RefLeg(model, 20.0, beta0)
    for x in np.linspace(0.0, 0.35, 15):
        assert m.force(x) == pytest.approx(ref.force(1.0 - x), rel=1e-11, abs=1e-9)


def test_flexion_at_30_percent_is_eq14():
    b0 = math.radians(115.0)
    L = eq.segment_length(1.0, b0)
    eq14 = b0 - math.acos((2 * L**2 - 0.7**2) / (2 * L**2))
    assert eq.flexion_at_compression(0.3, 1.0, b0) == pytest.approx(eq14, rel=1e-14)


def test_force_is_vectorised():
    m = sl.leg("jcurve", 10.0, 140.0)
    xs = np.linspace(0, 0.3, 7).reshape(7, 1)
    f = m.force(xs)
    assert f.shape == (7, 1)
    assert f[3, 0] == pytest.approx(m.force(float(xs[3, 0])), rel=1e-15)
    assert np.all(np.diff(f[:, 0]) > 0)


def test_slip_refuses_a_knee_angle():
    """Issue 9: beta0 given to SLIP was silently ignored; SLIP has no knee."""
    with pytest.raises(ValueError, match="beta0 has no meaning for model 'slip'"):
        sl.leg("slip", 10, 115)
    assert sl.leg("slip", 10).beta0 is None
    assert sl.leg("jcurve", 10).beta0 == 115.0  # a two-segment leg's default


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(model="walk", k_tilde=1.0), "model"),
        (dict(model="slip", k_tilde=-1.0), "k_tilde"),
        (dict(model="slip", k_tilde=math.nan), "k_tilde"),
        (dict(model="slip", k_tilde=math.inf), "k_tilde"),
        (dict(model="jcurve", k_tilde=1.0, beta0=0.0), "beta0"),
        (dict(model="jcurve", k_tilde=1.0, beta0=180.0), "beta0"),
        (dict(model="jcurve", k_tilde=1.0, beta0=-5.0), "beta0"),
        (dict(model="jcurve", k_tilde=1.0, max_compression=1.0), "max_compression"),
    ],
)
def test_bad_parameters_raise_naming_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        sl.LegModel(**kwargs)


@pytest.mark.parametrize("x", [-0.01, 1.0, 1.5, math.nan])
def test_bad_compression_raises(x):
    with pytest.raises(ValueError, match="compression"):
        sl.leg("jcurve", 10.0, 115.0).force(x)


def test_q1_ordering_smoke():
    # Fig. 4 / Q1: below 10 % compression the J leg is softer than slip and the constant leg
    for b in BETA0S:
        j, c, s = (leg_for(n, 10.0, b) for n in ("jcurve", "constant", "slip"))
        assert j.force(0.05) < s.force(0.05)
        assert j.force(0.05) < c.force(0.05)
        assert j.force(0.25) > s.force(0.25)


@pytest.mark.parametrize("model", sl.MODELS)
@pytest.mark.parametrize("beta0", BETA0S)
def test_stance_derivatives_are_the_same_law(model, beta0):
    """The kernels' stance derivatives, with the flexion carried as a state, equal
    leg_force*r/(m l) - g when the flexion is the geometric one (eq. 4, 10, 13), and
    the flexion rate is d/dt(beta0 - 2 asin(l/(2L)))."""
    m = leg_for(model, 20.0, beta0)
    leg = m.kernel_leg()
    L, mass, g, b0 = leg.L, leg.m, leg.g, m.beta0_rad
    phi, u, w = 1.1, 3.0, -2.0  # leg direction [rad], velocity [m/s]
    for l in np.linspace(0.65, 1.0, 15):
        x, y = l * math.cos(phi), l * math.sin(phi)
        dbeta = b0 - 2.0 * math.asin(l / (2.0 * L)) if model != "slip" else 0.0
        ax, ay, rate = eq.stance_derivs(x, y, u, w, dbeta, leg)
        f = eq.leg_force(leg, l) / (mass * l)
        assert ax == pytest.approx(f * x, rel=1e-13, abs=1e-12)
        assert ay == pytest.approx(f * y - g, rel=1e-13, abs=1e-12)
        ldot = (x * u + y * w) / l
        want = 0.0 if model == "slip" else -ldot / (L * math.sqrt(1.0 - (l / (2.0 * L)) ** 2))
        assert rate == pytest.approx(want, rel=1e-13, abs=1e-15)


def test_the_leg_checks_run_without_building_the_leg():
    """check_leg (what config validation calls) refuses what LegModel refuses, with the same
    message, and runs no compiled code."""
    from springlegs.models import check_leg

    bad = [
        dict(model="slip", k_tilde=1.0, beta0=115.0),
        dict(model="jcurve", k_tilde=-1.0, beta0=115.0),
        dict(model="constant", k_tilde=1.0, beta0=180.0),
        dict(model="segmented", k_tilde=1.0, beta0=115.0),
        dict(model="jcurve", k_tilde=1.0, beta0=115.0, max_compression=1.0),
    ]
    for kw in bad:
        with pytest.raises(ValueError) as a:
            check_leg(**kw)
        with pytest.raises(ValueError) as b:
            sl.leg(**kw)
        assert str(a.value) == str(b.value)
    assert check_leg("jcurve", 2, 115)["beta0"] == 115.0
    assert check_leg("constant", 1.0)["beta0"] == sl.models.BETA0_DEFAULT

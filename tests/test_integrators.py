"""The readings' stance integrators (DP5(4) as ode45 runs it, fixed-step RK4) against
independent references: scipy's tableaux and solve_ivp, and the DOP853 kernel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from reference import RefLeg, ref_step
from scipy.integrate import RK45

import springlegs as sl
from springlegs import kernels
from springlegs.equations import StancePoint
from springlegs.errors import ParameterError
from springlegs.integrators import Dp54, Rk4, dp54_step, rk4_step

#: (model, k_tilde, beta0, v0 [m/s], alpha0 [deg]): one stable-ish step per leg, the
#: near-straight knee (165 deg) included
CASES = [
    ("jcurve", 30.0, 115.0, 29.0, 50.0),
    ("jcurve", 18.75, 165.0, 10.0, 60.0),
    ("slip", 40.0, None, 12.0, 65.0),
    ("constant", 20.0, 115.0, 8.0, 62.0),
]
TIGHT = sl.Integrator(1e-13, 1e-14)


def _point(leg, s):
    return StancePoint(*s, *kernels.stance_rhs(*s, leg)[2:])


def _f(leg):
    return lambda s: np.array(kernels.stance_rhs(*s, leg))


def test_dp54_step_is_scipys_rk45_tableau_with_ode45s_norm():
    m = sl.leg("jcurve", 25.0, 115.0)
    leg = m.kernel_leg()
    f = _f(leg)
    s0 = np.array([-0.6, 0.8, 20.0, -1.2, 0.0])
    h = 3e-3
    K = [f(s0)]
    for i in range(1, 6):
        K.append(f(s0 + h * sum(RK45.A[i, j] * K[j] for j in range(i))))
    y1 = s0 + h * sum(RK45.B[j] * K[j] for j in range(6))
    K.append(f(y1))
    rtol, atol = 1e-3, 1e-6
    end, err = dp54_step(_point(leg, s0), h, leg, rtol, atol)
    np.testing.assert_allclose(end[:5], y1, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(end[5:], f(y1)[2:], rtol=1e-13)
    # ode45: err = h*max|E.K / max(|y|, |ynew|, AbsTol/RelTol)|, accepted when <= RelTol
    e = h * sum(RK45.E[j] * K[j] for j in range(7))
    want = np.max(np.abs(e) / np.maximum(np.maximum(np.abs(s0), np.abs(y1)), atol / rtol))
    assert err == pytest.approx(want / rtol, rel=1e-9)


def test_rk4_step_is_the_classical_scheme():
    m = sl.leg("constant", 25.0, 140.0)
    leg = m.kernel_leg()
    f = _f(leg)
    s0 = np.array([-0.5, 0.85, 15.0, -2.0, 0.01])
    h = 1e-3
    k1 = f(s0)
    k2 = f(s0 + h / 2 * k1)
    k3 = f(s0 + h / 2 * k2)
    k4 = f(s0 + h * k3)
    y1 = s0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    end, err = rk4_step(_point(leg, s0), h, leg)
    np.testing.assert_allclose(end[:5], y1, rtol=1e-14, atol=1e-15)
    assert err == 0.0


def test_a_stage_beyond_the_straight_knee_is_refused():
    # at l > 2L the knee has no angle: the step must be retried, not accepted as NaN
    m = sl.leg("jcurve", 18.75, 165.0)
    leg = m.kernel_leg()
    s0 = _point(leg, (0.0, 1.0, 0.0, 50.0, 0.0))
    assert dp54_step(s0, 0.01, leg, 1e-3, 1e-6)[1] == math.inf
    assert rk4_step(s0, 0.01, leg)[1] == math.inf


@pytest.mark.parametrize("model, k, beta0, v0, alpha0", CASES)
@pytest.mark.parametrize("rtol", [1e-3, 1e-6])
def test_dp54_is_as_accurate_as_scipys_rk45_at_the_same_tolerances(
    model, k, beta0, v0, alpha0, rtol
):
    """ode45's default AbsTol 1e-6; both methods' apex errors against a tight solution.
    At RelTol 1e-3 the two controllers differ by more than their order (ode45's first
    step and MaxStep against scipy's): there only the tolerance bounds the error."""
    m = sl.leg(model, k, beta0)
    true = sl.apex_step(m, 1.0, v0, alpha0, TIGHT)
    ours = sl.apex_step(m, 1.0, v0, alpha0, sl.Integrator(rtol, 1e-6, "dp54"))
    f, y, vx = ref_step(RefLeg(model, k, beta0), 1.0, v0, alpha0, rtol, 1e-6, method="RK45")
    assert ours.fall == f == 0
    e_ours = max(abs(ours.y_apex - true.y_apex), abs(ours.vx_apex - true.vx_apex) / v0)
    e_ref = max(abs(y - true.y_apex), abs(vx - true.vx_apex) / v0)
    if rtol <= 1e-6:
        assert e_ours <= 3.0 * e_ref
    assert e_ours <= 20.0 * rtol


@pytest.mark.parametrize("model, k, beta0, v0, alpha0", CASES)
def test_dp54_at_tight_tolerance_is_the_dop853_kernel(model, k, beta0, v0, alpha0):
    m = sl.leg(model, k, beta0)
    a = sl.apex_step(m, 1.0, v0, alpha0, sl.Integrator(1e-12, 1e-14, "dp54"))
    b = sl.apex_step(m, 1.0, v0, alpha0)
    assert a.fall == b.fall == 0
    assert a.y_apex == pytest.approx(b.y_apex, abs=1e-9)
    assert a.vx_apex == pytest.approx(b.vx_apex, rel=1e-9)


@pytest.mark.parametrize("model, k, beta0, v0, alpha0", CASES)
def test_rk4_converges_with_order_four_to_the_reference(model, k, beta0, v0, alpha0):
    m = sl.leg(model, k, beta0)
    f, y, vx = ref_step(RefLeg(model, k, beta0), 1.0, v0, alpha0, 1e-12, 1e-14)
    errs = []
    for dt in (1e-3, 5e-4, 1e-4):
        r = sl.apex_step(m, 1.0, v0, alpha0, sl.Integrator(method="rk4", dt=dt))
        assert r.fall == f == 0
        errs.append(max(abs(r.y_apex - y), abs(r.vx_apex - vx) / v0))
    assert errs[2] <= 2e-9  # 0.1 ms: the reference to ~1e-9 m
    if errs[0] > 1e-9:  # above rounding: halving the step divides the error by ~16
        assert 8.0 <= errs[0] / errs[1] <= 32.0


def test_integrator_records_and_checks():
    assert sl.Integrator(1e-3, 1e-6, "dp54").kernel() == Dp54(1e-3, 1e-6)
    assert sl.Integrator(method="rk4", dt=1e-4).kernel() == Rk4(1e-4)
    assert sl.Integrator().as_dict() == {"rtol": 1e-11, "atol": 1e-12}
    assert sl.Integrator(method="rk4", dt=1e-3).as_dict()["dt"] == 1e-3
    with pytest.raises(ParameterError, match="method must be one of dop853, dp54, rk4") as e:
        sl.Integrator(method="euler")
    assert e.value.name == "method"
    with pytest.raises(ParameterError, match="dt must be given for method rk4") as e:
        sl.Integrator(method="rk4")
    assert e.value.name == "dt" and e.value.message.startswith("must be given")
    with pytest.raises(ValueError, match="dt is the fixed step of rk4"):
        sl.Integrator(dt=1e-3)
    with pytest.raises(ValueError, match="dt must be"):
        sl.Integrator(method="rk4", dt=0.0)


def _dop853_next_three_pows(h, err, h_prev, err_prev, rejected, h_max):
    """The predictive step control as first written (three pows a step): the reference
    :func:`integrators._dop853_next` must reproduce bit for bit."""
    from springlegs import _dop853_tableau as tab

    e = tab.ERROR_EXPONENT
    if err == 0.0:
        fac = tab.MAX_FACTOR
    else:
        fac = min(tab.MAX_FACTOR, tab.SAFETY * err**e)
    err_c = max(err, 1e-2)
    if h_prev > 0.0:
        fac = min(fac, tab.SAFETY * err_c**e * (h / h_prev) * (err_prev / err_c) ** (-e))
    if rejected:
        fac = min(1.0, fac)
    return min(h * max(tab.MIN_FACTOR, fac), h_max), h, err_c


def test_the_step_control_is_the_three_pow_formula_bit_for_bit():
    """One pow fewer per step (the error's, shared by the two factors when err >= 1e-2)
    changes no step size: 20 000 random controller inputs, errors from 0 and 1e-6 to 1, and
    the compiled controller through a kernel, both bit-identical to the formula."""
    from springlegs._jit import jit
    from springlegs.integrators import Dop853, _dop853_next, next_step

    @jit
    def compiled(h, err, h_prev, err_prev, rejected, h_max):
        return next_step(h, err, h_prev, err_prev, rejected, h_max, Dop853(1e-11, 1e-12))

    rng = np.random.default_rng(13)
    n = 20_000
    errs = np.where(rng.random(n) < 0.05, 0.0, 10.0 ** rng.uniform(-6, 0, n))
    errs[:3] = (1e-2, np.nextafter(1e-2, 0.0), np.nextafter(1e-2, 1.0))
    for i in range(n):
        args = (
            10.0 ** rng.uniform(-5, -2),
            float(errs[i]),
            0.0 if i % 7 == 0 else 10.0 ** rng.uniform(-5, -2),
            10.0 ** rng.uniform(-4, 0),
            bool(i % 5 == 0),
            3e-3,
        )
        want = _dop853_next_three_pows(*args)
        assert _dop853_next(*args) == want
        if i < 2000:
            assert compiled(*args) == want

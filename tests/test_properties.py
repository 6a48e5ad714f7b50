"""Property tests (hypothesis) of invariants of the step."""

import math

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from legs import leg_for

import springlegs as sl
from springlegs import kernels
from springlegs.integrators import Dop853

models = st.sampled_from(sl.MODELS)
beta0s = st.floats(100.0, 170.0)
k_tildes = st.floats(5.0, 50.0)
alphas = st.floats(35.0, 85.0)
speeds = st.floats(2.0, 60.0)


@settings(max_examples=40, deadline=None)
@given(models, beta0s, k_tildes, alphas, speeds, st.integers(1, 30))
def test_steps_never_exceed_max_and_fall_code_is_consistent(model, b, k, a, v, n):
    r = sl.steps_to_fall(leg_for(model, k, b), v, a, max_steps=n)
    assert 0 <= r.steps <= n
    assert (r.fall == sl.Fall.NONE) == (r.steps == n)
    assert len(r.apex_heights) == r.steps + 1


@settings(max_examples=40, deadline=None)
@given(models, beta0s, k_tildes, alphas, speeds)
def test_successful_step_conserves_energy_and_clears_touchdown_height(model, b, k, a, v):
    m = leg_for(model, k, b)
    r = sl.apex_step(m, 1.0, v, a)
    if r.fall == 0:
        e0 = 0.5 * v * v + m.g
        e1 = 0.5 * r.vx_apex**2 + m.g * r.y_apex
        assert abs(e1 - e0) <= 1e-9 * e0
        assert r.vx_apex > 0
    else:
        assert math.isnan(r.y_apex)


# About three in four drawn stances fall (measured: 24 % succeed over this domain), and
# only successful ones can be reversed: the filtering is expected, not a slow strategy.
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(models, beta0s, k_tildes, alphas, speeds)
def test_stance_is_reversible(model, b, k, a, v):
    """Time reversal mirrored in x: starting from the mirrored lift-off state
    (-x, y, vx, -vy), the stance ends at the mirrored touchdown (cos a, sin a, v, -vy0)."""
    m = leg_for(model, k, b, max_compression=0.9)
    ar = math.radians(a)
    vy0 = -math.sqrt(2 * m.g * (1.0 - math.sin(ar)))
    f, x, y, vx, vyl, _ = kernels.stance(
        -math.cos(ar), math.sin(ar), v, vy0, m.kernel_leg(), Dop853(1e-11, 1e-12)
    )
    assume(f == 0 and vyl > 0)
    f2, x2, y2, vx2, vy2, _ = kernels.stance(-x, y, vx, -vyl, m.kernel_leg(), Dop853(1e-11, 1e-12))
    assert f2 == 0
    assert abs(x2 - math.cos(ar)) < 1e-7 and abs(y2 - math.sin(ar)) < 1e-7
    assert abs(vx2 - v) < 1e-6 * max(1, v) and abs(vy2 + vy0) < 1e-6 * max(1, v)


@given(st.one_of(st.floats(max_value=-1e-12), st.just(math.nan), st.just(math.inf)))
def test_bad_k_tilde_always_raises(k):
    try:
        sl.leg("jcurve", k, 115.0)
    except ValueError as e:
        assert "k_tilde" in str(e)
    else:
        raise AssertionError("no ValueError")


@given(st.one_of(st.floats(max_value=0.0), st.floats(min_value=180.0), st.just(math.nan)))
def test_bad_beta0_always_raises(b):
    try:
        sl.leg("constant", 10.0, b)
    except ValueError as e:
        assert "beta0" in str(e)
    else:
        raise AssertionError("no ValueError")


@given(st.integers(min_value=1, max_value=20000))
@settings(max_examples=200, deadline=None)
def test_scrambled_cell_order_is_a_permutation(n):
    stride = kernels.scramble_stride(n)
    assert sorted((c * stride) % n for c in range(n)) == list(range(n))


def test_scrambled_order_with_a_multiple_of_the_first_prime():
    n = 1000003 * 3
    stride = kernels.scramble_stride(n)
    assert stride != 1000003 and math.gcd(stride, n) == 1

"""Fall events decided on the real solution: closed-form, reference and tolerance checks.

Each test here failed before the events of a step were refined on the real solution
(HEAD of 2026-12-13): the k_tilde = 0 column disagreed with the closed form, a
reversal of vx hidden by the lift-off step counted as a step, and near-coincident
over-compression / reversal cells changed with the integrator tolerance.
"""

import math

import numpy as np
import pytest
from legs import leg_for
from reference import RefLeg, ref_steps_to_fall
from scipy.optimize import brentq

import springlegs as sl
from springlegs import kernels
from springlegs.integrators import Dop853

GRID = sl.Grid()
G = 9.81


def _ballistic_first_event(v0, alpha0_deg, bound=0.7):
    """First event of a stance without leg force (k_tilde = 0), in closed form.

    Touchdown from the 1 m apex; the mass flies on a parabola about the foot at the
    origin. Returns the Fall code of the stance (NONE if it lifts off with vy > 0).
    """
    a = math.radians(alpha0_deg)
    x0, y0 = -math.cos(a), math.sin(a)
    w0 = -math.sqrt(2.0 * G * (1.0 - y0))

    def r2(t):
        return (x0 + v0 * t) ** 2 + (y0 + w0 * t - 0.5 * G * t * t) ** 2

    t_ground = brentq(lambda t: y0 + w0 * t - 0.5 * G * t * t, 1e-12, 10.0)
    ts = np.linspace(0.0, t_ground, 40001)[1:]
    vals = r2(ts)
    if vals[0] >= 1.0:  # the leg extends at once
        return sl.Fall.NO_UPWARD_SPEED_AT_LIFTOFF
    times = {sl.Fall.GROUND_CONTACT: t_ground}
    below = np.nonzero(vals < bound * bound)[0]
    if below.size:
        k = below[0]
        times[sl.Fall.OVER_COMPRESSION] = brentq(
            lambda t: r2(t) - bound * bound, ts[k - 1] if k else 1e-12, ts[k]
        )
    above = np.nonzero(vals >= 1.0)[0]
    if above.size:
        k = above[0]
        times[sl.Fall.NONE] = brentq(lambda t: r2(t) - 1.0, ts[k - 1], ts[k])
    first = min(times, key=times.get)
    if first == sl.Fall.NONE and w0 - G * times[first] <= 0.0:
        return sl.Fall.NO_UPWARD_SPEED_AT_LIFTOFF
    return first


@pytest.mark.parametrize("v0", [1.0, 2.0, 5.0, 34.0, 41.0, 68.0, 89.0])
def test_zero_stiffness_falls_match_the_closed_form(v0):
    m = sl.leg("slip", 0.0)
    want, got = [], []
    for a0 in GRID.alpha0[:-1]:  # 90 deg: touchdown at the apex, covered elsewhere
        a = math.radians(a0)
        f, *_ = kernels.stance(
            -math.cos(a),
            math.sin(a),
            v0,
            -math.sqrt(2.0 * G * (1.0 - math.sin(a))),
            m.kernel_leg(),
            Dop853(kernels.RTOL, kernels.ATOL),
        )
        r = sl.apex_step(m, 1.0, v0, a0)
        got.append(int(f) if f else int(r.fall))
        want.append(int(_ballistic_first_event(v0, a0)))
    assert got == want


# cells whose outcome changed between integrator tolerances before the events were
# refined: (model, beta0, v0, k index, alpha0 index)
HARD_CELLS = [
    ("slip", None, 1.0, 48, 45),
    ("slip", None, 2.0, 24, 35),
    ("slip", None, 3.0, 26, 17),
    ("slip", None, 3.0, 56, 40),
    ("slip", None, 5.0, 55, 19),
    ("slip", None, 6.0, 54, 15),
    ("constant", 115, 2.0, 61, 45),
    ("constant", 115, 4.0, 44, 12),
    ("constant", 115, 4.0, 46, 8),
    ("constant", 115, 5.0, 54, 38),
    ("jcurve", 115, 2.0, 18, 43),
    ("jcurve", 115, 3.0, 57, 29),
    ("jcurve", 165, 3.0, 23, 17),
    ("jcurve", 165, 4.0, 29, 36),
    ("jcurve", 165, 4.0, 34, 7),
    ("jcurve", 165, 5.0, 40, 37),
]


@pytest.mark.parametrize("model,beta0,v0,i,j", HARD_CELLS)
def test_hard_cells_match_tight_reference(model, beta0, v0, i, j):
    kt, a0 = GRID.k_tilde[i], GRID.alpha0[j]
    n, fall, _ = ref_steps_to_fall(RefLeg(model, kt, beta0), v0, a0, rtol=1e-13, atol=1e-14)
    for rtol in (1e-10, kernels.RTOL, 1e-12):
        got = sl.steps_to_fall(
            leg_for(model, kt, beta0), v0, a0, integrator=sl.Integrator(rtol, rtol / 10)
        )
        assert (got.steps, int(got.fall)) == (n, fall), rtol


def test_reversal_hidden_by_the_liftoff_step_is_a_fall():
    # slip at 1 m/s bounces back: vx crosses zero just before lift-off, and beyond l0 the
    # extended spring law pulls vx positive again by the end of the integrator step
    kt, a0 = GRID.k_tilde[48], GRID.alpha0[45]
    for rtol in (1e-9, 1e-10, 1e-11, 1e-12, 1e-13):
        r = sl.apex_step(sl.leg("slip", kt), 1.0, 1.0, a0, sl.Integrator(rtol, rtol / 10))
        assert r.fall == sl.Fall.HORIZONTAL_REVERSAL, rtol


@pytest.mark.parametrize(
    "model,beta0",
    [("slip", None), ("constant", 115), ("constant", 165), ("jcurve", 115), ("jcurve", 165)],
)
def test_low_speed_grids_equal_the_tight_tolerance_grids(model, beta0):
    """Whole 64x64 grids at the speeds where falls crowd together (1-6 m/s) and at two
    paper speeds: the default integrator gives exactly the cells of rtol 1e-13."""
    speeds = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 29.0, 36.0]
    a = sl.simulate.cells_at_speeds(model, beta0, speeds, GRID.k_tilde, GRID.alpha0)
    b = sl.simulate.cells_at_speeds(
        model, beta0, speeds, GRID.k_tilde, GRID.alpha0, integrator=sl.Integrator(1e-13, 1e-14)
    )
    np.testing.assert_array_equal(a[1], b[1])
    np.testing.assert_array_equal(a[0], b[0])

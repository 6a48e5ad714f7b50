"""The apex-to-apex step: closed-form checks, energy, and the scipy reference."""

import math

import numpy as np
import pytest
from legs import leg_for
from reference import RefLeg, ref_step, ref_steps_to_fall

import springlegs as sl
from springlegs import kernels
from springlegs._dop853_step import dop853_step
from springlegs.integrators import Dop853

GRID = sl.Grid()

# (model, beta0, v0, k index, alpha0 index) on the paper's 64x64 grid: cells that
# survive 50 steps, that fall after 1-49 steps, and that fall at once, for every model.
POINTS = [
    ("slip", None, 7.0, 40, 37),
    ("slip", None, 7.0, 42, 36),
    ("slip", None, 7.0, 31, 29),
    ("slip", None, 7.0, 36, 33),
    ("slip", None, 7.0, 39, 34),
    ("slip", None, 29.0, 63, 20),
    ("slip", None, 29.0, 61, 22),
    ("slip", None, 29.0, 56, 20),
    ("slip", None, 29.0, 25, 63),
    ("constant", 115, 7.0, 30, 27),
    ("constant", 115, 7.0, 59, 34),
    ("constant", 115, 7.0, 45, 33),
    ("constant", 115, 7.0, 50, 46),
    ("constant", 165, 12.0, 58, 24),
    ("constant", 165, 12.0, 54, 24),
    ("constant", 165, 12.0, 23, 6),
    ("constant", 115, 15.0, 43, 23),
    ("jcurve", 115, 29.0, 61, 22),
    ("jcurve", 115, 29.0, 36, 22),
    ("jcurve", 115, 29.0, 57, 21),
    ("jcurve", 115, 29.0, 3, 46),
    ("jcurve", 165, 36.0, 62, 19),
    ("jcurve", 165, 36.0, 60, 20),
    ("jcurve", 165, 36.0, 46, 13),
    ("jcurve", 115, 5.0, 62, 44),
    ("jcurve", 115, 5.0, 26, 39),
    ("jcurve", 115, 5.0, 25, 17),
    ("jcurve", 115, 10.0, 24, 30),
    ("jcurve", 115, 10.0, 27, 31),
    ("jcurve", 115, 60.0, 49, 18),
    ("jcurve", 115, 60.0, 39, 7),
    ("jcurve", 115, 60.0, 28, 38),
]


@pytest.mark.parametrize("model,beta0,v0,i,j", POINTS)
def test_steps_to_fall_matches_scipy_reference(model, beta0, v0, i, j):
    kt, a0 = GRID.k_tilde[i], GRID.alpha0[j]
    got = sl.steps_to_fall(leg_for(model, kt, beta0), v0, a0, early_exit=False)
    n, fall, ys = ref_steps_to_fall(RefLeg(model, kt, beta0), v0, a0)
    assert (got.steps, int(got.fall)) == (n, fall)
    np.testing.assert_allclose(got.apex_heights, ys, rtol=0, atol=1e-7)


def test_reference_sample_covers_survivors_and_delayed_falls():
    steps = []
    for model, beta0, v0, i, j in POINTS:
        r = sl.steps_to_fall(leg_for(model, GRID.k_tilde[i], beta0), v0, GRID.alpha0[j])
        steps.append(r.steps)
    steps = np.array(steps)
    assert len(POINTS) >= 30
    assert (steps == 50).sum() >= 8
    assert ((steps >= 1) & (steps < 50)).sum() >= 8
    assert (steps >= 8).sum() - (steps == 50).sum() >= 4  # falls after a long transient


@pytest.mark.parametrize(
    "model,beta0,v0,i,j",
    [("slip", None, 7.0, 40, 37), ("constant", 115, 7.0, 30, 27), ("jcurve", 165, 36.0, 62, 19)],
)
def test_energy_is_conserved_apex_to_apex(model, beta0, v0, i, j):
    m = leg_for(model, GRID.k_tilde[i], beta0)
    e = lambda y, v: 0.5 * m.m * v * v + m.m * m.g * y  # noqa: E731
    y, v = 1.0, v0
    e0 = e(y, v)
    n = 0
    for _ in range(50):
        r = sl.apex_step(m, y, v, GRID.alpha0[j])
        if r.fall:
            break
        y, v = r.y_apex, r.vx_apex
        assert abs(e(y, v) - e0) <= 1e-9 * e0
        n += 1
    assert n == 50


@pytest.mark.parametrize("model", sl.MODELS)
def test_energy_is_conserved_over_one_stance(model):
    m = leg_for(model, 25.0, None if model == "slip" else 115.0)
    a = math.radians(55.0)
    x0, y0, vx0, vy0 = -math.cos(a), math.sin(a), 8.0, -1.5
    f, x, y, vx, vy, t = kernels.stance(x0, y0, vx0, vy0, m.kernel_leg(), Dop853(1e-11, 1e-12))
    assert f == 0 and t > 0
    # lift-off at l = l0, where no energy is left in the spring
    assert math.hypot(x, y) == pytest.approx(1.0, abs=1e-12)
    e = lambda y, vx, vy: 0.5 * m.m * (vx * vx + vy * vy) + m.m * m.g * y  # noqa: E731
    assert e(y, vx, vy) == pytest.approx(e(y0, vx0, vy0), rel=1e-10)


def test_zero_stiffness_is_ballistic():
    # no leg force: the mass flies on a parabola; slow, it passes within 0.7 l0 of the foot
    r = sl.steps_to_fall(sl.leg("jcurve", 0.0, 115), 2.0, 60.0)
    assert (r.steps, r.fall) == (0, sl.Fall.OVER_COMPRESSION)
    # fast, it never gets that close and leaves the leg while still descending
    r = sl.steps_to_fall(sl.leg("jcurve", 0.0, 115), 10.0, 60.0)
    assert (r.steps, r.fall) == (0, sl.Fall.NO_UPWARD_SPEED_AT_LIFTOFF)


def test_apex_below_touchdown_is_a_fall():
    r = sl.apex_step(sl.leg("slip", 20.0), 0.5, 5.0, 60.0)  # y_td = sin 60 = 0.87 > 0.5
    assert r.fall == sl.Fall.APEX_BELOW_TOUCHDOWN and math.isnan(r.y_apex)


def test_vertical_leg_at_apex_has_no_flight():
    # alpha0 = 90 deg and y = l0: touchdown at the apex with v > sqrt(g l0) extends the leg at once
    r = sl.apex_step(sl.leg("slip", 20.0), 1.0, 10.0, 90.0)
    assert r.fall == sl.Fall.NO_UPWARD_SPEED_AT_LIFTOFF


def test_one_step_matches_reference_state():
    m = sl.leg("jcurve", 30.0, 115.0)
    r = sl.apex_step(m, 1.0, 20.0, 52.0)
    f, y, vx = ref_step(RefLeg("jcurve", 30.0, 115.0), 1.0, 20.0, 52.0, rtol=1e-12, atol=1e-13)
    assert r.fall == f == 0
    assert r.y_apex == pytest.approx(y, abs=1e-10)
    assert r.vx_apex == pytest.approx(vx, abs=1e-10)


@pytest.mark.parametrize(
    "model,beta0,v0", [("jcurve", 115, 29.0), ("slip", None, 7.0), ("constant", 165, 12.0)]
)
def test_grid_equals_point_function_cell_by_cell(model, beta0, v0):
    g = sl.Grid(k_min=10, k_max=50, n_k=12, alpha_min=40, alpha_max=70, n_alpha=12)
    steps, fall = sl.grid_at_speed(model, beta0, v0, g)
    for i, kt in enumerate(g.k_tilde):
        m = leg_for(model, kt, beta0)
        for j, a0 in enumerate(g.alpha0):
            r = sl.steps_to_fall(m, v0, a0)
            assert (steps[i, j], fall[i, j]) == (r.steps, int(r.fall)), (kt, a0)
    assert (steps == 50).any() and (steps < 50).any()


def test_grid_same_with_one_and_two_threads():
    a = sl.grid_at_speed("jcurve", 115, 29.0, threads=1)
    b = sl.grid_at_speed("jcurve", 115, 29.0, threads=2)
    sl._jit.set_threads(None)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_early_exit_gives_identical_full_grid():
    """Issue 4: the early exit on a repeating apex never changes a cell (64x64, 29 m/s)."""
    for model, beta0 in (("jcurve", 115), ("slip", None)):
        a = sl.grid_at_speed(model, beta0, 29.0, early_exit=True)
        b = sl.grid_at_speed(model, beta0, 29.0, early_exit=False)
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])


def test_generated_dop853_step_is_up_to_date():
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("gen", root / "tools" / "gen_dop853_step.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert (root / "src" / "springlegs" / "_dop853_step.py").read_text() == gen.generate()


def test_unrolled_step_matches_tableau_step():
    """The generated step equals a plain Butcher-tableau implementation of DOP853,
    error norm included."""
    from springlegs import _dop853_tableau as tab

    m = sl.leg("jcurve", 30.0, 115.0)
    leg = m.kernel_leg()
    s0 = np.array([-0.6, 0.8, 20.0, -1.2, 0.0])
    f = lambda s: np.array(kernels.stance_rhs(*s, leg))  # noqa: E731
    h = 2e-3
    K = [f(s0)]
    for i in range(1, tab.N_STAGES):
        K.append(f(s0 + h * sum(tab.A[i, j] * K[j] for j in range(i))))
    y1 = s0 + h * sum(tab.B[j] * K[j] for j in range(tab.N_STAGES))
    rtol, atol = 1e-11, 1e-12
    end, err = dop853_step((*s0[:5], *K[0][2:]), h, leg, rtol, atol)
    got = (*end, err)
    np.testing.assert_allclose(got[:5], y1, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(got[5:8], f(y1)[2:], rtol=1e-13)
    # scipy's DOP853 norm: each component scaled by atol + rtol*max(|start|, |end|), the
    # flexion by atol + rtol*(1 rad); root mean square over the five components
    K.append(f(y1))
    sc = atol + rtol * np.maximum(np.abs(s0), np.abs(y1))
    sc[4] = atol + rtol
    e5 = sum(tab.E5[j] * K[j] for j in range(tab.N_STAGES + 1)) / sc
    e3 = sum(tab.E3[j] * K[j] for j in range(tab.N_STAGES + 1)) / sc
    n5, n3 = np.sum(e5**2), np.sum(e3**2)
    err = h * n5 / np.sqrt((n5 + 0.01 * n3) * 5.0)
    assert got[8] == pytest.approx(err, rel=1e-9)


def test_fall_reason_does_not_depend_on_step_boundaries():
    """Regression: when over-compression and reversal fell in one integrator step, the
    reason depended on the order of the checks (and so on the tolerance). Now the earliest
    crossing decides: jcurve 165 at 5 m/s gives the same grid at rtol 1e-11 and 1e-12."""
    a = sl.grid_at_speed("jcurve", 165, 5.0, integrator=sl.Integrator(1e-11, 1e-12))
    b = sl.grid_at_speed("jcurve", 165, 5.0, integrator=sl.Integrator(1e-12, 1e-13))
    np.testing.assert_array_equal(a[1], b[1])
    np.testing.assert_array_equal(a[0], b[0])

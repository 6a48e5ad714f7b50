"""Issue 13 §1: a spring curve as data, with the paper's legs as special cases."""

import warnings

import numpy as np
import pytest

import springlegs as sl
from springlegs.integrators import Dop853
from springlegs.simulate import cells_at_speeds
from springlegs.springs import Spring, SpringError, parse_points

#: Table 1 of the paper: the J curve's five points (elongation, force; fractions of max)
TABLE1 = ((0, 0), (0.25, 0.04), (0.5, 0.17), (0.75, 0.48), (1, 1))
LINEAR = ((0, 0), (1, 1))
COMPRESSION = np.linspace(0.0, 0.3, 601)[:-1]  # [0, max_compression)


@pytest.mark.parametrize(
    "points, interpolation, message",
    [
        (((0, 0),), "polynomial", "at least two points"),
        (((0.1, 0), (1, 1)), "polynomial", r"first point must be \(0, 0\)"),
        (((0, 0), (0.5, 0.2), (0.5, 0.3), (1, 1)), "polynomial", "point 3 x = 0.5 is not above"),
        (((0, 0), (0.5, 0.6), (0.7, 0.4), (1, 1)), "pchip", "point 3 y = 0.4 is below"),
        (
            ((0, 0), (0.5, float("nan")), (1, 1)),
            "polynomial",
            r"point 2 \(0.5, nan\) is not finite",
        ),
        (((0, 0), (0.5, 0.5), (0.9, 1)), "polynomial", r"pass through \(1, 1\)"),
        (LINEAR, "spline", "interpolation: must be one of polynomial, pchip"),
    ],
)
def test_a_bad_curve_is_refused_naming_the_point(points, interpolation, message):
    with pytest.raises(SpringError, match=message) as e:
        Spring(points, interpolation)
    assert "\n" not in str(e.value)


#: points on y = x^2, evenly spaced on [0, 1]
def _square(n):
    x = np.linspace(0.0, 1.0, n)
    return tuple(zip(x.tolist(), (x * x).tolist(), strict=True))


def test_a_curve_that_falls_between_its_rising_points_is_refused_naming_the_interval():
    """Issue 25: points that rise, through which the polynomial dips (to -3.1): the curve
    is checked, not only the points. pchip through the same points is monotone."""
    pts = ((0, 0), (0.1, 0.9), (0.2, 0.9), (1, 1))
    with pytest.raises(SpringError, match=r"polynomial curve through the points falls on x in "
                       r"\[0\.1485, 0\.7161\].*use interpolation pchip") as e:  # fmt: skip
        Spring(pts)
    assert e.value.name == "spring_points" and "\n" not in str(e.value)
    x = np.linspace(0.0, 1.0, 2001)
    assert np.polyval(Spring(pts, "pchip").pieces()[1][0], 0.0) == 0.0
    assert np.all(np.diff(Spring(pts, "pchip")(x)) >= -1e-15)


def test_pchip_through_a_subnormal_rise_is_flat_there_and_silent():
    """A rise of 5e-324 between two points (the smallest double; hypothesis draws such
    values for the spring search) overflows scipy's harmonic mean of the slopes; its
    limit, slope 0 there, is the curve's, with no RuntimeWarning from the library."""
    pts = ((0, 0), (0.2, 5e-324), (0.4, 1e-323), (0.6, 0.3), (1, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        curve = Spring(pts, "pchip")
    _, coefs = curve.pieces()
    assert coefs[1, 2] == 0.0  # the slope at x = 0.2, a knot between two tiny rises
    x = np.linspace(0.0, 1.0, 401)
    assert np.all(np.isfinite(curve(x))) and np.all(np.diff(curve(x)) >= 0.0)


def test_a_polynomial_through_many_points_is_refused_and_pchip_suggested():
    """Issue 25: 60 points on y = x^2 gave 6106 N instead of 6239 N, 80 points -1.3e8 N.
    The condition number of the Vandermonde system says where the polynomial stops being
    trustworthy: 10 points pass, 11 do not; pchip through 60 points gives y = x^2."""
    Spring(_square(10))
    for n in (11, 60, 200):
        with pytest.raises(SpringError, match=f"a polynomial through {n} points is "
                           "ill-conditioned.*use interpolation pchip"):  # fmt: skip
            Spring(_square(n))
    x = np.linspace(0.0, 1.0, 301)
    np.testing.assert_allclose(Spring(_square(60), "pchip")(x), x * x, atol=1e-3)


def test_the_curve_is_checked_as_far_as_the_compression_bound_lets_the_leg_stretch_it():
    """Table 1's polynomial rises on [0, 1] and up to x = 2.10; with the study's bound a
    knee leg stretches it to x = 1, with no bound to x = 2.70 (beta0 = 115 deg), where the
    continued polynomial falls. A leg spring reaches x = bound / 0.3."""
    sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1))
    sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1), max_compression=0.5)
    with pytest.raises(SpringError, match=r"falls on x in \[2\.101, 2\.697\] \(no compression "
                       r"bound lets the leg stretch its spring to x = 2\.697\).*give points "
                       r"beyond x = 1, or a compression bound"):  # fmt: skip
        sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1), max_compression=None)
    sl.leg("slip", 20.0, spring=Spring(TABLE1), max_compression=0.6)  # x up to 2
    with pytest.raises(SpringError, match=r"the compression bound 0\.7 lets the leg stretch its "
                       r"spring to x = 2\.333"):  # fmt: skip
        sl.leg("slip", 20.0, spring=Spring(TABLE1), max_compression=0.7)


def test_points_parse_from_the_command_line_form():
    assert parse_points("0,0 0.25,0.04 1,1") == ((0.0, 0.0), (0.25, 0.04), (1.0, 1.0))
    with pytest.raises(SpringError, match=r"point 2 '0.5' is not 'x,y'"):
        parse_points("0,0 0.5 1,1")


@pytest.mark.parametrize("interpolation", ["polynomial", "pchip"])
def test_the_curve_passes_through_its_points_and_continues_its_end_pieces(interpolation):
    sp = Spring(TABLE1, interpolation)
    x, y = np.array(TABLE1, dtype=float).T
    np.testing.assert_allclose(sp(x), y, atol=1e-14)
    breaks, coefs = sp.pieces()
    last = np.polyval(coefs[-1], 1.2 - breaks[-1])  # beyond x = 1: the last piece continued
    assert sp(1.2) == pytest.approx(last, rel=1e-14)
    if interpolation == "pchip":  # monotone between the points
        assert np.all(np.diff(sp(np.linspace(0, 1, 1001))) >= -1e-15)


@pytest.mark.parametrize("beta0", [115.0, 140.0, 165.0])
def test_the_paper_legs_are_special_cases_forces(beta0):
    """Forces equal to 1e-12 relative over the whole compression range."""
    pairs = [
        (sl.leg("jcurve", 20.0, beta0), sl.leg("segmented", 20.0, beta0, spring=Spring(TABLE1))),
        (sl.leg("constant", 20.0, beta0), sl.leg("segmented", 20.0, beta0, spring=Spring(LINEAR))),
        (sl.leg("slip", 20.0), sl.leg("slip", 20.0, spring=Spring(LINEAR))),
    ]
    for builtin, data in pairs:
        a, b = builtin.force(COMPRESSION), data.force(COMPRESSION)
        np.testing.assert_allclose(b, a, rtol=1e-12, atol=0)
        assert data.force(0.1) == pytest.approx(builtin.force_10, rel=1e-12)


@pytest.mark.parametrize(
    "model, beta0, points",
    [("jcurve", 115.0, TABLE1), ("constant", 165.0, LINEAR), ("slip", None, LINEAR)],
)
def test_the_paper_legs_are_special_cases_grids(model, beta0, points):
    """Steps-to-fall equal cell for cell on the paper's 64 x 64 grid (three speeds here;
    the whole default study in BENCHMARKS.md)."""
    g = sl.Grid()
    data_model = "slip" if model == "slip" else "segmented"
    v = [7.0, 29.0, 36.0]
    a = cells_at_speeds(model, beta0, v, g.k_tilde, g.alpha0)
    b = cells_at_speeds(data_model, beta0, v, g.k_tilde, g.alpha0, spring=Spring(points))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert (a[0] == 50).any()  # the speeds hold stable cells, so the test can fail


def test_a_new_curve_gives_a_new_leg():
    """A curve stiffer than J below 10 % (pchip through other points) moves the cells."""
    g = sl.Grid(n_k=16, n_alpha=16)
    sp = Spring(((0, 0), (0.2, 0.3), (0.6, 0.5), (1, 1)), "pchip")
    a = cells_at_speeds("jcurve", 115.0, [29.0], g.k_tilde, g.alpha0)[0]
    b = cells_at_speeds("segmented", 115.0, [29.0], g.k_tilde, g.alpha0, spring=sp)[0]
    assert not np.array_equal(a, b)


def test_models_and_springs_must_agree():
    with pytest.raises(ValueError, match="spring_points is required for model 'segmented'"):
        sl.leg("segmented", 10.0, 115.0)
    with pytest.raises(ValueError, match="model 'jcurve' has its own knee spring"):
        sl.leg("jcurve", 10.0, 115.0, spring=Spring(LINEAR))
    with pytest.raises(ValueError, match="beta0 has no meaning for model 'slip'"):
        sl.leg("slip", 10.0, 115.0, spring=Spring(LINEAR))


def test_a_pchip_curve_keeps_the_integrators_accuracy_across_its_breakpoints():
    """A pchip curve is only C1 at its interior points; the stance ends a step at each
    crossing, so one stance conserves energy as the smooth laws do (1e-10 relative; before
    the step ends it was 1.3e-10 for a C1 curve, issue 13)."""
    import math

    from springlegs import kernels

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    for a0 in (45.0, 50.0, 60.0):
        a = math.radians(a0)
        x0, y0, vx0, vy0 = -math.cos(a), math.sin(a), 29.0, -1.0
        f, x, y, vx, vy, _t = kernels.stance(x0, y0, vx0, vy0, m.kernel_leg(), Dop853(1e-11, 1e-12))
        assert f == 0 and math.hypot(x, y) == pytest.approx(1.0, abs=1e-12)
        e0 = 0.5 * (vx0**2 + vy0**2) + m.g * y0
        assert 0.5 * (vx**2 + vy**2) + m.g * y == pytest.approx(e0, rel=1e-10)


def test_no_curve_compiles_the_kernels_again():
    """One compiled kernel per record type, none per curve: another curve (other points,
    other interpolation, as knee or leg spring) reuses the compiled grid kernel."""
    from springlegs import _jit, kernels

    if _jit.numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("the parallel kernel needs two cores")

    def compiled():  # the grid kernels' signatures (one thread calls the serial one)
        return {
            k: len(getattr(kernels, k).signatures)
            for k in ("steps_to_fall_grid", "steps_to_fall_grid_serial")
        }

    g = sl.Grid(n_k=3, n_alpha=3)
    for threads in (1, 2):
        cells_at_speeds(
            "segmented", 115.0, [29.0], g.k_tilde, g.alpha0, spring=Spring(LINEAR), threads=threads
        )
    n = compiled()
    assert all(n.values()), n
    for sp in (Spring(TABLE1), Spring(TABLE1, "pchip"), Spring(((0, 0), (0.3, 0.2), (1, 1)))):
        for threads in (1, 2):
            kw = dict(spring=sp, threads=threads)
            cells_at_speeds("segmented", 140.0, [29.0], g.k_tilde, g.alpha0, **kw)
            cells_at_speeds("slip", None, [29.0], g.k_tilde, g.alpha0, **kw)
    assert compiled() == n


@pytest.mark.e2e
def test_the_paper_legs_as_data_give_the_default_study_cell_for_cell():
    """Issue 13: the whole default study (every configuration, speed and cell) with each
    leg given as data equals the built-in study."""
    import yaml

    from springlegs.pipeline.config import study_work
    from springlegs.simulate import sweep_cells
    from workflow import ROOT

    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    as_data = {"jcurve": ("segmented", TABLE1), "constant": ("segmented", LINEAR)}
    for name, params, v in study_work(cfg):
        model, points = as_data.get(params["model"], ("slip", LINEAR))
        twin = {**params, "model": model, "spring": Spring(points).as_dict()}
        a, b = sweep_cells(params, v), sweep_cells(twin, v)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), name


def test_a_curve_reaches_the_kernels_as_an_interned_read_only_buffer():
    """The kernels read a data spring's pieces through an address (no arrays in the leg
    record, whose reference counts cost 20-30 % of a stance): equal curves share one
    buffer, the buffer cannot be written, and the compiled load reads it back."""
    from springlegs import _jit

    a = sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1, "pchip")).kernel_leg()
    b = sl.leg("segmented", 30.0, 140.0, spring=Spring(TABLE1, "pchip")).kernel_leg()
    c = sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1)).kernel_leg()
    assert a.curve == b.curve != c.curve
    breaks, coefs = Spring(TABLE1, "pchip").pieces()
    assert (a.n_pieces, a.n_coefs) == coefs.shape == (4, 4)
    buf = _jit._BUFFERS[a.curve]
    assert not buf.flags.writeable
    want = np.concatenate([breaks, coefs.ravel()])
    got = [_jit.load(a.curve, i) for i in range(want.size)]
    np.testing.assert_array_equal(got, want)
    with pytest.raises(ValueError, match="no values"):
        _jit.constant_buffer([])


def _steps_in_a_spawned_process(record):
    return record.n_pieces


def test_a_record_holding_an_address_refuses_to_reach_another_process():
    """The address in a data spring's record means nothing in another process: pickling
    the record (how multiprocessing sends it) fails with a message that says what to send
    instead, rather than handing a dangling address to the kernels there. The LegModel
    itself travels, and builds its record where it arrives."""
    import multiprocessing
    import pickle

    model = sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1, "pchip"))
    rec = model.kernel_leg()
    with pytest.raises(TypeError, match="cannot be sent to another process; send the LegModel"):
        pickle.dumps(rec)
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool, pytest.raises(TypeError, match="send the LegModel"):
        pool.apply(_steps_in_a_spawned_process, (rec,))
    assert pickle.loads(pickle.dumps(model)).kernel_leg().n_pieces == rec.n_pieces
    # in this process the record copies as itself (immutable), and the built-in legs'
    # records hold no address and pickle as plain tuples
    import copy

    assert copy.deepcopy(rec) is rec and copy.copy(rec) is rec
    plain = sl.leg("jcurve", 20.0, 115.0).kernel_leg()
    assert pickle.loads(pickle.dumps(plain)) == plain


def test_data_springs_give_the_same_forces_without_numba():
    """SPRINGLEGS_NO_JIT=1 (plain Python, the buffer read from the registry) gives the
    compiled forces of a pchip knee spring and a polynomial leg spring."""
    import json
    import os
    import subprocess
    import sys

    code = (
        "import json, numpy as np, springlegs as sl\n"
        "from springlegs.springs import Spring\n"
        f"T = {TABLE1!r}\n"
        "x = np.linspace(0, 0.3, 31)\n"
        "k = sl.leg('segmented', 20.0, 115.0, spring=Spring(T, 'pchip')).force(x)\n"
        "s = sl.leg('slip', 20.0, spring=Spring(T)).force(x)\n"
        "print(json.dumps([k.tolist(), s.tolist()]))\n"
    )
    env = {**os.environ, "SPRINGLEGS_NO_JIT": "1"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    k, s = json.loads(out.stdout)
    x = np.linspace(0, 0.3, 31)
    np.testing.assert_allclose(
        k, sl.leg("segmented", 20.0, 115.0, spring=Spring(TABLE1, "pchip")).force(x), rtol=1e-13
    )
    np.testing.assert_allclose(s, sl.leg("slip", 20.0, spring=Spring(TABLE1)).force(x), rtol=1e-13)


def _stance_reference(m, x0, y0, vx0, vy0):
    """The stance of leg model ``m`` (a pchip knee spring) by scipy's DOP853 at rtol 1e-13,
    restarted at every breakpoint crossing (each piece is smooth), to the lift-off."""
    from scipy.integrate import solve_ivp

    from springlegs import equations as eq

    leg = m.kernel_leg()
    breaks = m.spring.pieces()[0][1:]

    def rhs(_t, s):
        ax, ay, db = eq.stance_derivs(s[0], s[1], s[2], s[3], s[4], leg)
        return [s[2], s[3], ax, ay, db]

    def liftoff(_t, s):
        return np.hypot(s[0], s[1]) - leg.l0

    liftoff.terminal, liftoff.direction = True, 1.0
    directions = [1.0] * len(breaks)  # the knee flexes first, then extends
    t0, s = 0.0, [x0, y0, vx0, vy0, 0.0]
    for _ in range(4 * len(breaks) + 1):
        events = [liftoff]
        for xi, d in zip(breaks, directions, strict=True):

            def crossing(_t, s, xi=xi):
                return s[4] / leg.dbeta30 - xi

            crossing.terminal, crossing.direction = True, d
            events.append(crossing)
        r = solve_ivp(
            rhs, (t0, t0 + 1.0), s, method="DOP853", rtol=1e-13, atol=1e-15, events=events
        )
        t0, s = r.t[-1], r.y[:, -1]
        if len(r.t_events[0]):
            return s, t0
        for i in range(len(breaks)):
            if len(r.t_events[i + 1]):
                directions[i] = -directions[i]
    raise AssertionError("no lift-off")


@pytest.mark.parametrize("v", [7.0, 29.0])
def test_a_pchip_stance_matches_a_reference_restarted_at_each_breakpoint(v):
    """The lift-off state and time of stances across a pchip curve's breakpoints agree with
    scipy's DOP853 at rtol 1e-13 restarted at each crossing, to 1e-10 (m, s; velocities
    relative to the speed): the kinks cost the stance no accuracy."""
    import math

    from springlegs import kernels

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    for a0 in (50.0, 60.0, 70.0):
        a = math.radians(a0)
        x0, y0 = -math.cos(a) * m.l0, math.sin(a) * m.l0
        f, x, y, vx, vy, t = kernels.stance(x0, y0, v, -0.5, m.kernel_leg(), Dop853(1e-11, 1e-12))
        assert f == 0
        ref, t_ref = _stance_reference(m, x0, y0, v, -0.5)
        assert abs(x - ref[0]) < 1e-10 and abs(y - ref[1]) < 1e-10
        assert abs(vx - ref[2]) < 1e-10 * v and abs(vy - ref[3]) < 1e-10 * v
        assert t == pytest.approx(t_ref, abs=1e-10)


def _touchdown_point(m, a0=60.0, v=29.0):
    """The stance point at touchdown (state and derivatives) of leg model ``m``."""
    import math

    from springlegs import equations as eq

    a = math.radians(a0)
    x0, y0 = -math.cos(a) * m.l0, math.sin(a) * m.l0
    leg = m.kernel_leg()
    return eq.stance_point(x0, y0, v, -0.5, 0.0, leg)


def _before_the_first_breakpoint(m):
    """The stance point 4 ms after touchdown (x = 0.217, on the first piece) of ``m``."""
    from springlegs.integrators import rk_step

    a = _touchdown_point(m)
    for _ in range(4):
        a, _err = rk_step(a, 1e-3, _locked(m, 0), Dop853(1e-11, 1e-12))
    return a


def _locked(m, piece):
    from springlegs import equations as eq

    return eq.with_piece(m.kernel_leg(), piece)


def test_a_dop853_step_that_leaves_its_curve_piece_ends_where_it_leaves():
    """A DOP853 step locked on a pchip curve's first piece that runs past x = 0.25 is cut
    there, on its dense output: the end's x is the breakpoint to 1e-14, the state there is
    a real step of that size on the same piece to 1e-12 (of l0, the speed and 1 rad), and
    the next piece is 1."""
    from springlegs import equations as eq
    from springlegs._dop853_step import dop853_step
    from springlegs.integrators import rk_step_piece

    def rk_step(a, h, leg, integ):  # the plain step (rk_step takes a CurveLeg's cut too)
        return dop853_step(a, h, leg, integ.rtol, integ.atol)

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    a = _before_the_first_breakpoint(m)
    leg0 = _locked(m, 0)
    integ = Dop853(1e-11, 1e-12)
    h = 1.5e-3  # x reaches about 0.28
    b_full, _err = rk_step(a, h, leg0, integ)
    assert eq.spring_coordinate(leg0, b_full) > 0.25
    b, err, s, piece = rk_step_piece(a, h, leg0, integ)
    assert err < 1.0 and 0.0 < s < h and piece == 1
    assert eq.spring_coordinate(leg0, b) == pytest.approx(0.25, abs=1e-14)
    b_real, _e = rk_step(a, s, leg0, integ)
    scale = np.array([m.l0, m.l0, 29.0, 29.0, 1.0])  # m, m, m/s, m/s, rad
    assert np.all(np.abs(np.subtract(b[:5], b_real[:5])) <= 1e-12 * scale)
    # its derivatives are the next piece's (pchip is C1: the same force to rounding)
    d = eq.stance_derivs(*b[:5], _locked(m, 1))
    np.testing.assert_array_equal(b[5:], d)
    # a step that stays on the piece is not cut
    b2, _err, s2, piece2 = rk_step_piece(a, 5e-4, leg0, integ)
    assert s2 == float("inf") and piece2 == 0
    np.testing.assert_array_equal(b2, rk_step(a, 5e-4, leg0, integ)[0])


@pytest.mark.parametrize(
    "direction, h",
    [("up", h) for h in (1.1e-3, 1.3e-3, 1.5e-3, 1.64e-3)]
    + [("down", h) for h in (2e-4, 4e-4, 6e-4, 8e-4)],
)
def test_a_cut_step_ends_on_the_breakpoint_to_rounding(direction, h):
    """Steps that leave a pchip curve's piece at x = 0.25 while compressing (up, from the
    first piece) and extending (down, from the second), ending at fractions 0.14-0.68 of
    the step: the cut ends on the breakpoint to 1e-15 (the root of x on the dense output to
    ~1e-15 of the step), at the state of a real step of that size to the integrator's own
    tolerance (1e-11 of l0, the speed and 1 rad), on the piece beyond."""
    from springlegs import equations as eq
    from springlegs._dop853_step import dop853_step
    from springlegs.integrators import rk_step_piece

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    if direction == "up":
        a, leg, nxt = _before_the_first_breakpoint(m), _locked(m, 0), 1
    else:
        leg, nxt = _locked(m, 1), 0
        x0, y0, u0, w0, b0 = 0.3, 0.85, 5.0, 25.0, 0.26 * m.dbeta30  # extending
        a = eq.stance_point(x0, y0, u0, w0, b0, leg)
    b, err, s, piece = rk_step_piece(a, h, leg, Dop853(1e-11, 1e-12))
    assert err < 1.0 and 0.1 * h < s < 0.7 * h and piece == nxt
    assert abs(eq.spring_coordinate(leg, b) - 0.25) <= 1e-15
    b_real, _e = dop853_step(a, s, leg, 1e-11, 1e-12)
    scale = np.array([m.l0, m.l0, 29.0, 29.0, 1.0])  # m, m, m/s, m/s, rad
    assert np.all(np.abs(np.subtract(b[:5], b_real[:5])) <= 1e-11 * scale)


@pytest.mark.parametrize("method", ["dp54", "rk4"])
def test_the_other_integrators_redo_a_step_that_leaves_its_curve_piece(method):
    """DP5(4) and RK4 have no dense output: a step that runs past the breakpoint is done
    again from its start to the crossing's cubic Hermite estimate, on the same piece."""
    from springlegs import equations as eq
    from springlegs.integrators import Dp54, Rk4, rk_step, rk_step_piece

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    a = _before_the_first_breakpoint(m)
    leg0 = _locked(m, 0)
    integ = Dp54(1e-6, 1e-9) if method == "dp54" else Rk4(1.5e-3)
    b, err, s, piece = rk_step_piece(a, 1.5e-3, leg0, integ)
    assert err < 1.0 and 0.0 < s < 1.5e-3 and piece == 1
    assert eq.spring_coordinate(leg0, b) == pytest.approx(0.25, abs=1e-6)
    np.testing.assert_array_equal(b, rk_step(a, s, leg0, integ)[0])


def test_a_step_that_starts_on_the_end_it_leaves_by_goes_on_on_the_piece_it_ends_on():
    """A step that starts at a breakpoint and runs straight off its piece through it (it
    turned there) is not cut: it ends on the piece below, which the next step takes."""
    import math

    from springlegs import equations as eq
    from springlegs.integrators import rk_step_piece

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    leg1 = _locked(m, 1)  # x in [0.25, 0.5)
    x0, y0, u0, w0 = 0.3, 0.85, 5.0, 25.0  # the leg extending: dbeta falls
    b0 = 0.25 * m.dbeta30
    a = eq.stance_point(x0, y0, u0, w0, b0, leg1)
    assert a[7] < 0.0
    b, err, s, piece = rk_step_piece(a, 2e-4, leg1, Dop853(1e-11, 1e-12))
    assert err < 1.0 and s == math.inf and piece == 0
    assert eq.spring_coordinate(leg1, b) < 0.25


@pytest.mark.parametrize("method", ["dp54", "rk4"])
def test_a_pchip_stance_by_the_other_integrators_agrees_with_the_reference(method):
    """The stance of a pchip knee spring by DP5(4) at tight tolerances and by RK4 with a
    small step (both cutting their steps at the breakpoints) agrees with scipy's DOP853
    restarted at each crossing: lift-off state to 1e-8 (DP5(4)) and 1e-6 (RK4)."""
    import math

    from springlegs import kernels
    from springlegs.integrators import Dp54, Rk4

    m = sl.leg("segmented", 30.0, 115.0, spring=Spring(TABLE1, "pchip"))
    integ, tol = (Dp54(1e-10, 1e-12), 1e-8) if method == "dp54" else (Rk4(2e-5), 1e-6)
    for a0 in (50.0, 60.0):
        a = math.radians(a0)
        x0, y0 = -math.cos(a) * m.l0, math.sin(a) * m.l0
        f, x, y, vx, vy, t = kernels.stance(x0, y0, 29.0, -0.5, m.kernel_leg(), integ)
        ref, t_ref = _stance_reference(m, x0, y0, 29.0, -0.5)
        assert f == 0
        np.testing.assert_allclose(
            [x, y, vx / 29.0, vy / 29.0, t], [*ref[:2], *(ref[2:4] / 29.0), t_ref], atol=tol
        )

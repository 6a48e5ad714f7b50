"""Apex return maps (spec §5): fixed points, slopes, symmetry of the periodic stance."""

import math

import numpy as np
import pytest

import springlegs as sl
from springlegs import kernels
from springlegs.integrators import Dop853
from springlegs.returnmap import _next_apex, energy_of, extended_map, return_map

FIG7A = dict(alpha0=50.0, energy=34424.8)


def test_energy_of_fig7a_speed():
    # spec §2: at 29 m/s and 1 m the energy is 34424.8 J
    assert energy_of(sl.leg("jcurve", 18.75, 115), 29.0) == pytest.approx(34424.8, abs=0.05)


@pytest.mark.parametrize("beta0", [115.0, 140.0])
def test_fixed_point_is_a_fixed_point(beta0):
    m = sl.leg("jcurve", 18.75, beta0)
    rm = return_map(m, **FIG7A)
    assert rm.fixed_points
    a = math.radians(50.0)
    integ = sl.Integrator()
    for fp in rm.fixed_points:
        assert _next_apex(m, FIG7A["energy"], fp.y, a, integ) == pytest.approx(fp.y, abs=1e-10)
        # slope against a plain central difference
        h = 1e-5
        d = (
            _next_apex(m, FIG7A["energy"], fp.y + h, a, integ)
            - _next_apex(m, FIG7A["energy"], fp.y - h, a, integ)
        ) / (2 * h)
        assert fp.slope == pytest.approx(d, abs=1e-4)
        assert fp.stable == (abs(fp.slope) < 1)
        assert fp.stable_paper == (fp.slope < 1)


def test_periodic_stance_is_symmetric():
    m = sl.leg("jcurve", 18.75, 115.0)
    fp = return_map(m, **FIG7A).fixed_points[0]
    a = math.radians(50.0)
    vx = math.sqrt(2 * (FIG7A["energy"] / m.m - m.g * fp.y))
    vy = -math.sqrt(2 * m.g * (fp.y - math.sin(a)))
    f, x, y, vxl, vyl, _ = kernels.stance(
        -math.cos(a), math.sin(a), vx, vy, m.kernel_leg(), Dop853(1e-11, 1e-12)
    )
    assert f == 0
    # mirror image of the touchdown: x -> -x, vy -> -vy
    assert x == pytest.approx(math.cos(a), abs=1e-8)
    assert y == pytest.approx(math.sin(a), abs=1e-8)
    assert vxl == pytest.approx(vx, abs=1e-7)
    assert vyl == pytest.approx(-vy, abs=1e-7)


def test_map_nan_where_it_falls_and_counts():
    m = sl.leg("jcurve", 23.8, 115.0)
    rm = return_map(m, 47.0, energy_of(m, 29.0), y_max=1.2, n=50)
    bad = rm.fall != 0
    assert bad.any() and (~bad).any()
    assert np.all(np.isnan(rm.y_next[bad]))
    assert np.all(np.isfinite(rm.y_next[~bad]))


def test_an_apex_above_the_energys_reach_is_its_own_fall_not_a_reversal():
    """E <= m g y leaves no speed at the apex: NO_SPEED_AT_APEX (it was labelled as a
    horizontal reversal in stance, a step that never began). `return_map` refuses such
    heights (y_max <= E/(m g)); the kernel labels the ones it is given."""
    m = sl.leg("jcurve", 23.8, 115.0)
    e = energy_of(m, 5.0)  # 5 m/s at 1 m: the energy reaches y = 1 + 25/(2 g) ~ 2.27 m
    top = e / (m.m * m.g)
    ys = np.array([1.0, top * 1.001, top + 1.0])
    y_out, fall = np.empty(3), np.empty(3, dtype=np.int8)
    kernels.return_map_kernel_serial(
        e, ys, math.radians(47.0), m.kernel_leg(), sl.Integrator().kernel(), y_out, fall
    )
    assert list(fall[1:]) == [sl.Fall.NO_SPEED_AT_APEX] * 2 and np.all(np.isnan(y_out[1:]))
    assert fall[0] != sl.Fall.NO_SPEED_AT_APEX


def test_return_map_rejects_bad_input():
    m = sl.leg("jcurve", 20.0, 115.0)
    with pytest.raises(ValueError, match="energy"):
        return_map(m, 50.0, -1.0)
    with pytest.raises(ValueError, match="alpha0"):
        return_map(m, 95.0, 3e4)


def test_a_map_without_a_fixed_point_is_continued_until_it_finds_one():
    """Issue 24 §3: a curve's fixed point is searched for beyond the map's span. Fig. 7a's
    J leg (fixed point at about 0.823 m) on a first span of 0.02 m, which ends below it: the
    continuation finds the same fixed point as the map drawn over the whole range."""
    m = sl.leg("jcurve", 18.75, 115.0)
    integ = sl.Integrator()
    whole = return_map(m, **FIG7A, span=0.1, n=41)
    (fp,) = whole.fixed_points
    y, y_next, fall, fps, first_end = extended_map(m, 50.0, FIG7A["energy"], 9, 0.02, integ)
    assert first_end == pytest.approx(m.l0 * math.sin(math.radians(50)) + 0.02)
    assert fp.y > first_end and [f.y for f in fps] == [pytest.approx(fp.y, abs=1e-10)]
    # it stopped at the first span that holds a fixed point, on the first span's spacing
    assert first_end < y[-1] < fp.y + 0.02 + 1e-12 and len(y) == len(set(y))
    assert np.allclose(np.diff(y), 0.02 / 8, rtol=1e-6)
    # every height is the map's own value there
    for yi, yn in list(zip(y, y_next, strict=True))[::7]:
        assert yn == _next_apex(m, FIG7A["energy"], yi, math.radians(50.0), integ)


def test_a_map_with_no_fixed_point_is_searched_up_to_the_height_with_no_speed_left():
    """Fig. 8's alpha0 = 44 deg at the study's bound has no fixed point anywhere: the map is
    continued to E/(m g), where the body would stand still at its apex."""
    m = sl.leg("jcurve", 40.0, 115.0)
    e = energy_of(m, 29.0)
    y, y_next, fall, fps, first_end = extended_map(m, 44.0, e, 41, 1.0, sl.Integrator())
    assert fps == [] and first_end < 2.0
    assert y[-1] == pytest.approx(e / (m.m * m.g), rel=1e-8)
    assert len(y) == len(y_next) == len(fall) and sorted(y) == y

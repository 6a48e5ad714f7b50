"""Issue 24 §2: the details of each claim kind, whole.

A claim's details are the report's evidence for its verdict (the interval where a force
ordering fails, the curves without a fixed point and how far each was searched, the apex
heights compared). Each test builds a small input by hand, derives the whole record from
it in the comments, and compares the record key for key, so that a changed key, value or
message fails (the mutation score of docs/mutation.md).
"""

import math

import numpy as np
import pytest
from test_claims import COMPARE, GRID, K_TILDE, FakeProvider, cells, forces

from paper_checks.claims import _y_next_at, difference, measure
from springlegs import metrics

SPEEDS = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def stable_at(speeds, swept=SPEEDS):
    """name 'a' swept at ``swept``: the stiffest k row has 3 stable cells at each speed of
    ``speeds``."""
    return FakeProvider({"a": {v: cells(3 if v in speeds else 0) for v in swept}})


def speed_range(provider, **fields):
    e = {"kind": "speed_range", "k_tilde": float(K_TILDE[-1]), "published": {"a": None}}
    return measure(provider, "C1", e | fields)


def test_speed_range_details_on_the_papers_sweep_and_the_whole_one():
    # stable at 2-5 m/s on row 5 (k~ = 50); the paper swept 1-4: 2-4 there, 2-5 over all
    r = speed_range(stable_at({2.0, 3.0, 4.0, 5.0}), paper_sweep=[1, 4])
    assert r == {
        "measured": {"a": [2.0, 4.0]},
        "details": {
            "a": {
                "k_index": 5,
                "k_tilde": 50.0,
                "contiguous": True,
                "speeds_swept": [1.0, 6.0],
                "paper's sweep [m/s]": [1, 4],
                "note": "over this run's whole sweep (1-6 m/s) the range is 2-5 m/s",
            }
        },
    }
    # the same range on both sweeps: no note; a gap at 4 m/s is not contiguous
    r = speed_range(stable_at({2.0, 3.0, 5.0}), paper_sweep=[1, 6])
    assert r["measured"] == {"a": [2.0, 5.0]}
    assert r["details"]["a"] == {
        "k_index": 5,
        "k_tilde": 50.0,
        "contiguous": False,
        "speeds_swept": [1.0, 6.0],
        "paper's sweep [m/s]": [1, 6],
    }
    # nothing stable on the paper's sweep, something beyond it
    r = speed_range(stable_at({5.0}), paper_sweep=[1, 4])
    assert r["measured"] == {"a": None}
    assert r["details"]["a"]["note"] == (
        "over this run's whole sweep (1-6 m/s) the range is 5-5 m/s"
    )
    # and nothing at all: no note either way
    r = speed_range(stable_at(set()), paper_sweep=[1, 4])
    assert r["measured"] == {"a": None} and "note" not in r["details"]["a"]
    r = speed_range(stable_at({2.0}))
    assert r["details"] == {
        "a": {"k_index": 5, "k_tilde": 50.0, "contiguous": True, "speeds_swept": [1.0, 6.0]}
    }
    assert r["measured"] == {"a": [2.0, 2.0]}


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"paper_sweep": [7, 8]}, "a: no sweep speed inside the paper's 7-8 m/s"),
        ({"k_tilde": 25.0}, "k_tilde = 25 is no node of the grid"),
    ],
)
def test_speed_range_not_evaluated_says_why(fields, message):
    r = speed_range(stable_at({2.0}), **fields)
    assert r["measured"] is None and r["details"] == {}
    assert r["not_evaluated"].startswith(message)


def test_speed_range_of_a_configuration_without_speeds_is_not_evaluated():
    r = speed_range(FakeProvider({"a": {}}))
    assert r == {"measured": None, "details": {}, "not_evaluated": "a: no speeds to evaluate"}


@pytest.mark.parametrize(
    "kind, speeds, value, details",
    [
        ("highest_speed", {2.0, 6.0}, 6.0, {"top_of_sweep": True, "speeds_swept": [1.0, 6.0]}),
        ("highest_speed", {2.0, 3.0}, 3.0, {"top_of_sweep": False, "speeds_swept": [1.0, 6.0]}),
        ("lowest_speed", {1.0, 3.0}, 1.0, {"bottom_of_sweep": True, "speeds_swept": [1.0, 6.0]}),
        ("lowest_speed", {3.0, 4.0}, 3.0, {"bottom_of_sweep": False, "speeds_swept": [1.0, 6.0]}),
        ("highest_speed", set(), None, {"speeds_swept": [1.0, 6.0]}),
        ("lowest_speed", set(), None, {"speeds_swept": [1.0, 6.0]}),
    ],
)
def test_highest_and_lowest_speed_details(kind, speeds, value, details):
    r = measure(stable_at(speeds), "C4", {"kind": kind, "published": {"a": 1.0}})
    assert r == {"measured": {"a": value}, "details": {"a": details}}


def test_speed_claims_without_speeds_are_not_evaluated():
    for kind in ("highest_speed", "lowest_speed"):
        r = measure(FakeProvider({"a": {}}), "C4", {"kind": kind, "published": {"a": 1.0}})
        assert r["not_evaluated"] == "a: no speeds to evaluate"


def test_per_speed_claims_details():
    # 3 stable cells in the stiffest row (k index 5), alpha0 columns 0-2, spacing 1 deg
    p = stable_at({3.0})
    r = measure(p, "C6", {"kind": "alpha_widths", "v0": 3, "published": {"a": [1, 1]}})
    assert r == {"measured": {"a": [3.0, 3.0]}, "details": {"a": {"cells": [3, 3], "d_alpha": 1.0}}}
    r = measure(p, "C8", {"kind": "stable_cells", "v0": 3, "published": {"a": 1}})
    assert r == {"measured": {"a": 3}, "details": {"a": {"grid_cells": 36}}}
    r = measure(p, "C10", {"kind": "minimum_k_tilde", "v0": 3, "published": {"a": 1}})
    assert r == {"measured": {"a": 50.0}, "details": {"a": {"k_index": 5}}}
    r = measure(p, "C10", {"kind": "minimum_k_tilde", "v0": 2, "published": {"a": 1}})
    assert r == {"measured": {"a": None}, "details": {"a": {"k_index": -1}}}  # -1: no row


FORCE = {"kind": "force_ordering", "compression_split": 0.1, "compression_max": 0.3}


def test_force_ordering_details_name_where_the_jcurve_is_not_below():
    # forces(j_low=False): at 0 < dl/l0 < 0.1 the J force is the linear one plus 0.1, so
    # it is above SLIP and the constant leg at every sample there, 0.01 to 0.09
    p = FakeProvider({}, forces=forces(j_low=False))
    r = measure(p, "Q1", FORCE | {"beta0": [115]})
    assert r["measured"] is False
    assert r["details"] == {
        "beta0=115: jcurve below slip and constant for dl/l0 < 0.1": False,
        "beta0=115: dl/l0 where jcurve >= slip (below 0.1)": pytest.approx([0.01, 0.09]),
        "beta0=115: dl/l0 where jcurve >= constant (below 0.1)": pytest.approx([0.01, 0.09]),
        "beta0=115: jcurve above slip and constant for 0.1 < dl/l0 <= 0.3": True,
        "§3.1/§3.2 first subinterval: larger beta0, smaller force": True,
        "§3.1 second subinterval: smaller beta0, larger force": True,
        "§3.2 second subinterval: larger beta0, larger force": True,
    }


def _two_knee_angles(j165):
    f = forces(j_low=True)
    f["jcurve-165"], f["constant-165"], f["slip-165"] = j165(f), f["constant-115"], f["slip-115"]
    return FakeProvider({}, forces=f)


@pytest.mark.parametrize(
    "scale_lo, scale_hi, dec_lo, dec_hi, inc_hi, below",
    [
        (0.9, 0.99, True, True, False, True),  # 165 smaller everywhere: §3.1's order
        (0.9, 1.01, True, False, True, True),  # 165 larger above 0.1: §3.2's order
        # 165 larger below 0.1 too; 1.2 (x/0.1)^2 passes x/0.1 at dl/l0 = 0.083
        (1.2, 1.01, False, False, True, False),
    ],
)
def test_force_ordering_details_of_the_knee_angle_orders(
    scale_lo, scale_hi, dec_lo, dec_hi, inc_hi, below
):
    x = np.linspace(0.0, 0.3, 31)

    def j165(f):
        j = np.asarray(f["jcurve-115"])
        return list(np.where(x < 0.1, j * scale_lo, j * scale_hi))

    r = measure(_two_knee_angles(j165), "Q1", FORCE | {"beta0": [165, 115]})
    det = r["details"]
    assert det["§3.1/§3.2 first subinterval: larger beta0, smaller force"] is dec_lo
    assert det["§3.1 second subinterval: smaller beta0, larger force"] is dec_hi
    assert det["§3.2 second subinterval: larger beta0, larger force"] is inc_hi
    below_165 = det["beta0=165: jcurve below slip and constant for dl/l0 < 0.1"]
    assert below_165 is below
    if not below:
        where = det["beta0=165: dl/l0 where jcurve >= slip (below 0.1)"]
        assert where == pytest.approx([0.09, 0.09])
    assert r["measured"] is (dec_lo and (dec_hi or inc_hi) and below)


def fp(y, slope=0.5):
    return {"y": y, "slope": slope, "stable": abs(slope) < 1, "stable_paper": slope < 1}


def curve(key, value, y, y_next, fps, **extra):
    c = {key: value, "y": y, "y_next": y_next, "fixed_points": fps, "max_compression": 0.3}
    return c | extra


def test_fixed_point_claim_details_by_speed_with_an_exploration():
    # v0 = 29: two fixed points (the higher one is the curve's), defined on 1.0-1.1;
    # v0 = 31: none, searched up to 40 m, defined on 1.1-1.2. Under the exploration both
    # have one and the lower speed's is higher: the claim holds there
    rm = {
        "curves": [
            curve("v0", 31.0, [1.0, 1.1, 1.2], [None, 1.0, 0.9], [], searched_to=40.0),
            curve("v0", 29.0, [1.0, 1.1, 1.2], [1.05, 1.1, None], [fp(1.1), fp(1.15, -1.5)]),
        ]
    }
    x = {"curves": [curve("v0", v, [1.0], [1.0], [fp(y)]) for v, y in ((29.0, 1.3), (31.0, 1.2))]}
    for c in x["curves"]:
        c["max_compression"] = 0.35
    p = FakeProvider({}, {"m": rm, "x": x})
    e = {"kind": "returnmap_fixed_points", "returnmap": "m", "by": "v0", "explorations": ["x"]}
    r = measure(p, "Q8", e)
    assert r["measured"] is False
    assert r["details"] == {
        "v0=29": fp(1.15, -1.5),
        "v0=31": None,
        "v0=29 defined on y": [1.0, 1.1],
        "v0=31 defined on y": [1.1, 1.2],
        "max_compression": 0.3,
        "all curves have a fixed point": False,
        "curves without a fixed point": "v0 = 31",
        "searched for one up to y [m]": {"v0=31": 40.0},
        "lower speed, higher fixed point": False,
        "exploration x (max_compression 0.35): v0=29": fp(1.3),
        "exploration x (max_compression 0.35): v0=31": fp(1.2),
        "the claim under exploration x": "holds",
    }


def test_fixed_point_claim_details_by_knee_angle():
    # Fig. 7a: ordered by beta0; no defined-interval or bound entries
    rm = {
        "curves": [
            curve("beta0", 165.0, [1.0, 1.2], [1.0, 1.1], [fp(0.78)]),
            curve("beta0", 115.0, [1.0, 1.2], [1.0, 1.1], [fp(0.82)]),
        ]
    }
    x = {
        "curves": [
            curve("beta0", b, [1.0], [1.0], [fp(y)]) for b, y in ((115.0, 0.7), (165.0, 0.8))
        ]
    }
    p = FakeProvider({}, {"m": rm, "x": x})
    e = {"kind": "returnmap_fixed_points", "returnmap": "m", "by": "beta0", "explorations": ["x"]}
    r = measure(p, "Q7", e)
    assert r["measured"] is True
    assert r["details"] == {
        "beta0=115": fp(0.82),
        "beta0=165": fp(0.78),
        "all curves have a fixed point": True,
        "smaller beta0, higher fixed point": True,
        "exploration x (max_compression 0.3): beta0=115": fp(0.7),
        "exploration x (max_compression 0.3): beta0=165": fp(0.8),
        "the claim under exploration x": "does not hold",
    }


def fig8(*curves):
    return FakeProvider({}, {"m": {"curves": [curve("alpha0", *c[:4], **c[4]) for c in curves]}})


Q9 = {"kind": "returnmap_alpha0_order", "returnmap": "m"}


def test_fig8_details_count_the_common_heights_of_each_pair():
    # 44 vs 46: both defined at 1.05, 1.1, 1.15, 1.2 (44's grid ends at 1.2, 46's starts at
    # 1.05), y_i+1 lower on 46 at each; 46 vs 48: 48 is defined only at 1.2 (its 1.0 falls,
    # so nothing is interpolated below 1.2): one height, lower on 48
    p = fig8(
        (44.0, [1.0, 1.1, 1.2], [1.5, 1.4, 1.3], [fp(1.3)], {}),
        (46.0, [1.05, 1.15, 1.25], [1.35, 1.25, 1.15], [fp(1.2)], {}),
        (48.0, [1.0, 1.2], [None, 1.1], [], {"searched_to": 30.0}),
    )
    r = measure(p, "Q9", Q9)
    assert r["measured"] is False
    assert r["details"] == {
        "alpha0=44": fp(1.3),
        "alpha0=46": fp(1.2),
        "alpha0=48": None,
        "curves with a fixed point": "2 of 3",
        "all curves have a fixed point": False,
        "curves without a fixed point": "alpha0 = 48",
        "searched for one up to y [m]": {"alpha0=48": 30.0},
        "fixed point falls as alpha0 rises": False,
        "alpha0=44 vs 46: apex heights compared": 4,
        "alpha0=46 vs 48: apex heights compared": 1,
        "y_i+1 falls as alpha0 rises (common y_i)": True,
        "apex heights where y_i+1 does not fall": "0 of 5",
    }


def test_fig8_details_count_the_heights_where_the_order_breaks():
    # 46's y_i+1 at 1.15 is 1.38, above 44's 1.35 there; at 1.1 and 1.2 the interpolated
    # 1.365 and 1.265 stay below 44's 1.4 and 1.3
    p = fig8(
        (44.0, [1.0, 1.1, 1.2], [1.5, 1.4, 1.3], [fp(1.3)], {}),
        (46.0, [1.05, 1.15, 1.25], [1.35, 1.38, 1.15], [fp(1.2)], {}),
    )
    r = measure(p, "Q9", Q9)
    assert r["measured"] is False
    assert r["details"] == {
        "alpha0=44": fp(1.3),
        "alpha0=46": fp(1.2),
        "curves with a fixed point": "2 of 2",
        "all curves have a fixed point": True,
        "fixed point falls as alpha0 rises": True,
        "alpha0=44 vs 46: apex heights compared": 4,
        "y_i+1 falls as alpha0 rises (common y_i)": False,
        "apex heights where y_i+1 does not fall": "1 of 4",
    }


def test_fig8_curves_sharing_no_height_are_not_evaluated():
    p = fig8(
        (44.0, [1.0, 1.1], [1.5, 1.4], [fp(1.3)], {}),
        (46.0, [1.2, 1.3], [1.35, 1.25], [fp(1.2)], {}),
    )
    r = measure(p, "Q9", Q9)
    assert r == {
        "measured": None,
        "details": {},
        "not_evaluated": "no apex height where two neighbouring curves are both defined",
    }
    r = measure(fig8((44.0, [1.0], [1.0], [fp(1.0)], {})), "Q9", Q9)
    assert r["not_evaluated"] == "m has 1 curve: no order to compare"


def test_fig8_explorations_are_reported_and_judged_apart_from_the_verdict():
    # the map fails (48 has no fixed point); exploration "x" at steeper angles holds (fixed
    # points 1.2 > 1.1, y_i+1 lower on 52 at 1.0 and 1.1); on "y" the fixed point falls but
    # y_i+1 does not between its second and third curves (1.05 on 52 against 1.0 on 50 at
    # y_i = 1.0), and "z" has one curve: no order to compare, which leaves the verdict on the
    # map as it is
    base = fig8(
        (46.0, [1.0, 1.1], [1.3, 1.2], [fp(1.2)], {}),
        (48.0, [1.0, 1.1], [1.2, 1.1], [], {"searched_to": 30.0}),
    )
    x = [curve("alpha0", 50.0, [1.0, 1.1], [1.3, 1.2], [fp(1.2)])]
    x.append(curve("alpha0", 52.0, [1.0, 1.1], [1.2, 1.1], [fp(1.1, -0.9)]))
    y = [curve("alpha0", 48.0, [1.0], [1.1], [fp(1.3)])]
    y.append(curve("alpha0", 50.0, [1.0], [1.0], [fp(1.2)]))
    y.append(curve("alpha0", 52.0, [1.0], [1.05], [fp(1.1)]))
    z = [curve("alpha0", 54.0, [1.0], [1.0], [fp(1.0)])]
    # "v": y_i+1 falls but the fixed point rises; "w": 52 has none and a higher y_i+1 (both
    # parts named), on maps computed without the compression bound (a reading of the
    # readings study)
    v = [curve("alpha0", 50.0, [1.0], [1.0], [fp(1.0)])]
    v.append(curve("alpha0", 52.0, [1.0], [0.9], [fp(1.1)]))
    w = [curve("alpha0", 50.0, [1.0], [1.0], [fp(1.0)], max_compression=None)]
    w.append(curve("alpha0", 52.0, [1.0], [1.1], [], searched_to=9.0, max_compression=None))
    maps = {"m": base._rm["m"], "x": {"curves": x}, "y": {"curves": y}}
    maps |= {"v": {"curves": v}, "w": {"curves": w}}
    p = FakeProvider({}, maps | {"z": {"curves": z}})
    r = measure(p, "Q9", {**Q9, "explorations": ["x", "y", "z", "v", "w"]})
    assert r["measured"] is False
    assert r["details"]["all curves have a fixed point"] is False
    explored = {k: v for k, v in r["details"].items() if "exploration" in k}
    assert explored == {
        "exploration x (max_compression 0.3): alpha0=50": fp(1.2),
        "exploration x (max_compression 0.3): alpha0=52": fp(1.1, -0.9),
        "the claim under exploration x": "holds",
        "exploration y (max_compression 0.3): alpha0=48": fp(1.3),
        "exploration y (max_compression 0.3): alpha0=50": fp(1.2),
        "exploration y (max_compression 0.3): alpha0=52": fp(1.1),
        "the claim under exploration y": "does not hold (y_i+1 not lower on alpha0 = 52 than "
        "on 50 at 1 of 1 common apex heights)",
        "exploration z (max_compression 0.3): alpha0=54": fp(1.0),
        "the claim under exploration z": "not evaluated (z has 1 curve: no order to compare)",
        "exploration v (max_compression 0.3): alpha0=50": fp(1.0),
        "exploration v (max_compression 0.3): alpha0=52": fp(1.1),
        "the claim under exploration v": "does not hold (the fixed point does not fall as "
        "alpha0 rises)",
        "exploration w (max_compression none): alpha0=50": fp(1.0),
        "exploration w (max_compression none): alpha0=52": None,
        "the claim under exploration w": "does not hold (no fixed point at alpha0 = 52; y_i+1 "
        "not lower on alpha0 = 52 than on 50 at 1 of 1 common apex heights)",
    }
    # the verdict's details are the map's alone
    alone = measure(base, "Q9", Q9)["details"]
    assert {k: v for k, v in r["details"].items() if k not in explored} == alone


def test_y_next_at_the_ends_of_a_curve_and_of_its_defined_runs():
    c = {"y": [1.0, 1.1, 1.2, 1.3], "y_next": [2.0, 3.0, None, 5.0]}
    ys = [0.9, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3, 1.4]
    got = _y_next_at(c, ys)
    want = [math.nan, 2.0, 2.5, 3.0, math.nan, math.nan, math.nan, 5.0, math.nan]
    assert got == pytest.approx(want, nan_ok=True)
    # one grid point alone: its value there and nowhere else
    assert _y_next_at({"y": [1.0], "y_next": [2.0]}, [0.5, 1.0, 1.5]) == pytest.approx(
        [math.nan, 2.0, math.nan], nan_ok=True
    )


@pytest.mark.parametrize(
    "a, b, d",
    [
        (None, None, 0.0),
        (None, 1.0, math.inf),
        ([1.0, 2.0], None, math.inf),
        ([1.0, 2.0], [1.5, 4.0], 2.0),
        ([1.0, 2.0], [1.0], math.inf),
        ([], [], 0.0),
        (3, 5.5, 2.5),
    ],
)
def test_difference_of_claim_values(a, b, d):
    assert difference(a, b) == d


def test_metrics_csv_text_is_exact_and_reads_back_typed(tmp_path):
    rows = [
        {"v0": 0.1, "n": 3, "ok": True, "k": math.nan, "name": "a b"},
        {"v0": 1 / 3, "n": -1, "ok": False, "k": 2.0, "name": "x"},
    ]
    path = metrics.write_csv(rows, tmp_path / "sub" / "m.csv")
    assert path.read_text() == (
        "v0,n,ok,k,name\n0.1,3,true,nan,a b\n0.3333333333333333,-1,false,2.0,x\n"
    )
    back = metrics.read_csv(path)
    assert back[1] == rows[1] and isinstance(back[1]["n"], int)
    assert math.isnan(back[0]["k"]) and {k: v for k, v in back[0].items() if k != "k"} == {
        "v0": 0.1,
        "n": 3,
        "ok": True,
        "name": "a b",
    }


# ------------------------------------------------------------ boundaries the records turn on
def test_a_k_tilde_exactly_a_thousandth_of_the_spacing_off_a_node_is_that_node():
    v = [0.0, 1000.0, 2000.0]  # spacing 1000: the bound is 1.0 exactly
    assert metrics.grid_row(v, 1001.0) == 1 and metrics.grid_row(v, 999.0) == 1
    with pytest.raises(ValueError, match="k_tilde = 1001.5 is no node of the grid"):
        metrics.grid_row(v, 1001.5)


def test_the_metrics_of_an_empty_map_and_of_a_row_never_stable():
    assert metrics.alpha_widths(np.zeros((0, 0), dtype=bool), 1.0) == (0, 0, 0.0, 0.0)
    lo, hi, contiguous, n = metrics.speed_range(np.zeros((3, 4), dtype=bool), np.arange(3.0))
    assert math.isnan(lo) and math.isnan(hi) and (contiguous, n) == (True, 0)
    r = speed_range(stable_at(set()))
    assert r["details"]["a"]["contiguous"] is True


def test_the_metrics_tables_columns(tmp_path):
    """The per-speed and per-k~ tables' columns (README, docs/results.md), in order."""
    import springlegs as sl
    from springlegs import store

    ds = store.sweep(
        "slip", None, [5.0], sl.Grid(0, 50, 6, 30, 90, 6), 4, 1.0, sl.Integrator(), progress=False
    )
    assert list(metrics.per_speed(ds)[0]) == [
        "v0",
        "stable_cells",
        "alpha1_cells",
        "alpha2_cells",
        "alpha1_deg",
        "alpha2_deg",
        "k_min_index",
        "k_min",
    ]
    assert list(metrics.per_k_tilde(ds)[0]) == [
        "k_index",
        "k_tilde",
        "v_low",
        "v_high",
        "contiguous",
        "n_speeds",
    ]


def test_metrics_csv_bytes_one_row_and_new_directories(tmp_path):
    path = metrics.write_csv([{"a": 1.5, "b": "x"}], tmp_path / "new" / "deeper" / "t.csv")
    assert path.read_bytes() == b"a,b\n1.5,x\n"  # \n line ends, not csv's default \r\n


def test_the_lowest_k_row_is_a_minimum_k_tilde_like_any_other():
    from test_claims import k_min_map

    p = FakeProvider({"a": {3.0: k_min_map(0)}})
    r = measure(p, "C10", {"kind": "minimum_k_tilde", "v0": 3, "published": {"a": 0.0}})
    assert r == {"measured": {"a": 0.0}, "details": {"a": {"k_index": 0}}}


def test_the_papers_sweep_and_a_comparisons_speeds_include_their_ends():
    r = speed_range(stable_at({1.0, 2.0}), paper_sweep=[1, 4])
    assert r["measured"] == {"a": [1.0, 2.0]}
    p = two({"a": [9, 1, 1], "b": [4, 5, 6]})  # "a" is not the smallest only at 1 m/s
    r = measure(p, "Q2", {"kind": "smallest_region", **COMPARE})
    assert r["measured"] is False
    assert r["details"]["counterexamples"] == [{"v0": 1.0, "a": [9], "b": [4]}]


def two(cells_per_name, maker=cells):
    return FakeProvider(
        {n: {float(i + 1): maker(x) for i, x in enumerate(xs)} for n, xs in cells_per_name.items()}
    )


def test_a_comparison_lists_its_first_ten_counterexamples_and_counts_all():
    p = two({"a": [9] * 12, "b": [4] * 12})
    r = measure(
        p, "Q2", {"kind": "smallest_region", "speeds": [1, 12], "configurations": ["a", "b"]}
    )
    assert r["measured"] is False
    assert r["details"] == {
        "compared": ["a", "b"],
        "speeds": [1, 12],
        "counterexamples": [{"v0": float(v), "a": [9], "b": [4]} for v in range(1, 11)],
        "n_counterexamples": 12,
    }


@pytest.mark.parametrize(
    "kind, a, b, maker, holds",
    [
        ("smallest_region", [4] * 3, [4] * 3, cells, False),  # a tie is not smaller
        ("largest_region", [4] * 3, [4] * 3, cells, False),  # nor larger
        ("lowest_k_min", [2] * 3, [2] * 3, None, False),  # nor a lower minimum
        ("widest_alpha", [(3, 2)] * 3, [(3, 1)] * 3, None, True),  # a tie in alpha1 is as wide
    ],
)
def test_comparisons_of_equal_values(kind, a, b, maker, holds):
    from test_claims import alpha_map, k_min_map

    maker = maker or (k_min_map if kind == "lowest_k_min" else (lambda x: alpha_map(*x)))
    r = measure(two({"a": a, "b": b}, maker), "Q0", {"kind": kind, **COMPARE})
    assert r["measured"] is holds


def test_the_knee_angle_claim_details():
    p = two({"a": [1, 9, 1], "b": [1, 4, 1]})
    e = {"kind": "smaller_beta0_larger_region", "v0": 2, "configurations": ["a", "b"]}
    assert measure(p, "Q6", e) == {
        "measured": True,
        "details": {"a": 9, "b": 4, "a has more stable cells than b at v0 = 2 m/s": True},
    }


def _forces(j=None, s=None, c=None):
    """forces(j_low=True) with the J, SLIP or constant column replaced at some samples
    (index -> value)."""
    f = forces(j_low=True)
    for col, change in (("jcurve-115", j), ("slip-115", s), ("constant-115", c)):
        for i, v in (change or {}).items():
            f[col][i] = v
    return FakeProvider({}, forces=f)


def test_force_ordering_turns_on_each_leg_and_each_sample():
    base = FORCE | {"beta0": [115]}
    key_lo = "beta0=115: jcurve below slip and constant for dl/l0 < 0.1"
    key_hi = "beta0=115: jcurve above slip and constant for 0.1 < dl/l0 <= 0.3"
    where_s = "beta0=115: dl/l0 where jcurve >= slip (below 0.1)"
    where_c = "beta0=115: dl/l0 where jcurve >= constant (below 0.1)"
    # J (0.25 at 0.05) above the constant leg there (0.2), still below SLIP (0.5)
    d = measure(_forces(c={5: 0.2}), "Q1", base)["details"]
    assert (d[key_lo], d[where_s], d[where_c]) == (False, None, pytest.approx([0.05, 0.05]))
    # J equal to SLIP at 0.05 and at 0.07 (to the bit): not below, and both samples named
    j = forces(j_low=True)["jcurve-115"]
    d = measure(_forces(s={5: j[5], 7: j[7]}), "Q1", base)["details"]
    assert (d[key_lo], d[where_s]) == (False, pytest.approx([0.05, 0.07]))
    assert d[where_c] is None
    # J equal to the constant leg at 0.05
    d = measure(_forces(c={5: j[5]}), "Q1", base)["details"]
    assert (d[key_lo], d[where_c]) == (False, pytest.approx([0.05, 0.05]))
    # above 0.1: J equal to SLIP at the top sample 0.3, or to the constant leg at 0.2,
    # or below the constant leg alone: each fails the statement
    for change in ({"s": {30: j[30]}}, {"c": {20: j[20]}}, {"c": {20: j[20] + 1.0}}):
        d = measure(_forces(**change), "Q1", base)["details"]
        assert d[key_hi] is False, change
    assert measure(_forces(), "Q1", base)["details"][key_hi] is True


def _jcurves(*scales):
    """Fig. 4 columns of J legs at beta0 115, 140, 165..., each the base J times its scale
    (the same scale below and above 0.1), SLIP and constant as the base."""
    f = forces(j_low=True)
    out = {"compression": f["compression"]}
    for b, k in zip((115, 140, 165), scales, strict=False):
        out[f"jcurve-{b}"] = [k * y for y in f["jcurve-115"]]
        out[f"constant-{b}"], out[f"slip-{b}"] = f["constant-115"], f["slip-115"]
    return FakeProvider({}, forces=out)


@pytest.mark.parametrize(
    "scales, dec, inc",
    [
        ((1.0, 1.0), True, True),  # equal curves are ordered either way
        ((1.0, 0.95, 0.9), True, False),  # three curves falling with beta0
        ((0.9, 0.95, 1.0), False, True),  # three rising
    ],
)
def test_force_ordering_of_knee_angles_with_ties_and_three_curves(scales, dec, inc):
    e = FORCE | {"beta0": [115, 140, 165][: len(scales)]}
    d = measure(_jcurves(*scales), "Q1", e)["details"]
    assert d["§3.1/§3.2 first subinterval: larger beta0, smaller force"] is dec
    assert d["§3.1 second subinterval: smaller beta0, larger force"] is dec
    assert d["§3.2 second subinterval: larger beta0, larger force"] is inc


def test_fixed_points_tied_or_out_of_order_among_three_curves():
    def rm(*ys):
        return {
            "curves": [
                curve("v0", v, [1.0], [1.0], [fp(y)])
                for v, y in zip((25, 27, 29), ys, strict=False)
            ]
        }

    e = {"kind": "returnmap_fixed_points", "returnmap": "m", "by": "v0"}
    for ys, holds in (((1.3, 1.3), False), ((1.3, 1.2, 1.1), True), ((1.3, 1.2, 1.25), False)):
        r = measure(FakeProvider({}, {"m": rm(*ys)}), "Q8", e)
        assert r["details"]["lower speed, higher fixed point"] is holds, ys


def test_fixed_point_details_of_two_curves_without_one_and_of_a_map_nowhere_defined():
    rm = {
        "curves": [
            curve("v0", 29.0, [1.0, 1.2], [None, None], [], searched_to=43.0),
            curve("v0", 31.0, [1.0, 1.2], [None, 1.0], [], searched_to=50.0),
        ]
    }
    e = {"kind": "returnmap_fixed_points", "returnmap": "m", "by": "v0"}
    d = measure(FakeProvider({}, {"m": rm}), "Q8", e)["details"]
    assert d["curves without a fixed point"] == "v0 = 29, 31"
    assert d["searched for one up to y [m]"] == {"v0=29": 43.0, "v0=31": 50.0}
    assert d["v0=29 defined on y"] is None and d["v0=31 defined on y"] == [1.2, 1.2]
    one = {"curves": [curve("v0", 29.0, [1.0], [1.0], [fp(1.0)], max_compression=0.35)]}
    d = measure(FakeProvider({}, {"m": one}), "Q8", e)["details"]
    assert d["max_compression"] == 0.35


# ------------------------------------------------------------ the registry's own checks
CONFIG = {
    "configurations": {"a": {}, "b": {}},
    "returnmaps": {"m": {"_x": 1, "k_tilde": 40}, "n": {}},
    "figures": {"fig4_beta0": [115]},
}


#: the protocol of the test providers' stable cells (any: FakeProvider answers with it)
PROTOCOL = {"max_steps": 50, "y0": 1.0}


def entry(kind, **fields):
    from paper_checks.claims import KINDS

    base = {"claim": "c", "where": "§0", "kind": kind, "rounding": 0, "reason": "r"}
    if kind in KINDS and "protocol" in KINDS[kind].required:
        base["protocol"] = PROTOCOL
    if kind in KINDS and "spec" in KINDS[kind].required:
        base["spec"] = {"model": "jcurve", "beta0": [115], "k_tilde": 40}
    return base | {"published": True} | fields


@pytest.mark.parametrize(
    "e, message",
    [
        (
            entry("smallest_region", speeds=[5, 2], configurations=["a", "b"]),
            "claims registry Q2.speeds: expected [lowest, highest] speed [m/s], got [5, 2]",
        ),
        (
            entry("smallest_region", speeds=["a", "b"], configurations=["a", "b"]),
            "claims registry Q2.speeds: expected [lowest, highest] speed [m/s], got ['a', 'b']",
        ),
        (
            entry("smallest_region", speeds=[1, 2], configurations=["a"]),
            "claims registry Q2.configurations: expected two or more configuration names, "
            "got ['a']",
        ),
        (
            entry("smallest_region", speeds=[1, 2], configurations=[]),
            "claims registry Q2.configurations: expected two or more configuration names, got []",
        ),
        (
            entry("smallest_region", speeds=[1, 2], configurations=[1, 2]),
            "claims registry Q2.configurations: expected two or more configuration names, "
            "got [1, 2]",
        ),
        (
            entry("smallest_region", speeds=[1, 2], configurations=["a", "zz", "yy"]),
            "claims registry Q2: configuration 'zz' does not exist; configured: a, b (a study "
            "of your own keeps what the claims read and adds its configurations beside it, or "
            "checks no claims: config claims_registry: null)",
        ),
        (
            entry("no_such_kind"),
            "claims registry Q2.kind: 'no_such_kind' is not one of speed_range, highest_speed",
        ),
        (
            entry("smallest_region", speeds=[1, 2], configurations=["a", "b"], x=1, y=2),
            "claims registry Q2: unknown key(s) 'x', 'y' for kind smallest_region; allowed: "
            "claim, configurations, kind, protocol, published, reason, rounding, speeds, units, "
            "where",
        ),
        (
            {
                k: v
                for k, v in entry(
                    "smallest_region", speeds=[1, 2], configurations=["a", "b"]
                ).items()
                if k != "protocol"
            },
            "claims registry Q2: kind smallest_region needs key 'protocol'",
        ),
        (
            entry(
                "smallest_region",
                speeds=[1, 2],
                configurations=["a", "b"],
                protocol={"max_steps": 50.5, "y0": 1.0},
            ),
            "claims registry Q2.protocol: expected max_steps (a whole number >= 1) and y0 [m] > "
            "0, as the config's, got {'max_steps': 50.5, 'y0': 1.0}",
        ),
        (
            entry(
                "smallest_region", speeds=[1, 2], configurations=["a", "b"], protocol={"y0": 1.0}
            ),
            "claims registry Q2.protocol: expected max_steps",
        ),
        (
            entry("returnmap_fixed_points", returnmap="m", by="v0", explorations=["n", "zz"]),
            "claims registry Q2: return map 'zz' is not configured (m, n) (a study of your "
            "own keeps what the claims read and adds its configurations beside it, or checks "
            "no claims: config claims_registry: null)",
        ),
        ("not a mapping", "claims registry Q2: expected a mapping"),
        (
            entry("smallest_region", speeds=[1, 2], configurations=["a", "b"], claim="{claim}"),
            "claims registry Q2.claim: bad placeholder ('claim')",  # a text never names itself
        ),
        (
            entry("returnmap_fixed_points", returnmap="m", by="v0", claim="{map.nokey}"),
            "claims registry Q2.claim: bad placeholder (the entry's return map has no key 'nokey')",
        ),
        (
            entry("returnmap_fixed_points", returnmap="m", by="v0", claim="{map._x}"),
            "claims registry Q2.claim: bad placeholder (the entry's return map has no key '_x')",
        ),
    ],
)
def test_a_malformed_registry_entry_is_named_in_one_message(e, message):
    from paper_checks.claims import RegistryError, check_registry

    with pytest.raises(RegistryError) as ex:
        check_registry({"Q2": e}, CONFIG)
    assert str(ex.value).startswith(message), str(ex.value)


def test_a_speed_interval_of_one_speed_is_a_pair_and_one_with_no_sweep_speed_is_not_evaluated():
    from paper_checks.claims import check_registry

    e = entry("smallest_region", speeds=[3, 3], configurations=["a", "b"])
    check_registry({"Q2": e}, CONFIG)  # [3, 3]: the speed 3 m/s alone
    r = measure(two({"a": [1] * 3, "b": [2] * 3}), "Q2", e | {"speeds": [7, 9]})
    assert r["not_evaluated"] == (
        "a has no sweep at 7–9 m/s, of the whole speeds 7–9 m/s the claim is over"
    )


def test_a_claim_over_speeds_is_judged_at_every_whole_speed_of_them_or_not_at_all():
    """Q2-Q5 hold "at every whole speed" of their interval (the paper swept whole m/s): a
    study that sweeps only some of them has the claim not evaluated, naming the speeds it
    lacks, rather than judged on those it has (a sweep of 5, 7, 9 m/s was a verdict on
    Q2's 5-10 m/s)."""
    p = FakeProvider(
        {
            "a": {v: cells(1) for v in (5.0, 7.0, 9.0, 10.0)},
            "b": {v: cells(2) for v in (5.0, 6.0, 7.0, 8.0, 9.0, 10.0)},
        }
    )
    e = {"kind": "smallest_region", "speeds": [5, 10], "configurations": ["a", "b"]}
    r = measure(p, "Q2", e)
    assert r["not_evaluated"] == (
        "a has no sweep at 6, 8 m/s, of the whole speeds 5–10 m/s the claim is over"
    )
    p.maps["a"] |= {6.0: cells(1), 8.0: cells(1)}
    assert measure(p, "Q2", e)["measured"] is True
    assert measure(p, "Q2", e | {"speeds": [5.5, 5.9]})["not_evaluated"] == (
        "no whole speed in [5.5, 5.9] m/s"
    )


def test_an_empty_registry_or_one_not_a_mapping_is_refused():
    from paper_checks.claims import RegistryError, check_registry

    for reg in ({}, [], None):
        with pytest.raises(RegistryError) as ex:
            check_registry(reg, CONFIG)
        assert str(ex.value) == "claims registry: expected a mapping of claim ids"


def test_claim_texts_write_numbers_with_g_and_a_return_maps_keys():
    from paper_checks.claims import claim_text

    e = entry("returnmap_fixed_points", returnmap="m", by="v0")
    e["claim"] = "at {map.k_tilde}: {by} and {rounding}; the speeds {speeds}"
    e["speeds"], e["rounding"] = [5.0, 40.5], 2.0
    assert claim_text(e, CONFIG) == "at 40: v0 and 2; the speeds 5–40.5"


def test_speed_claims_are_read_on_whole_speeds_alone():
    # stable at 1, 1.5 and 2.5 m/s: the whole speeds are 1 and 2, stable at 1
    p = FakeProvider({"a": {1.0: cells(3), 1.5: cells(3), 2.0: cells(0), 2.5: cells(3)}})
    r = measure(p, "C4", {"kind": "highest_speed", "published": {"a": 1.0}})
    assert r == {
        "measured": {"a": 1.0},
        "details": {"a": {"top_of_sweep": False, "speeds_swept": [1.0, 2.0]}},
    }
    r = measure(
        FakeProvider({"a": {1.5: cells(3)}}),
        "C5",
        {"kind": "lowest_speed", "published": {"a": 1.0}},
    )
    assert r["not_evaluated"] == "a: no whole speed swept (the paper's speeds are whole m/s)"


def test_the_details_name_the_skipped_speeds_where_an_end_may_lie():
    # swept 1, 2, 4, 6 m/s (3 and 5 skipped); stable at 2 and 4
    p = stable_at({2.0, 4.0}, [1.0, 2.0, 4.0, 6.0])
    hi = measure(p, "C4", {"kind": "highest_speed", "published": {"a": 1.0}})["details"]["a"]
    lo = measure(p, "C5", {"kind": "lowest_speed", "published": {"a": 1.0}})["details"]["a"]
    assert hi == {"top_of_sweep": False, "speeds_swept": [1.0, 6.0], "unswept_above": [5.0]}
    assert lo == {"bottom_of_sweep": False, "speeds_swept": [1.0, 6.0]}  # 3 is above 2
    r = speed_range(p, paper_sweep=[1, 6])["details"]["a"]
    assert r["unswept_above"] == [5.0] and "unswept_below" not in r
    # nothing stable: every skipped speed is open, the paper's sweep's ones included
    p = FakeProvider({"a": {v: cells(0) for v in (2.0, 4.0)}})
    r = speed_range(p, paper_sweep=[1, 6])
    assert r["measured"] == {"a": None}
    assert (
        r["details"]["a"]["unswept_below"]
        == r["details"]["a"]["unswept_above"]
        == [
            1.0,
            3.0,
            5.0,
            6.0,
        ]
    )


def test_a_value_the_sweep_leaves_open_is_judged_only_if_every_open_value_agrees():
    from paper_checks.verdicts import censored

    # stable up to 3 m/s as swept, 4 and 5 skipped, 6 unstable: 3, 4 or 5
    det = {"top_of_sweep": False, "speeds_swept": [1.0, 6.0], "unswept_above": [4.0, 5.0]}
    assert censored(3.0, 4.0, det, 0, 0, "m/s") == (
        "not swept: 4–5 m/s, where the highest stable speed may lie (3 m/s as swept); the "
        "published 4 m/s is reproduced by some of them and not by others"
    )
    assert censored(3.0, 6.0, det, 0, 0, "m/s") is None  # 6 is swept: not reproduced
    assert censored(3.0, 2.0, det, 0, 0, "m/s") is None  # every open value is above 2
    # a tolerance of 1 m/s: 3 and 4 are within it of 4, 5 is reproduced: still open
    assert censored(3.0, 5.0, det, 0, 1, "m/s") is not None
    assert censored(3.0, 8.0, det, 0, 1, "m/s") is None
    # a range: its low end 2 or 1, its high end 4 or 5
    det = {"unswept_below": [1.0], "unswept_above": [5.0]}
    assert censored([2.0, 4.0], [1.0, 4.0], det, 0, 0, "m/s") == (
        "not swept: 1, 5 m/s, where the range's ends may lie (2–4 m/s as swept); the "
        "published 1–4 m/s is reproduced by some of them and not by others"
    )
    assert censored([2.0, 4.0], [3.0, 4.0], det, 0, 0, "m/s") is None  # never 3
    # no range as swept, 1 and 5 skipped: none, 1-1, 1-5 or 5-5
    det = {"unswept_below": [1.0, 5.0], "unswept_above": [1.0, 5.0]}
    assert censored(None, [1.0, 5.0], det, 0, 0, "m/s") is not None
    assert censored(None, None, det, 0, 0, "m/s").startswith(
        "not swept: 1, 5 m/s, where the range may lie (none is stable as swept); the "
        "published none is"
    )
    assert censored(None, [2.0, 5.0], det, 0, 0, "m/s") is None  # 2 is swept
    # nothing stable where swept (3-6 m/s)
    det = {"speeds_swept": [3.0, 6.0]}
    assert censored(None, 2.0, det, 0, 0, "m/s") == (
        "no stable speed at 3–6 m/s, and the published 2 m/s lies outside the sweep (censored)"
    )
    assert censored(None, 4.0, det, 0, 0, "m/s") is None  # 4 is swept: not reproduced
    det["unswept_above"] = [5.0]
    assert censored(None, 5.0, det, 0, 0, "m/s") == (
        "not swept: 5 m/s, where the highest stable speed may lie (none is stable as "
        "swept); the published 5 m/s is reproduced by some of them and not by others"
    )
    assert censored(None, None, det, 0, 0, "m/s") is not None  # or 5 is stable


def test_skipped_speeds_are_named_as_runs_the_first_six_of_them():
    from paper_checks.claims import spans

    assert spans([5.0, 8.0, 9.0, 10.0], " m/s") == "5, 8–10 m/s"
    odd = [float(v) for v in range(1, 16, 2)]
    assert spans(odd, " m/s") == "1, 3, 5, 7, 9, 11 m/s, … (8 in all)"


def test_a_claim_on_stable_cells_is_not_evaluated_under_another_protocol():
    # 3 stable cells at 3 m/s; the registry's protocol is the paper's, 50 steps from 1 m
    e = {"kind": "stable_cells", "v0": 3, "published": {"a": 3}, "protocol": PROTOCOL}
    assert measure(FakeProvider({"a": {3.0: cells(3)}}), "C8", e)["measured"] == {"a": 3}
    for other, text in (
        ({"max_steps": 20, "y0": 1.0}, "20 steps survived from a 1 m apex"),
        ({"max_steps": 50, "y0": 1.2}, "50 steps survived from a 1.2 m apex"),
    ):
        p = FakeProvider({"a": {3.0: cells(3)}}, protocol=other)
        assert measure(p, "C8", e)["not_evaluated"] == (
            f"a: a stable cell here is {text}, not the 50 steps survived from a 1 m apex "
            "its published value was counted with"
        )
    # a comparison of configurations names the first one counted otherwise
    q = {
        "kind": "smallest_region",
        "speeds": [3, 3],
        "configurations": ["a", "b"],
        "published": True,
    }
    p = FakeProvider(
        {"a": {3.0: cells(1)}, "b": {3.0: cells(2)}}, protocol={"max_steps": 9, "y0": 1.0}
    )
    assert measure(p, "Q2", q | {"protocol": PROTOCOL})["not_evaluated"].startswith(
        "a: a stable cell here is 9 steps"
    )
    assert measure(p, "Q2", q)["measured"] is True  # an entry without a protocol: any


def test_a_return_map_claim_is_judged_only_on_the_map_of_the_papers_figure():
    # a map of two curves, alpha0 44 and 46, at k~ = 40 (Fig. 8's dimension is alpha0)
    p = fig8(
        (44.0, [1.0, 1.1, 1.2], [1.5, 1.4, 1.3], [fp(1.3)], {}),
        (46.0, [1.05, 1.15, 1.25], [1.35, 1.25, 1.15], [fp(1.2)], {}),
    )
    p._rm["m"]["spec"] = {"model": "jcurve", "beta0": [115], "k_tilde": 40, "alpha0": [44, 46]}
    paper = {"model": "jcurve", "beta0": [115], "k_tilde": 40.0}

    def why(**spec):
        return measure(p, "Q9", Q9 | {"published": True, "spec": paper | spec}).get("not_evaluated")

    head = "m is computed at other coordinates than the paper's figure: "
    assert why(alpha0=[44, 46, 48]) == head + "alpha0 44/46, without the paper's 48"
    assert why(v0=[29]) == head + "no v0 (the paper's 29)"
    assert (
        why(k_tilde=30, model="slip")
        == head + "model jcurve (the paper's slip); k_tilde 40 (the paper's 30)"
    )
    assert why(beta0=[115, 140]) == head + "beta0 115 (the paper's 115/140)"  # not its dimension
    assert why() is None and why(alpha0=[46]) is None  # more curves than the paper names
    assert measure(p, "Q9", Q9 | {"published": True, "spec": paper})["measured"] is True


def test_the_skipped_speeds_next_to_the_ends_of_the_sweep_are_open_too():
    """The speeds a sweep skips next to its first and last speed are open like any other:
    a range or a lowest stable speed may end at 2 m/s when 2 is skipped after 1, a highest
    or a range at 5 when 5 is skipped before 6; with nothing stable, every skipped speed."""

    # swept 1, 3-6 (2 skipped), stable at 3-5: the range and the lowest may start at 2
    p = stable_at({3.0, 4.0, 5.0}, [1.0, 3.0, 4.0, 5.0, 6.0])
    assert speed_range(p)["details"]["a"] == {
        "k_index": 5,
        "k_tilde": 50.0,
        "contiguous": True,
        "speeds_swept": [1.0, 6.0],
        "unswept_below": [2.0],
    }
    lo = measure(p, "C5", {"kind": "lowest_speed", "published": {"a": 3.0}})
    assert lo["details"]["a"] == {
        "bottom_of_sweep": False,
        "speeds_swept": [1.0, 6.0],
        "unswept_below": [2.0],
    }
    # swept 1-4, 6 (5 skipped), stable at 2-4: the range and the highest may end at 5
    p = stable_at({2.0, 3.0, 4.0}, [1.0, 2.0, 3.0, 4.0, 6.0])
    assert speed_range(p)["details"]["a"]["unswept_above"] == [5.0]
    hi = measure(p, "C4", {"kind": "highest_speed", "published": {"a": 4.0}})
    assert hi["details"]["a"]["unswept_above"] == [5.0]
    # swept 1-4, 6 (5 skipped), stable at 6 alone: the lowest may be 5
    p = stable_at({6.0}, [1.0, 2.0, 3.0, 4.0, 6.0])
    lo = measure(p, "C5", {"kind": "lowest_speed", "published": {"a": 6.0}})
    assert lo["measured"] == {"a": 6.0} and lo["details"]["a"]["unswept_below"] == [5.0]
    # swept 1, 3, 6, nothing stable: the highest or the lowest may be any of 2, 4, 5
    p = stable_at(set(), [1.0, 3.0, 6.0])
    for cid, kind, key in (
        ("C4", "highest_speed", "unswept_above"),
        ("C5", "lowest_speed", "unswept_below"),
    ):
        r = measure(p, cid, {"kind": kind, "published": {"a": 2.0}})
        assert r == {
            "measured": {"a": None},
            "details": {"a": {"speeds_swept": [1.0, 6.0], key: [2.0, 4.0, 5.0]}},
        }


def test_a_claim_counted_in_grid_cells_is_measured_on_its_own_grid_alone():
    """C6-C10 carry the grid their published value was read on: the fake's own 6 x 6 grid
    is measured, any other grid is not evaluated naming both, and grid-free units (the
    readings study's) are measured on any grid."""
    p = FakeProvider({"a": {3.0: cells(3)}})
    e = {"kind": "stable_cells", "v0": 3, "published": {"a": 3}, "protocol": PROTOCOL}
    assert measure(p, "C8", e | {"grid": GRID})["measured"] == {"a": 3}
    for other, text in (
        ({"n_k": 64}, "64 k~ rows 0–50 x 6 alpha0 columns 30–35 deg"),
        ({"alpha_max": 90}, "6 k~ rows 0–50 x 6 alpha0 columns 30–90 deg"),
    ):
        r = measure(p, "C8", e | {"grid": GRID | other})
        assert r["not_evaluated"] == (
            "counted on this run's grid (6 k~ rows 0–50 x 6 alpha0 columns 30–35 deg), not "
            f"on the one its published value was read on ({text})"
        )
        assert measure(p, "C8", e | {"grid": GRID | other}, grid_free=True)["measured"] == {"a": 3}


def test_each_configuration_a_claim_reads_is_counted_under_the_papers_protocol():
    """The protocol is asked of each configuration a claim reads, by name: one of two
    counted to 9 steps has the comparison not evaluated, naming it."""
    q = {"kind": "smallest_region", "speeds": [3, 3], "configurations": ["a", "b"]}
    q |= {"published": True, "protocol": PROTOCOL}
    maps = {"a": {3.0: cells(1)}, "b": {3.0: cells(2)}}
    nine = {"max_steps": 9, "y0": 1.0}
    assert measure(FakeProvider(maps), "Q2", q)["measured"] is True
    assert measure(FakeProvider(maps, protocols={"b": nine}), "Q2", q)["not_evaluated"] == (
        "b: a stable cell here is 9 steps survived from a 1 m apex, not the 50 steps "
        "survived from a 1 m apex its published value was counted with"
    )


def test_a_map_along_speeds_holds_the_papers_speeds_and_may_hold_more():
    """Fig. 7b's curves are along v0 (the claim's ``by``): a map at 25-31 m/s holds the
    paper's 29 and 31 and is judged; one at 29 m/s alone lacks 31; alpha0 is then a
    coordinate like any other, compared whole."""
    curves = [
        curve("v0", v, [1.0, 1.1, 1.2], [1.2, 1.1, 1.0], [fp(1.1 + d)])
        for v, d in ((25.0, 0.03), (27.0, 0.02), (29.0, 0.01), (31.0, 0.0))
    ]
    spec = {"model": "jcurve", "beta0": [115], "k_tilde": 23.8, "alpha0": [47]}
    e = entry("returnmap_fixed_points", returnmap="m", by="v0", published=True)
    e["spec"] = spec | {"v0": [29, 31]}

    def why(v0, alpha0=(47,)):
        rm = {"curves": [c for c in curves if c["v0"] in v0]}
        rm["spec"] = spec | {"v0": list(v0), "alpha0": list(alpha0)}
        return measure(FakeProvider({}, returnmaps={"m": rm}), "Q8", e).get("not_evaluated")

    head = "m is computed at other coordinates than the paper's figure: "
    assert why([25.0, 27.0, 29.0, 31.0]) is None
    assert why([29.0]) == head + "v0 29, without the paper's 31"
    assert why([29.0, 31.0], alpha0=(47, 49)) == head + "alpha0 47/49 (the paper's 47)"


def test_spans_of_exactly_the_most_runs_are_all_named():
    from paper_checks.claims import spans

    six = [1.0, 3.0, 5.0, 7.0, 9.0, 11.0]
    assert spans(six, " m/s") == "1, 3, 5, 7, 9, 11 m/s"
    assert spans(six, " m/s", most=5) == "1, 3, 5, 7, 9 m/s, … (6 in all)"
    assert spans([1.0, 2.0, 4.0]) == "1–2, 4"  # no units: nothing after the numbers


def test_the_coordinates_a_published_value_was_read_at_are_checked_as_values():
    """A registry's protocol, grid and spec are the coordinates of its published values:
    each is refused unless it is one the config could hold (max_steps a whole number >= 1,
    y0 > 0; a grid springlegs accepts; a return map's model and numbers)."""
    from paper_checks.claims import RegistryError, check_registry

    def refused(key, value, **fields):
        e = entry("stable_cells", v0=3, published={"a": 1}, grid=GRID, **fields) | {key: value}
        try:
            check_registry({"C8": e}, CONFIG)
        except RegistryError as ex:
            return str(ex).startswith(f"claims registry C8.{key}: expected ")
        return False

    assert not refused("protocol", {"max_steps": 1, "y0": 0.5})
    assert refused("protocol", {"max_steps": 0, "y0": 1.0})
    assert refused("protocol", {"max_steps": 50, "y0": 0.0})
    assert refused("protocol", {"max_steps": True, "y0": 1.0})
    assert not refused("grid", GRID)
    assert refused("grid", GRID | {"n_k": "64"})
    assert refused("grid", GRID | {"k_min": 60})  # above k_max: springlegs refuses it
    assert refused("grid", {k: v for k, v in GRID.items() if k != "n_k"})

    def spec_refused(spec):
        e = entry("returnmap_alpha0_order", returnmap="m", published=True) | {"spec": spec}
        try:
            check_registry({"Q9": e}, CONFIG)
        except RegistryError as ex:
            return str(ex).startswith("claims registry Q9.spec: expected ")
        return False

    ok = {"model": "jcurve", "beta0": [115], "k_tilde": 40}
    assert not spec_refused(ok)
    assert spec_refused({"beta0": [115]})  # no model
    assert spec_refused(ok | {"model": 1})
    assert spec_refused(ok | {"beta0": []})
    assert spec_refused(ok | {"beta0": [115, "x"]})
    assert spec_refused(["jcurve"])

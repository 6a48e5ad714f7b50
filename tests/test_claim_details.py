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
from test_claims import K_TILDE, FakeProvider, cells, forces

from paper_checks.claims import _y_next_at, difference, measure
from springlegs import metrics

SPEEDS = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def stable_at(speeds):
    """name 'a': the stiffest k row has 3 stable cells at each speed of ``speeds``."""
    return FakeProvider({"a": {v: cells(3 if v in speeds else 0) for v in SPEEDS}})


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
        ("highest_speed", set(), None, {}),
        ("lowest_speed", set(), None, {}),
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

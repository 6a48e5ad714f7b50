"""paper_checks.verdicts on records built by hand: the whole record of each verdict, every
text of a censored or open value, and every finding, compared exactly, so that a changed
rule, key or word fails (the mutation score of docs/mutation.md)."""

import pytest
from test_claims import FakeProvider, cells, entry, noise_reading, reading_file

from paper_checks import report
from paper_checks.verdicts import _beyond_sweep, bound_of, censored, evaluate, finding, verdict

SPEEDS = [float(v) for v in range(1, 7)]


def test_a_claim_not_evaluated_is_a_whole_record_and_the_next_claims_are_still_judged():
    # X1 at a speed the fake does not sweep; X2 after it is judged all the same
    reg = {
        "X1": entry("stable_cells", {"v0": 9, "units": "cells"}, 3),
        "X2": entry("stable_cells", {"v0": 3, "units": "cells"}, 3),
    }
    checks = evaluate(reg, FakeProvider({"a": {3.0: cells(3)}}), [])
    assert checks["X1"] == {
        "claim": "a stable_cells claim",
        "where": "§0",
        "kind": "stable_cells",
        "published": {"a": 3},
        "measured": None,
        "units": "cells",
        "rounding": 0,
        "reason": "test",
        "details": {},
        "tolerance": None,
        "verdict": "not evaluated",
        "why": "a has no sweep at v0 = 9 m/s",
    }
    assert checks["X2"]["verdict"] == "reproduced"
    del reg["X1"]["units"]
    assert evaluate(reg, FakeProvider({"a": {3.0: cells(3)}}), [])["X1"]["units"] == ""


def test_the_verdict_of_a_claim_is_its_worst_configurations():
    """Per configuration: a within the tolerance a noise reading gives it (a rounding of its
    own, per configuration), b not reproduced: the claim is not reproduced, not "within
    tolerance" (the first in the alphabet). A noise or explain reading that lacks a
    configuration or the claim measures nothing there."""
    e = entry("stable_cells", {"v0": 3, "units": "cells"}, 3)
    e["published"] = {"a": 3, "b": 3}
    e["rounding"] = {"a": 1, "b": 0}
    p = FakeProvider({"a": {3.0: cells(5)}, "b": {3.0: cells(5)}})
    noise = noise_reading("X", {"a": 6})  # a moves by 1 under noise; b is not in it
    other = reading_file("noise", "n2", "Y", {"a": 0})  # another claim's reading
    explain = reading_file("explain", "wide", "X", {"b": 3})  # explains b, knows nothing of a
    c = evaluate({"X": e}, p, [noise, other, explain])["X"]
    assert c["tolerance"] == {"a": 2.0, "b": 0.0}
    assert c["noise_sensitivity"] == {"a": 1.0, "b": 0.0}
    assert c["verdict_per_configuration"] == {
        "a": "reproduced within tolerance",
        "b": "not reproduced",
    }
    assert c["verdict"] == "not reproduced"
    assert c["readings"] == {"wide": {"knobs": {}, "measured": {"b": 3}}}
    assert c["noise_readings"] == ["max_compression=0.300001", "n2"]
    assert c["finding"] == "b: off by 2 of 36 cells (5.56%); explained by reading `wide`"
    c = evaluate({"X": e}, p, [reading_file("explain", "none", "Y", {"a": 1})])["X"]
    assert c["readings"] == {"none": {"knobs": {}, "measured": {}}}


def test_two_configurations_left_open_are_named_each():
    e = entry("highest_speed", {"units": "m/s"}, 6.0)
    e["published"] = {"a": 6.0, "b": 6.0}
    p = FakeProvider({n: {v: cells(3) for v in SPEEDS} for n in ("a", "b")})
    c = evaluate({"X": e}, p, [])["X"]
    one = (
        "stable at the sweep's top, 6 m/s: the highest stable speed is at least that, and "
        "the published 6 m/s holds only if the leg is unstable above it, which the sweep "
        "does not reach (censored)"
    )
    assert c["censored"] == {"a": one, "b": one}
    assert c["why"] == f"a: {one}; b: {one}"
    assert c["verdict"] == "not evaluated"


TOP = {"top_of_sweep": True, "speeds_swept": [1.0, 6.0]}
BOTTOM = {"bottom_of_sweep": True, "speeds_swept": [3.0, 6.0]}


AT_LEAST = "the highest stable speed is at least that, and the published "
AT_MOST = "the lowest stable speed is at most that, and the published "
ABOVE = "holds only if the leg is unstable above it, which the sweep does not reach"
BELOW = "holds only if the leg is unstable below it, which the sweep does not reach"


@pytest.mark.parametrize(
    "measured, published, det, tol, text",
    [
        (6.0, 9.0, TOP, 0, AT_LEAST + "9 m/s lies beyond the sweep"),
        (6.0, 6.0, TOP, 0, AT_LEAST + "6 m/s " + ABOVE),
        (6.0, 6.5, TOP, 0.5, AT_LEAST + "6.5 m/s " + ABOVE),
        (6.0, 7.0, TOP, 0.5, AT_LEAST + "7 m/s lies beyond the sweep"),
        (3.0, 1.0, BOTTOM, 0, AT_MOST + "1 m/s lies below the sweep"),
        (3.0, 3.0, BOTTOM, 0, AT_MOST + "3 m/s " + BELOW),
    ],
)
def test_the_text_of_a_value_at_an_edge_of_the_sweep(measured, published, det, tol, text):
    edge = "top" if det.get("top_of_sweep") else "bottom"
    why = censored(measured, published, det, 0, tol, "m/s")
    assert why == f"stable at the sweep's {edge}, {measured:g} m/s: {text} (censored)"


@pytest.mark.parametrize(
    "measured, published, det, tol",
    [
        (6.0, 4.0, TOP, 0),  # at least 6: decided against 4
        (6.0, 5.0, TOP, 0.5),  # at least 6, 1 from 5: beyond the tolerance, decided
        (6.0, 5.5, TOP, 0.5),  # 6 is within 0.5 of 5.5, 7 is not: open
        (3.0, 4.0, BOTTOM, 0),  # at most 3: decided against 4
        (3.0, 3.5, BOTTOM, 0.5),  # 3 within the tolerance, 1 and 2 not: open
        (1.0, 1.0, {"bottom_of_sweep": True, "speeds_swept": [1.0, 6.0]}, 0),  # nothing below
    ],
)
def test_a_value_at_an_edge_is_judged_only_where_every_speed_beyond_agrees(
    measured, published, det, tol
):
    why = censored(measured, published, det, 0, tol, "m/s")
    near = {verdict(measured, published, 0, tol)}
    if det.get("top_of_sweep"):
        far = [measured + k for k in range(1, 5)]
    else:
        far = [float(v) for v in range(1, int(measured))]
    agree = len(near | {verdict(v, published, 0, tol) for v in far}) == 1
    assert (why is None) == agree, why


@pytest.mark.parametrize(
    "measured, det, bound",
    [
        (6.0, TOP, "at least"),
        (3.0, BOTTOM, "at most"),
        (1.0, {"bottom_of_sweep": True, "speeds_swept": [1.0, 6.0]}, None),  # nothing below
        (2.0, {"bottom_of_sweep": True, "speeds_swept": [2.0, 6.0]}, "at most"),
        (5.0, {"top_of_sweep": False, "speeds_swept": [1.0, 6.0]}, None),
        (None, {"speeds_swept": [1.0, 6.0]}, None),
        ([3.0, 6.0], TOP, None),  # a range: its ends are open, not bounded (``unswept_*``)
    ],
)
def test_a_value_at_an_edge_is_a_bound_exactly_where_speeds_beyond_it_are_possible(
    measured, det, bound
):
    assert bound_of(measured, det) == bound
    if isinstance(measured, float):
        assert (bound is not None) == bool(_beyond_sweep(measured, None, 0, det))


def test_a_bounded_value_is_written_as_a_bound_wherever_the_report_shows_it():
    """Stable at every speed of a 1-6 m/s sweep: the highest stable speed is at least 6, and
    decided against a published 4 m/s; an explain reading stable to its top as well. The
    claims table, the measured line and the other readings write "≥ 6", not "6"."""
    e = entry("highest_speed", {"units": "m/s"}, 4.0)
    p = FakeProvider({"a": {v: cells(3) for v in SPEEDS}})
    wide = reading_file("explain", "wide", "X", {"a": 6.0})
    wide["readings"][0]["claims"]["X"]["a"]["bound"] = "at least"
    narrow = reading_file("explain", "narrow", "X", {"a": 5.0})
    edge = reading_file("explain", "edge", "X", {"a": 4.0})  # its sweep's top is 4 m/s
    edge["readings"][0]["claims"]["X"]["a"]["bound"] = "at least"
    c = evaluate({"X": e}, p, [wide, narrow, edge])["X"]
    assert c["verdict"] == "not reproduced" and "censored" not in c
    assert c["bounds"] == {"a": "at least"}
    assert c["readings"] == {
        "wide": {"knobs": {}, "measured": {"a": 6.0}, "bounds": {"a": "at least"}},
        "narrow": {"knobs": {}, "measured": {"a": 5.0}},
        "edge": {"knobs": {}, "measured": {"a": 4.0}, "bounds": {"a": "at least"}},
    }
    # at least 4 is as close as can be, but does not reproduce 4: it is no explanation
    assert c["finding"] == (
        "a: off by at least 2 m/s; no reading tried reproduces it (closest: `edge`, ≥ 4)"
    )
    edge["readings"][0]["claims"]["X"]["a"].pop("bound")  # its sweep goes on, unstable
    c = evaluate({"X": e}, p, [wide, narrow, edge])["X"]
    assert c["finding"] == "a: off by at least 2 m/s; explained by reading `edge`"
    c = evaluate({"X": e}, p, [wide, narrow])["X"]
    assert report._claim_row("X", c).split(" | ")[3] == "a: ≥ 6"
    lines = report._section("X", c)
    assert "- Measured, a: ≥ 6 (top_of_sweep yes, speeds_swept 1, 6)" in lines
    assert "  - `wide` (): a: ≥ 6" in lines
    assert "  - `narrow` (): a: 5" in lines
    # one speed fewer at the top: a value, not a bound
    p = FakeProvider({"a": {**{v: cells(3) for v in SPEEDS[:-1]}, 6.0: cells(0)}})
    c = evaluate({"X": e}, p, [])["X"]
    assert "bounds" not in c and report._claim_row("X", c).split(" | ")[3] == "a: 5"


def test_no_stable_speed_is_censored_only_against_a_published_speed_outside_the_sweep():
    det = {"speeds_swept": [3.0, 6.0]}
    for published, tol, outside in ((2.0, 0, True), (2.5, 0.5, False), (3.0, 0, False)):
        why = censored(None, published, det, 0, tol, "m/s")
        assert (why is not None) == outside, (published, tol)
    for published, tol, outside in ((7.0, 0, True), (6.5, 0.5, False), (6.0, 0, False)):
        why = censored(None, published, det, 0, tol, "m/s")
        assert (why is not None) == outside, (published, tol)
    assert censored(None, 2.0, det, 0, 0, "") == (
        "no stable speed at 3–6, and the published 2 lies outside the sweep (censored)"
    )


def test_an_open_range_lists_every_pair_of_ends_the_skipped_speeds_allow():
    # nothing stable as swept; 4 skipped: none, or 4-4 (a range of one speed)
    det = {"unswept_below": [4.0], "unswept_above": [4.0]}
    assert censored(None, [4.0, 4.0], det, 0, 0, "m/s") == (
        "not swept: 4 m/s, where the range may lie (none is stable as swept); the published "
        "4–4 m/s is reproduced by some of them and not by others"
    )
    # stable 2-4 as swept, 1 skipped below: the low end is 2 or 1, the high end 4
    det = {"unswept_below": [1.0]}
    assert censored([2.0, 4.0], [1.0, 4.0], det, 0, 0, "m/s") is not None
    assert censored([2.0, 4.0], [2.0, 5.0], det, 0, 0, "m/s") is None  # 5 is never an end
    assert censored([2.0, 4.0], [2.0, 4.0], det, 0, 0, "m/s") is not None  # or 1-4
    # a highest stable speed at the top and a published "none": no speed reproduces none
    assert censored(6.0, None, TOP, 0, 0, "m/s") is None


def test_the_verdict_at_the_rounding_and_the_tolerance():
    assert verdict(3.0, 3.0, 0, 0) == "reproduced"
    assert verdict(3.5, 3.0, 0.5, 0.5) == "reproduced"
    assert verdict(4.0, 3.0, 0.5, 1.0) == "reproduced within tolerance"
    assert verdict(4.5, 3.0, 0.5, 1.0) == "not reproduced"


def quantitative(measured, published, units, details, rounding=0):
    return {
        "kind": "stable_cells",
        "verdict": "not reproduced",
        "verdict_per_configuration": {"a": "not reproduced"},
        "measured": {"a": measured},
        "published": {"a": published},
        "units": units,
        "rounding": rounding,
        "details": {"a": details},
    }


@pytest.mark.parametrize(
    "measured, published, units, details, text",
    [
        (12, 10, "cells", {"grid_cells": 4096}, "off by 2 of 4096 cells (0.05%)"),
        ([3.0, 2.0], [1.0, 2.0], "deg", {"d_alpha": 1.0}, "off by 2.00 deg (2 grid columns)"),
        ([2.0, 2.0], [1.0, 2.0], "deg", {"d_alpha": 1.0}, "off by 1.00 deg (1 grid column)"),
        ([2.0, 2.0], [1.0, 2.0], "deg", {"d_alpha": 0.5}, "off by 1.00 deg (2 grid columns)"),
        (18.25, 17.46, "1", {}, "off by 0.79"),
        (80.0, 76.0, "m/s", {}, "off by 4 m/s"),
        (None, 5.0, "m/s", {}, "measured none, published 5"),
        (5.0, None, "m/s", {}, "measured 5, published none"),
    ],
)
def test_a_finding_says_how_far_off_in_the_claims_own_terms(
    measured, published, units, details, text
):
    c = quantitative(measured, published, units, details)
    assert finding(c) == f"a: {text}; no other reading was tried"


def test_a_finding_names_the_readings_that_reproduce_a_value_or_the_closest():
    c = quantitative(12, 10, "cells", {"grid_cells": 100}, rounding=1)
    c["readings"] = {
        "b-exact": {"measured": {"a": 10}},
        "a-near": {"measured": {"a": 11}},  # within the rounding of 1
        "c-far": {"measured": {"a": 14}},
    }
    assert finding(c) == (
        "a: off by 2 of 100 cells (2.00%); explained by reading `a-near`, `b-exact`"
    )
    c["readings"] = {"far": {"measured": {"a": 14}}, "farther": {"measured": {"a": 20}}}
    assert finding(c) == (
        "a: off by 2 of 100 cells (2.00%); no reading tried reproduces it (closest: `far`, 14)"
    )
    c["readings"] = {"none": {"measured": None}}
    assert finding(c).endswith("(closest: `none`, none)")
    # two configurations, one reproduced: only the other has a finding
    c["published"]["b"], c["measured"]["b"] = 3, 3
    c["verdict_per_configuration"]["b"] = "reproduced"
    c["details"]["b"] = {"grid_cells": 100}
    c["readings"] = {}
    c["verdict_per_configuration"] = {"b": "reproduced", "a": "not reproduced"}
    assert finding(c) == "a: off by 2 of 100 cells (2.00%); no other reading was tried"
    c["verdict_per_configuration"]["b"] = "not reproduced"
    c["measured"]["b"] = 4
    assert finding(c) == (
        "b: off by 1 of 100 cells (1.00%); no other reading was tried; "
        "a: off by 2 of 100 cells (2.00%); no other reading was tried"
    )
    assert finding({**c, "verdict": "reproduced"}) is None


def test_the_closest_of_readings_equally_far_matches_more_numbers_then_less_in_all():
    c = quantitative([5.0, 5.0], [1.0, 1.0], "deg", {"d_alpha": 1.0})
    c["readings"] = {
        "a": {"measured": {"a": [5.0, 5.0]}},  # 4 off at worst, 2 misses, 8 in all
        "b": {"measured": {"a": [5.0, 1.0]}},  # 4 off at worst, 1 miss, 4 in all
        "c": {"measured": {"a": [5.0, 1.01]}},  # 4 off, 1 miss (0.01 > rounding 0), 4.01
    }
    assert "(closest: `b`, 5, 1)" in finding(c)
    c["readings"] = {"a": c["readings"]["a"], "c": c["readings"]["c"]}
    assert "(closest: `c`" in finding(c)
    c["readings"] = {"a": {"measured": {"a": [5.0]}}, "z": {"measured": {"a": [5.0, 5.0]}}}
    assert "(closest: `z`" in finding(c)  # a value of another shape misses everything
    # three numbers, 4 off at worst each: x misses 2 (in all 7.9), y misses 3 (in all 5)
    c = quantitative([5.0, 1.0, 1.0], [1.0, 1.0, 1.0], "deg", {"d_alpha": 1.0})
    c["readings"] = {
        "x": {"measured": {"a": [5.0, 1.0, 4.9]}},
        "y": {"measured": {"a": [5.0, 1.5, 1.5]}},
    }
    assert "(closest: `x`, 5, 1, 4.90)" in finding(c)


def test_the_closest_value_is_written_in_the_claims_units():
    c = quantitative([5.0, 80.0], [5.0, 76.0], "m/s", {})
    c["readings"] = {"wide": {"measured": {"a": [5.0, 81.0]}}}
    assert finding(c) == ("a: off by 4 m/s; no reading tried reproduces it (closest: `wide`, 5–81)")


def qualitative(details):
    return {"kind": "returnmap_fixed_points", "verdict": "not reproduced", "details": details}


def test_a_qualitative_finding_names_each_part_that_fails_and_the_explorations():
    det = {
        "v0=29": None,
        "v0=31": {"y": 1.2},
        "all curves have a fixed point": False,
        "curves without a fixed point": "v0 = 29",
        "searched for one up to y [m]": {"v0=29": 43.861, "v0=31": 50.0},
        "lower speed, higher fixed point": False,
        "ordered": True,
        "exploration x (max_compression 0.35): v0=29": {"y": 1.3},
        "exploration x (max_compression 0.35): v0=31": None,
        "exploration x (max_compression 0.35): v0=33": {"y": 1.1},
        "the claim under exploration x": "does not hold",
    }
    assert finding(qualitative(det)) == (
        "does not hold; false: all curves have a fixed point (none at v0 = 29; searched up "
        "to y = 43.86, 50 m); lower speed, higher fixed point. In the explorations (never "
        "the verdict) 2 of 3 curves have a fixed point; exploration x: the claim does not hold"
    )
    assert finding(qualitative({"holds": True})) == "does not hold as a whole"
    assert finding({**qualitative({}), "verdict": "not evaluated"}) is None


def test_a_comparison_over_speeds_names_its_counterexamples():
    det = {
        "compared": ["jcurve-115", "slip", "constant-115"],
        "holds at every speed": False,
        "n_counterexamples": 3,
        "counterexamples": [{"v0": 5.0}, {"v0": 6.5}],
    }
    line = "does not hold; false: holds at every speed; jcurve-115 against slip, constant-115 at "
    assert finding(qualitative(det)) == line + "3 speed(s): v0 = 5, 6.5, ... m/s"
    det["n_counterexamples"] = 2
    assert finding(qualitative(det)) == line + "2 speed(s): v0 = 5, 6.5 m/s"

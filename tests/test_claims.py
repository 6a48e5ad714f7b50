"""The claim logic of paper_checks (measure, tolerance, verdict) on a small fake provider.

Every quantitative kind is shown to yield each of its three verdicts: reproduced,
reproduced within tolerance (the difference is covered by a noise reading's measured
sensitivity) and not reproduced. Qualitative kinds are yes/no statements with no
tolerance: each is shown to yield reproduced and not reproduced.
"""

from pathlib import Path

import numpy as np
import pytest

from paper_checks.claims import KINDS, QUALITATIVE, QUANTITATIVE, measure
from paper_checks.report import _section
from paper_checks.verdicts import evaluate

N = 6  # a 6 x 6 (k_tilde x alpha0) grid, alpha0 spacing 1 deg
K_TILDE = np.linspace(0.0, 50.0, N)
ALPHA0 = np.linspace(30.0, 35.0, N)
#: that grid as config ``grid`` gives it
GRID = {"k_min": 0, "k_max": 50, "n_k": N, "alpha_min": 30, "alpha_max": 35, "n_alpha": N}


class FakeProvider:
    """The provider interface of paper_checks.claims over hand-made stable maps."""

    def __init__(self, maps, returnmaps=None, forces=None, protocol=None, protocols=None):
        self.maps = maps  # name -> {v0: bool (N, N)}
        self._rm = returnmaps or {}
        self._forces = forces
        self._protocol = protocol or {"max_steps": 50, "y0": 1.0}  # the paper's
        self._protocols = protocols or {}  # name -> its own protocol

    def speeds(self, name):
        return sorted(self.maps[name])

    def protocol(self, name):
        return self._protocols.get(name, self._protocol)

    def k_tilde(self):
        return K_TILDE

    def alpha0(self):
        return ALPHA0

    def d_alpha(self):
        return 1.0

    def stable(self, name, v0, rows=None):
        st = self.maps[name][float(v0)]
        return st if rows is None else st[list(rows)]

    def returnmap(self, name):
        return self._rm[name]

    def forces(self):
        return self._forces


def cells(n):
    """A map with ``n`` stable cells (filled from the stiffest row down)."""
    m = np.zeros(N * N, dtype=bool)
    m[:n] = True
    return m.reshape(N, N)[::-1].copy()


def alpha_map(a1, a2):
    """A map whose stable cells span ``a1`` alpha0 columns, at most ``a2`` per k row."""
    m = np.zeros((N, N), dtype=bool)
    for c in range(a1):
        m[N - 1 - c // a2, c] = True
    return m


def k_min_map(row):
    m = np.zeros((N, N), dtype=bool)
    if row is not None:
        m[row:, 2] = True
    return m


SPEEDS = [float(v) for v in range(1, 7)]


def over_speeds(stable_at):
    """name 'a' with a stable cell at every speed where ``stable_at(v)``."""
    return {"a": {v: cells(3) if stable_at(v) else cells(0) for v in SPEEDS}}


# kind -> (entry fields, published value, a provider whose measurement is `value`, a value
# off the published one)
QUANT_CASES = {
    "stable_cells": (
        {"v0": 3, "units": "cells"},
        10,
        lambda x: {"a": {3.0: cells(x)}},
        12,
    ),
    "alpha_widths": (
        {"v0": 3, "units": "deg"},
        [4.0, 2.0],
        lambda x: {"a": {3.0: alpha_map(int(x[0]), int(x[1]))}},
        [5.0, 2.0],
    ),
    "minimum_k_tilde": (
        {"v0": 3, "units": "1"},
        float(K_TILDE[2]),
        lambda x: {"a": {3.0: k_min_map(int(np.flatnonzero(K_TILDE == x)[0]))}},
        float(K_TILDE[3]),
    ),
    "highest_speed": ({"units": "m/s"}, 4.0, lambda x: over_speeds(lambda v: v <= x), 5.0),
    "lowest_speed": ({"units": "m/s"}, 2.0, lambda x: over_speeds(lambda v: v >= x), 3.0),
    "speed_range": (
        {"k_tilde": float(K_TILDE[-1]), "units": "m/s"},
        [2.0, 5.0],
        lambda x: over_speeds(lambda v: x[0] <= v <= x[1]),
        [2.0, 6.0],
    ),
}


def entry(kind, fields, published):
    return {
        "claim": f"a {kind} claim",
        "where": "§0",
        "kind": kind,
        "published": {"a": published},
        "rounding": 0,
        "reason": "test",
        **fields,
    }


def reading_file(group, name, cid, measured, knobs=None):
    """A file of the default run's readings (paper_checks.readings.run_group_reading): one
    reading, the claim's measured value per configuration."""
    claims = {cid: {n: {"measured": v} for n, v in measured.items()}}
    doc = {"name": name, "knobs": knobs or {}, "claims": claims}
    return {"group": group, "readings": [doc]}


def noise_reading(cid, measured):
    return reading_file("noise", "max_compression=0.300001", cid, measured)


def test_every_kind_is_covered():
    assert set(QUANT_CASES) == set(QUANTITATIVE)
    assert {case.split("[")[0] for case in QUAL_CASES} == set(QUALITATIVE)
    assert set(KINDS) == set(QUANTITATIVE) | set(QUALITATIVE)


@pytest.mark.parametrize("kind", sorted(QUANT_CASES))
def test_quantitative_kind_yields_each_verdict(kind):
    fields, pub, provider_of, off = QUANT_CASES[kind]
    reg = {"X1": entry(kind, fields, pub)}
    # the measurement itself
    assert measure(FakeProvider(provider_of(pub)), "X1", reg["X1"])["measured"] == {"a": pub}
    assert measure(FakeProvider(provider_of(off)), "X1", reg["X1"])["measured"] == {"a": off}

    exact = evaluate(reg, FakeProvider(provider_of(pub)), [])["X1"]
    assert exact["verdict"] == "reproduced" and exact["tolerance"] == {"a": 0.0}

    # off by d, and a noise reading moved the measured value by the same d: within tolerance
    moved = noise_reading("X1", {"a": pub})
    within = evaluate(reg, FakeProvider(provider_of(off)), [moved])["X1"]
    d = float(np.max(np.abs(np.subtract(off, pub))))
    assert within["noise_sensitivity"] == {"a": d} and within["tolerance"] == {"a": d}
    assert within["verdict"] == "reproduced within tolerance"

    # off by d with no measured sensitivity: not reproduced
    still = noise_reading("X1", {"a": off})
    not_rep = evaluate(reg, FakeProvider(provider_of(off)), [still])["X1"]
    assert not_rep["verdict"] == "not reproduced" and not_rep["tolerance"] == {"a": 0.0}

    # a printed rounding covers a difference up to it: reproduced again
    rounded = evaluate({"X1": {**reg["X1"], "rounding": d}}, FakeProvider(provider_of(off)), [])
    assert rounded["X1"]["verdict"] == "reproduced"


def test_a_claim_at_a_k_tilde_between_grid_nodes_is_not_evaluated_never_snapped():
    fields, pub, provider_of, _ = QUANT_CASES["speed_range"]
    half = float(K_TILDE[-1] + K_TILDE[-2]) / 2
    e = entry("speed_range", {**fields, "k_tilde": half}, pub)
    c = evaluate({"X": e}, FakeProvider(provider_of(pub)), [])["X"]
    assert c["verdict"] == "not evaluated"
    assert f"k_tilde = {half:g} is no node of the grid" in c["why"]


def test_a_claim_at_a_speed_not_swept_is_not_evaluated():
    e = entry("stable_cells", {"v0": 9, "units": "cells"}, 10)
    r = evaluate({"X1": e}, FakeProvider({"a": {3.0: cells(10)}}), [])["X1"]
    assert r["verdict"] == "not evaluated" and "9" in r["why"]


# ------------------------------------------------------------------ qualitative kinds
def two_models(a_cells, b_cells, maker=cells):
    """Configurations 'a' and 'b' at speeds 1..3 with the given per-speed maps."""
    return {
        "a": {v: maker(a_cells[i]) for i, v in enumerate(SPEEDS[:3])},
        "b": {v: maker(b_cells[i]) for i, v in enumerate(SPEEDS[:3])},
    }


def forces(j_low):
    """Fig. 4 columns for beta0 115: the J leg below SLIP/constant under 10 % unless not."""
    x = np.linspace(0.0, 0.3, 31)
    s = x / 0.1
    j = np.where(x < 0.1, (x / 0.1) ** 2, 1 + 3 * (x - 0.1) / 0.1)
    if not j_low:
        j = np.where((x > 0) & (x < 0.1), s + 0.1, j)
    return {
        "compression": list(x),
        "jcurve-115": list(j),
        "constant-115": list(s),
        "slip-115": list(s),
    }


def fixed(y):
    return [{"y": y, "slope": 0.5, "stable": True, "stable_paper": True}]


def rm_by(key, ys, y_next=None):
    curves = []
    for i, (k, y) in enumerate(ys):
        yn = y_next[i] if y_next else [1.0, 1.1]
        curves.append(
            {
                key: k,
                "y": [1.0, 1.2],
                "y_next": yn,
                "fixed_points": fixed(y),
                "max_compression": 0.3,
            }
        )
    return {"curves": curves}


COMPARE = {"speeds": [1, 3], "configurations": ["a", "b"]}
NO_FIXED_POINT_AT_31 = {
    "curves": [rm_by("v0", [(29, 1.3)])["curves"][0], {**rm_by("v0", [(31, 1.1)])["curves"][0]}]
}
NO_FIXED_POINT_AT_31["curves"][1]["fixed_points"] = []
NO_FIXED_POINT_AT_31["curves"][1]["searched_to"] = 40.0
QUAL_CASES = {
    # kind: (entry fields, provider when the claim holds, provider when it does not)
    "smallest_region": (
        COMPARE,
        FakeProvider(two_models([1, 2, 3], [4, 5, 6])),
        FakeProvider(two_models([1, 9, 3], [4, 5, 6])),
    ),
    "largest_region": (
        COMPARE,
        FakeProvider(two_models([9, 9, 9], [4, 5, 6])),
        FakeProvider(two_models([9, 9, 2], [4, 5, 6])),
    ),
    "lowest_k_min": (
        COMPARE,
        FakeProvider(two_models([1, 1, 1], [3, 3, None], k_min_map)),
        FakeProvider(two_models([1, 4, 1], [3, 3, None], k_min_map)),
    ),
    "widest_alpha": (
        COMPARE,
        FakeProvider(two_models([(4, 2)] * 3, [(3, 2)] * 3, lambda a: alpha_map(*a))),
        FakeProvider(two_models([(4, 2)] * 3, [(3, 3)] * 3, lambda a: alpha_map(*a))),
    ),
    "smaller_beta0_larger_region": (
        {"v0": 2, "configurations": ["a", "b"]},
        FakeProvider(two_models([1, 9, 1], [1, 4, 1])),
        FakeProvider(two_models([1, 4, 1], [1, 4, 1])),
    ),
    "force_ordering": (
        {"beta0": [115], "compression_split": 0.1, "compression_max": 0.3},
        FakeProvider({}, forces=forces(j_low=True)),
        FakeProvider({}, forces=forces(j_low=False)),
    ),
    "returnmap_fixed_points[beta0]": (
        {"returnmap": "m", "by": "beta0"},
        FakeProvider({}, {"m": rm_by("beta0", [(115, 1.3), (165, 1.1)])}),
        FakeProvider({}, {"m": rm_by("beta0", [(115, 1.1), (165, 1.3)])}),
    ),
    "returnmap_fixed_points[v0]": (
        {"returnmap": "m", "by": "v0"},
        FakeProvider({}, {"m": rm_by("v0", [(29, 1.3), (31, 1.1)])}),
        FakeProvider(
            {},
            {
                "m": {
                    "curves": rm_by("v0", [(29, 1.3)])["curves"]
                    + [
                        {
                            **rm_by("v0", [(31, 1.1)])["curves"][0],
                            "fixed_points": [],
                            "searched_to": 40.0,
                        }
                    ]
                }
            },
        ),
    ),
    "returnmap_alpha0_order": (
        {"returnmap": "m"},
        FakeProvider({}, {"m": rm_by("alpha0", [(44, 1.3), (50, 1.1)], [[1.2, 1.3], [1.0, 1.1]])}),
        FakeProvider({}, {"m": rm_by("alpha0", [(44, 1.3), (50, 1.1)], [[1.2, 1.3], [1.0, 1.4]])}),
    ),
}


@pytest.mark.parametrize("case", sorted(QUAL_CASES))
def test_qualitative_kind_yields_reproduced_and_not_reproduced(case):
    fields, holds, fails = QUAL_CASES[case]
    kind = case.split("[")[0]
    e = {
        "claim": kind,
        "where": "§0",
        "kind": kind,
        "published": True,
        "rounding": 0,
        "reason": "test",
        **fields,
    }
    yes = evaluate({"Q0": e}, holds, [])["Q0"]
    no = evaluate({"Q0": e}, fails, [])["Q0"]
    assert (yes["measured"], yes["verdict"]) == (True, "reproduced")
    assert (no["measured"], no["verdict"]) == (False, "not reproduced")
    assert yes["tolerance"] is None and no["tolerance"] is None


def alpha0_map(curves):
    """A Fig. 8 map: (alpha0, y grid, y_next, fixed point or None) per curve."""
    return {
        "m": {
            "curves": [
                {
                    "alpha0": a,
                    "y": y,
                    "y_next": yn,
                    "fixed_points": fixed(fp) if fp else [],
                    "searched_to": y[-1],
                    "max_compression": 0.3,
                }
                for a, y, yn, fp in curves
            ]
        }
    }


def q9(curves):
    e = {"returnmap": "m", "kind": "returnmap_alpha0_order"}
    return measure(FakeProvider({}, alpha0_map(curves)), "Q9", e)


def test_fig8_order_is_compared_at_common_apex_heights_of_offset_grids():
    """Each Fig. 8 curve's grid starts at its own touchdown height, so two curves share no
    grid point: y_i+1 is compared where both are defined (linear inside each curve). A
    larger alpha0 whose map lies above between the grid points fails the claim (the old
    comparison of rounded equal y found no common point and held)."""
    low = (44, [1.00, 1.10, 1.20, 1.30], [0.9, 1.0, 1.1, 1.2], 1.25)
    high = (50, [1.05, 1.15, 1.25], [0.8, 0.9, 1.0], 1.15)
    ok = q9([low, high])
    assert ok["measured"] is True
    # union of the grids inside both curves' defined intervals: 1.05 ... 1.25 (5 points)
    assert ok["details"]["alpha0=44 vs 50: apex heights compared"] == 5
    raised = (50, [1.05, 1.15, 1.25], [0.8, 1.2, 1.0], 1.15)
    bad = q9([low, raised])
    assert bad["measured"] is False
    # at 1.15 on its grid point, and at 1.10 and 1.20 between (as high as the other there)
    assert bad["details"]["apex heights where y_i+1 does not fall"] == "3 of 5"


def test_fig8_interpolates_only_inside_a_defined_run():
    """A fall (None) between two defined points leaves the interval between them out."""
    low = (44, [1.0, 1.1, 1.2], [1.0, None, 1.2], 1.2)
    high = (50, [1.05, 1.15], [0.5, 0.6], 1.1)
    r = q9([low, high])
    assert r["measured"] is None and "no apex height" in r["not_evaluated"]


def test_fig8_curves_without_a_fixed_point_fail_the_claim():
    """The claim is about every curve: two of three with a fixed point is not enough."""
    a = (44, [1.0, 1.1, 1.2], [1.1, 1.2, 1.3], None)
    b = (46, [1.0, 1.1, 1.2], [1.0, 1.1, 1.15], 1.15)
    c = (48, [1.0, 1.1, 1.2], [0.9, 1.0, 1.1], 1.1)
    r = q9([a, b, c])
    assert r["measured"] is False
    assert r["details"]["curves with a fixed point"] == "2 of 3"
    assert r["details"]["all curves have a fixed point"] is False
    assert q9([b, c])["measured"] is True


def test_fig8_with_one_curve_is_not_evaluated():
    r = q9([(50, [1.0, 1.1], [0.9, 1.0], 1.0)])
    assert r["measured"] is None and "1 curve" in r["not_evaluated"]


@pytest.mark.parametrize(
    "kind, speeds, published, verdict",
    [
        ("highest_speed", SPEEDS, 92.0, "not evaluated"),  # beyond the sweep's top (6 m/s)
        ("highest_speed", SPEEDS, 6.0, "not evaluated"),  # 6 or any speed above it
        ("highest_speed", SPEEDS, 4.0, "not reproduced"),  # at least 6 > 4: decided
        ("lowest_speed", SPEEDS[1:], 1.0, "not evaluated"),  # below the sweep's bottom (2 m/s)
        ("lowest_speed", SPEEDS[1:], 2.0, "not evaluated"),  # 2 or 1
        ("lowest_speed", SPEEDS[1:], 3.0, "not reproduced"),  # at most 2 < 3: decided
        ("lowest_speed", SPEEDS, 1.0, "reproduced"),  # no whole speed below 1 m/s
        ("lowest_speed", SPEEDS, 0.5, "not reproduced"),
    ],
)
def test_a_value_censored_by_the_sweep_is_not_judged_as_a_value(kind, speeds, published, verdict):
    """Issue 24: a study sweeping 5-9 m/s measured C4 as 9 m/s, the top of its sweep, and
    called it not reproduced against 92. Stable at every speed swept, the leg's highest
    stable speed is only known to be at least the top (its lowest at most the bottom), so
    it is judged only against a published value it decides: a published value equal to the
    top is not confirmed by it (the paper's 92 m/s is the highest speed it found stable,
    §2.4, not the top of a sweep: a sweep that stops at 92 cannot tell it from 93)."""
    p = FakeProvider({"a": {v: cells(3) for v in speeds}})
    c = evaluate({"X": entry(kind, {"units": "m/s"}, published)}, p, [])["X"]
    assert c["verdict"] == verdict
    if verdict == "not evaluated":
        word = "at least" if kind == "highest_speed" else "at most"
        assert "censored" in c["why"] and word in c["why"]
        md = "\n".join(_section("X", c))
        assert "Not judged, a:" in md and "Measured, a:" in md
    if published in (6.0, 2.0):
        side = "above" if kind == "highest_speed" else "below"
        assert f"holds only if the leg is unstable {side} it, which the sweep" in c["why"]


def test_findings_say_how_far_off_and_which_reading_explains_it():
    fields, pub, provider_of, off = QUANT_CASES["stable_cells"]
    reg = {"X1": entry("stable_cells", fields, pub)}
    reading = reading_file("explain", "wide", "X1", {"a": pub}, {"max_compression": 0.31})
    other = reading_file("explain", "loose", "X1", {"a": 14})
    # a noise reading is never tried by a finding
    noise = noise_reading("X1", {"a": pub + 2})
    c = evaluate(reg, FakeProvider(provider_of(off)), [reading, other, noise])["X1"]
    assert c["finding"] == "a: off by 2 of 36 cells (5.56%); explained by reading `wide`"
    assert c["readings"]["wide"] == {"knobs": {"max_compression": 0.31}, "measured": {"a": pub}}
    c = evaluate(reg, FakeProvider(provider_of(off)), [other])["X1"]
    assert c["finding"] == (
        "a: off by 2 of 36 cells (5.56%); no reading tried reproduces it (closest: `loose`, 14)"
    )
    assert evaluate(reg, FakeProvider(provider_of(pub)), [])["X1"]["finding"] is None
    f2, pub2, provider2, off2 = QUANT_CASES["alpha_widths"]
    c = evaluate({"X2": entry("alpha_widths", f2, pub2)}, FakeProvider(provider2(off2)), [])
    assert c["X2"]["finding"] == "a: off by 1.00 deg (1 grid column); no other reading was tried"


def test_the_closest_reading_of_a_tie_is_the_one_matching_more_published_numbers():
    """C6 on the default study: `max_compression=0.31` (12.38, 8.57) and
    `integrator=dop853-rtol1e-6` (11.43, 8.57) are both 0.95 deg from the published (11.43,
    7.62) at worst; the second matches alpha1 and is named (the first comes first by name)."""
    fields, pub, provider_of, off = QUANT_CASES["alpha_widths"]
    reg = {"X": entry("alpha_widths", fields, pub)}
    both_off = reading_file("explain", "a-both", "X", {"a": [5.0, 3.0]})
    one_off = reading_file("explain", "b-one", "X", {"a": [4.0, 3.0]})
    c = evaluate(reg, FakeProvider(provider_of(off)), [both_off, one_off])["X"]
    assert "closest: `b-one`" in c["finding"]


def test_a_qualitative_finding_names_what_does_not_hold():
    fields, _, fails = QUAL_CASES["returnmap_fixed_points[beta0]"]
    e = {
        "claim": "q",
        "where": "§0",
        "kind": "returnmap_fixed_points",
        "published": True,
        "rounding": 0,
        "reason": "test",
        **fields,
    }
    c = evaluate({"Q0": e}, fails, [])["Q0"]
    assert c["finding"] == "does not hold; false: smaller beta0, higher fixed point"


# ------------------------------------------------------------------ claim texts
REGISTRY_FILE = Path(__file__).resolve().parents[1] / "paper_checks" / "claims.yaml"
CONFIG_FILE = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


def test_claim_texts_are_rendered_from_the_registry_and_the_config():
    import copy

    import yaml

    from paper_checks.claims import rendered

    reg = yaml.safe_load(REGISTRY_FILE.read_text())
    cfg = yaml.safe_load(CONFIG_FILE.read_text())
    text = rendered(reg, cfg)
    assert text["Q7"]["claim"].startswith(
        f"Fig. 7a (E = {cfg['returnmaps']['fig7a']['energy']:g} J, alpha0 = 50 deg"
    )
    assert "beta0 115/140/165 deg" in text["Q7"]["claim"]
    assert "(jcurve-115/jcurve-165 at 36 m/s;" in text["Q6"]["claim"]
    assert text["Q2"]["claim"].startswith("at 5–10 m/s ")
    # a change in the config or the registry shows in the text
    cfg2, reg2 = copy.deepcopy(cfg), copy.deepcopy(reg)
    cfg2["returnmaps"]["fig8"]["k_tilde"] = 33
    reg2["C9"]["v0"] = 37
    text2 = rendered(reg2, cfg2)
    assert "k~ = 33," in text2["Q9"]["claim"] and "k~ = 40," in text["Q9"]["claim"]
    assert text2["C9"]["claim"] == text["C9"]["claim"].replace("36 m/s", "37 m/s")


def test_no_claim_text_retypes_a_number():
    """Numbers left in the templates are references (§3.3, Fig. 7a, eq. 14, C9) or the knee
    angles that name the configurations; every other number comes from a placeholder."""
    import re

    import yaml

    reg = yaml.safe_load(REGISTRY_FILE.read_text())
    cfg = yaml.safe_load(CONFIG_FILE.read_text())
    naming = {str(c["beta0"]) for c in cfg["configurations"].values() if "beta0" in c}
    for cid, e in reg.items():
        t = re.sub(r"\{[^}]*\}", "", e["claim"])
        t = re.sub(r"(§|Fig\. |eq\. |\b[CQ])\d+(\.\d+)?[a-z]?", "", t)
        # symbols: k~10%, beta0, alpha1, y_i+1
        t = re.sub(r"[A-Za-z_~]+\d+%?", "", t).replace("y_i+1", "")
        left = set(re.findall(r"\d+(?:\.\d+)?", t))
        assert left <= naming, f"{cid}: {sorted(left - naming)} typed in {e['claim']!r}"


@pytest.mark.parametrize("kind", ["highest_speed", "lowest_speed"])
@pytest.mark.parametrize("edge", [3.0, 3.5, 4.0, 5.5])
def test_the_probes_of_a_study_in_half_steps_read_the_claim_as_every_speed_does(kind, edge):
    """A study at 1-8 m/s in steps of 0.5: the highest (lowest) stable speed is read on
    whole speeds, so the walks step through those alone. Walking in the study's half steps,
    a lowest speed of 5 had only 4.5 below it probed: no whole speed below 5, so 5 was the
    probes' bottom and "≤ 5", not judged, where every speed gives 5, judged."""
    from paper_checks.probing import probes

    allowed = [1.0 + 0.5 * i for i in range(15)]
    up = kind == "highest_speed"
    full = FakeProvider(
        {"a": {v: cells(3) if (v <= edge if up else v >= edge) else cells(0) for v in allowed}}
    )
    e = {"kind": kind, "published": {"a": 0}}
    want = measure(full, "X", e)
    for start in (None, 2.0, 6.0):
        got = probes(e, full, {} if start is None else {"a": start}, allowed)
        assert all(v.is_integer() for v in got["a"]), got
        sub = FakeProvider({"a": {v: full.maps["a"][v] for v in got["a"]}})
        m = measure(sub, "X", e)
        assert m["measured"] == want["measured"], (start, got)
        flag = "top_of_sweep" if up else "bottom_of_sweep"
        assert m["details"]["a"][flag] == want["details"]["a"][flag] is False, (start, got)


@pytest.mark.parametrize("step", [1.0, 2.0])
@pytest.mark.parametrize("shift", [-3, 0, 4])
def test_the_probes_walk_to_a_boundary_moved_by_any_number_of_steps(step, shift):
    """One probing policy for every reading (paper_checks.probing): the former variants
    probed one step either side of the study's boundary (and 1 m/s, whatever the speed
    step), so a boundary moved further was measured at that step's end."""
    from paper_checks.probing import probes

    allowed = [1.0 + step * i for i in range(12)]
    study_top = allowed[5]
    top = allowed[5 + shift]
    p = FakeProvider({"a": {v: cells(3) if v <= top else cells(0) for v in allowed}})
    e = {"kind": "highest_speed", "published": {"a": 0}}
    got = probes(e, p, {"a": study_top}, allowed)
    assert measure(p.__class__(p.maps), "X", e)["measured"]["a"] == top  # all speeds
    sub = FakeProvider({"a": {v: p.maps["a"][v] for v in got["a"]}})
    assert measure(sub, "X", e)["measured"]["a"] == top
    assert len(got["a"]) <= abs(shift) + 2  # the walk, not every speed


def test_the_explorations_of_a_map_are_the_registrys_in_order_each_once():
    """What Fig. 7 and Fig. 8 draw beside a map: the explorations the claims judged on it
    name, in the registry's order, a map two claims name once; none for another map, or
    without a registry."""
    from paper_checks.claims import explorations_of

    registry = {
        "Q1": {"returnmap": "fig8", "explorations": ["steep", "free"]},
        "Q2": {"returnmap": "fig7b", "explorations": ["bound"]},
        "Q3": {"returnmap": "fig8", "explorations": ["shallow", "steep"]},
        "Q4": {"returnmap": "fig8"},
        "C1": {"kind": "speed_range"},
    }
    assert explorations_of(registry, "fig8") == ["steep", "free", "shallow"]
    assert explorations_of(registry, "fig7b") == ["bound"]
    assert explorations_of(registry, "fig7a") == []
    assert explorations_of({}, "fig8") == []
    import yaml

    real = yaml.safe_load((Path(__file__).parents[1] / "paper_checks" / "claims.yaml").read_text())
    assert explorations_of(real, "fig8") == ["fig8-alpha0-50-58"]

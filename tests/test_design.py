"""Issue 13 §2: the design map over beta0."""

import copy
import math

import numpy as np
import pytest
import yaml

from springlegs import metrics
from springlegs.pipeline.config import ConfigError, design_points, validate
from springlegs.pipeline.jobs.design import design_section
from springlegs.store import read_store
from workflow import ROOT, snakemake

BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_design_points_reuse_the_study_configurations():
    pts = design_points(BASE)
    b = BASE["design"]["beta0"]
    n = round((b["stop"] - b["start"]) / b["step"]) + 1
    assert len(pts) == n * len(BASE["design"]["legs"])
    names = {(p["leg"], p["beta0"]): p["name"] for p in pts}
    assert names[("jcurve", 115.0)] == "jcurve-115" and names[("constant", 165.0)] == "constant-165"
    assert names[("jcurve", 140.0)] == "design-jcurve-140"
    # another compression bound: nothing of the study is reused
    cfg = copy.deepcopy(BASE)
    cfg["max_compression"] = 0.31
    for c in cfg["configurations"].values():
        c["max_compression"] = 0.3
    assert all(p["name"].startswith("design-") for p in design_points(cfg))


@pytest.mark.parametrize(
    "legs, message",
    [
        (["walker"], "'walker' is neither a knee model"),
        (["slip"], "configuration 'slip' has no knee spring given as data"),
    ],
)
def test_bad_design_legs_name_the_key(legs, message):
    cfg = copy.deepcopy(BASE)
    cfg["design"]["legs"] = legs
    with pytest.raises(ConfigError, match=f"config key design.legs: {message}"):
        validate(cfg, root=ROOT)


def test_a_design_k_tilde_that_is_no_grid_node_is_refused_not_snapped():
    """design.k_tilde names a row of the study's grid; 40 lies between nodes 50 and 51 of
    the 64-point grid (39.68, 40.48) and was measured at the nearest before."""
    from springlegs.pipeline.config import check_design

    cfg = copy.deepcopy(BASE)
    cfg["design"]["k_tilde"] = 40
    validate(cfg, root=ROOT)  # the study runs: only the design map reads it
    with pytest.raises(ConfigError, match="config key design.k_tilde: k_tilde = 40 is no node"):
        check_design(cfg)
    cfg["design"]["k_tilde"] = 41.2698  # node 52 to four decimals
    check_design(cfg)


@pytest.mark.parametrize(
    "key, value, message",
    [
        # no node of the smoke study's 8-point grid
        ("k_tilde", 41.2698, "config key design.k_tilde: k_tilde = 41.2698"),
        # the smoke study sweeps 5-10 m/s; design.v0 is where the map counts stable cells
        # (it failed in design_table, after every design sweep)
        ("v0", 11, "config key design.v0: 11 m/s is not one of the swept speeds"),
    ],
)
def test_snakemake_refuses_the_design_map_off_the_study_in_one_line(tmp_path, key, value, message):
    """A design map at a k~ that is no grid node, or at a speed the study does not sweep, is
    refused before any job in one line; the study itself runs."""
    cfg = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    cfg["design"][key] = value
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    assert snakemake(tmp_path, path, "-n", "-q").returncode == 0  # the study runs
    r = snakemake(tmp_path, path, "-n", "-q", "--", "design", check=False)
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "Traceback" not in out
    assert out.count(f"invalid configuration: {message}") == 1


def test_the_section_says_where_a_smaller_beta0_is_not_better():
    rows = [
        {
            "leg": "j",
            "beta0": b,
            "stable_cells": c,
            "v_highest": v,
            "v_lowest": lo,
            "range_low": lo,
            "range_high": v,
            "v_swept_min": 1.0,
            "v_swept_max": 41.0,
        }  # fmt: skip
        for b, c, v, lo in [
            (115.0, 9, 40.0, 1.0),
            (140.0, 7, 41.0, 3.0),
            (165.0, 3, 30.0, 5.0),
            (170.0, 0, math.nan, math.nan),
        ]
    ]
    every = [float(v) for v in range(1, 42)]
    text = design_section(rows, [115.0, 165.0], 29.0, 41.27, every)
    # the table has a caption, and a speed at either end of the sweep is marked censored
    assert "Table: per spring, the knee angle of the highest stable speed" in text
    assert "| j | 140 | 3 | ≥ 41 | 7 | 3 to ≥ 41 |" in text
    assert "| j | 115 | ≤ 1 | 40 | 9 | ≤ 1 to 40 |" in text
    assert "lowest stable speed is the bottom of the swept speeds (1 m/s) for j at 115 deg" in text
    assert "- j, stable cells at 29 m/s: of 2 steps of beta0, 2 lose, 0 keep, 0 gain." in text
    assert (
        "- j, highest stable speed: of 2 steps of beta0, 1 lose, 0 keep, 1 gain "
        "(the first that does not lose: 115 to 140 deg, 40 to ≥ 41)."
    ) in text
    assert "170 deg: top speed none m/s, 0 cells at 29 m/s" in text
    assert "(41 m/s) for j at 140 deg; there the map is flat" in text
    assert "- Speeds:" not in text  # every whole speed of 1-41 m/s
    # a sweep in steps of 5 m/s: a speed that "keeps" may have moved within a step
    coarse = design_section(rows, [115.0, 165.0], 29.0, 41.27, every[::5])
    assert (
        "- Speeds: swept at 1–41 m/s in steps of 5, not at every whole speed between: a "
        "highest stable speed that keeps may move within a step"
    ) in coarse
    uneven = design_section(rows, [115.0, 165.0], 29.0, 41.27, [1.0, 2.0, 40.0, 41.0])
    assert "- Speeds: swept at 4 speeds from 1 to 41 m/s, not at every" in uneven
    halves = design_section(rows, [115.0, 165.0], 29.0, 41.27, [1 + v / 2 for v in range(81)])
    assert "- Speeds:" not in halves  # finer than the paper's whole m/s


def test_the_paper_knee_angles_are_those_the_claims_read():
    """The design map marks as the paper's the knee angles of the configurations the claims
    read: a study's own leg at another angle is not one, and a study with no claims has
    none, so its section says nothing of the paper or of Q6."""
    from paper_checks.claims import beta0s_read
    from springlegs.pipeline.config import load_yaml

    registry = load_yaml(ROOT / BASE["claims_registry"])
    own = {**BASE["configurations"], "my-knee": {"model": "segmented", "beta0": 140}}
    assert beta0s_read(registry, BASE["configurations"]) == [115.0, 165.0]
    assert beta0s_read(registry, own) == [115.0, 165.0]
    assert beta0s_read({}, own) == []
    rows = [
        {"leg": "j", "beta0": b, "stable_cells": 3, "v_highest": 9.0, "v_lowest": 5.0,
         "range_low": 5.0, "range_high": 9.0, "v_swept_min": 5.0, "v_swept_max": 9.0}
        for b in (115.0, 140.0)
    ]  # fmt: skip
    text = design_section(rows, [], 7.0, 42.86, [5.0, 6.0, 7.0, 8.0, 9.0])
    assert "| j | 115 | ≤ 5 | ≥ 9 | 3 | ≤ 5 to ≥ 9 |" in text
    assert "paper" not in text and "Q6" not in text
    assert "The paper sampled beta0 = 115, 165 deg." in design_section(
        rows, [115, 165], 7, 43, [5, 6, 7, 8, 9]
    )


def test_snakemake_design_gives_the_study_values_at_its_knee_angles(tmp_path):
    """`snakemake design` on the smoke study: the rows at the study's knee angles equal the
    metrics computed from the study's own stores (not from the design's CSVs)."""
    cfg = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    snakemake(tmp_path, tmp_path / "c.yaml", "-j2", "-q", "--", "design")
    rows = metrics.read_csv(tmp_path / "results/design/design.csv")
    assert [r["beta0"] for r in rows] == [115.0, 140.0, 165.0]
    assert (tmp_path / "results/figures/design.pdf").stat().st_size > 10_000
    assert "## Design map over beta0" in (tmp_path / "results/design/design.md").read_text()
    d = cfg["design"]
    for r in rows:
        if r["configuration"].startswith("design-"):
            continue
        ds = read_store(tmp_path / f"results/sweeps/{r['configuration']}.zarr")
        n = int(ds.attrs["max_steps"])
        stable = ds.steps.values == n
        v = ds.v0.values
        any_v = v[stable.any(axis=(1, 2))]
        assert (r["v_lowest"], r["v_highest"]) == (any_v.min(), any_v.max())
        at = stable[list(v).index(d["v0"])]
        assert r["stable_cells"] == int(at.sum())
        _, _, a1, a2 = metrics.alpha_widths(at, metrics.spacing(ds.alpha0.values))
        assert (r["alpha1_deg"], r["alpha2_deg"]) == (a1, a2)
        j = int(np.argmin(np.abs(ds.k_tilde.values - d["k_tilde"])))
        lo, hi, _, cnt = metrics.speed_range(stable[:, j, :], v)
        if cnt:
            assert (r["range_low"], r["range_high"]) == (lo, hi)
        else:
            assert math.isnan(r["range_low"]) and math.isnan(r["range_high"])


def test_a_step_between_two_highest_speeds_at_the_sweeps_top_is_open_not_kept():
    """Stable at the sweep's top (41 m/s) at 125 and 140 deg: which of the two runs faster
    the sweep cannot tell, so that step of beta0 is open, not "keep"; 115 to 125 deg
    (40 to ≥ 41) gains and 140 to 165 deg (≥ 41 to 30) loses all the same."""
    rows = [
        {"leg": "j", "beta0": b, "stable_cells": 5, "v_highest": v, "v_lowest": 3.0,
         "range_low": 3.0, "range_high": v, "v_swept_min": 1.0, "v_swept_max": 41.0}
        for b, v in [(115.0, 40.0), (125.0, 41.0), (140.0, 41.0), (165.0, 30.0)]
    ]  # fmt: skip
    every = [float(v) for v in range(1, 42)]
    text = design_section(rows, [115.0, 165.0], 29.0, 41.27, every)
    assert (
        "- j, highest stable speed: of 3 steps of beta0, 1 lose, 0 keep, 1 gain, 1 open (both "
        "knee angles stable at the sweep's top, 41 m/s: either may run faster) (the first that "
        "does not lose: 115 to 125 deg, 40 to ≥ 41)."
    ) in text
    # the cells are no speed: equal counts keep
    assert (
        "- j, stable cells at 29 m/s: of 3 steps of beta0, 0 lose, 3 keep, 0 gain (the first "
        "that does not lose: 115 to 125 deg, 5 to 5)."
    ) in text
    # open steps only: no step is known not to lose
    top = [r for r in rows if r["v_highest"] == 41.0]
    text = design_section(top, [115.0, 165.0], 29.0, 41.27, every)
    assert (
        "- j, highest stable speed: of 1 steps of beta0, 0 lose, 0 keep, 0 gain, 1 open (both "
        "knee angles stable at the sweep's top, 41 m/s: either may run faster)."
    ) in text


def test_only_an_end_beyond_which_the_leg_may_run_is_censored():
    """A leg stable only at the sweep's bottom (1 m/s) has a highest stable speed of 1, a
    value (2 m/s is swept and unstable), and one stable only at its top a lowest of 41: "≤"
    marks a lower end at the bottom and "≥" an upper end at the top, no other."""
    rows = [
        {"leg": "j", "beta0": b, "stable_cells": 1, "v_highest": v, "v_lowest": v,
         "range_low": v, "range_high": v, "v_swept_min": 1.0, "v_swept_max": 41.0}
        for b, v in [(115.0, 1.0), (165.0, 41.0)]
    ]  # fmt: skip
    text = design_section(rows, [115.0, 165.0], 29.0, 41.27, [float(v) for v in range(1, 42)])
    assert "| j | 115 | ≤ 1 | 1 | 1 | ≤ 1 to 1 |" in text
    assert "| j | 165 | 41 | ≥ 41 | 1 | 41 to ≥ 41 |" in text


def test_a_map_with_no_step_of_beta0_between_the_paper_angles_says_so():
    """A design map whose knee angles (here 110, 140, 170 deg) hold fewer than two between
    the paper's 115 and 165 deg has no step of beta0 there: its Q6 line says so, rather
    than "of 0 steps of beta0, 0 lose, 0 keep, 0 gain"."""
    rows = [
        {"leg": leg, "beta0": b, "stable_cells": 3, "v_highest": 9.0, "v_lowest": 5.0,
         "range_low": 5.0, "range_high": 9.0, "v_swept_min": 5.0, "v_swept_max": 9.0}
        for leg, bs in (("j", (110.0, 140.0, 170.0)), ("c", (110.0, 170.0)))
        for b in bs
    ]  # fmt: skip
    text = design_section(rows, [115.0, 165.0], 7.0, 42.86, [5, 6, 7, 8, 9])
    assert "0 steps" not in text
    assert "- j: 1 of the map's knee angles lies in this interval (140 deg): no step" in text
    assert "- c: 0 of the map's knee angles lie in this interval: no step of beta0" in text
    # two or more inside: compared as before
    rows.append({**rows[0], "beta0": 150.0})
    rows.sort(key=lambda r: (r["leg"], r["beta0"]))
    text = design_section(rows, [115.0, 165.0], 7.0, 42.86, [5, 6, 7, 8, 9])
    assert "- j, stable cells at 7 m/s: of 1 steps of beta0, 0 lose, 1 keep, 0 gain" in text

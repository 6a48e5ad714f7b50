"""The readings study: its design, the stability criteria against apex heights computed
independently, the knobs reaching the kernels, and the matrix's summary logic."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import springlegs as sl
from paper_checks.claims import QUANTITATIVE
from paper_checks.providers import ComputeProvider, stable_cells
from paper_checks.readings import design as D
from paper_checks.readings import measure as M
from paper_checks.readings import summary as S
from paper_checks.verdicts import verdict
from springlegs.pipeline.config import sweep_params
from springlegs.simulate import cells_at_speed, cells_at_speeds
from springlegs.store import read_store

ROOT = Path(__file__).resolve().parents[1]
BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
REGISTRY = yaml.safe_load((ROOT / "paper_checks" / "claims.yaml").read_text())


def section():
    return D.check_readings(copy.deepcopy(BASE))


# ----------------------------------------------------------------- the design
def test_one_at_a_time_moves_one_knob_from_today():
    s = section()
    oat = D.one_at_a_time(s)
    n_values = sum(len(D.knob_values(s, k)) - 1 for k in D.KNOBS)
    assert len(oat) == 1 + n_values
    assert oat[0] == s["today"]
    for r in oat[1:]:
        moved = [k for k in D.KNOBS if r[k] != s["today"][k]]
        assert len(moved) == 1
    names = [D.reading_name(r, s["today"]) for r in oat]
    assert names[0] == "today" and len(set(names)) == len(names)
    assert "max_compression=none" in names


def test_factorial_leaves_out_excluded_knobs_and_the_one_at_a_time_set():
    s = section()
    knobs = ["max_compression", "integrator", "grid"]
    fac = D.factorial(s, knobs)
    n_mc, n_int = len(s["max_compression"]), len(s["integrator"])
    # grid is excluded (the resolution study); the 1 + (n_mc-1) + (n_int-1) readings with
    # at most one knob moved are the one-at-a-time set's
    assert len(fac) == n_mc * n_int - (1 + (n_mc - 1) + (n_int - 1))
    assert all(r["grid"] == s["today"]["grid"] for r in fac)
    assert all(sum(r[k] != s["today"][k] for k in D.KNOBS) == 2 for r in fac)


def test_shares_partition_the_readings_keeping_simulations_whole():
    s = section()
    fac = D.factorial(s, ["max_compression", "stability", "integrator", "g"])
    shares = [D.chunk(fac, i, 4) for i in range(4)]
    keys = [D._key(r) for sh in shares for r in sh]
    assert sorted(keys) == sorted(D._key(r) for r in fac)  # every reading exactly once
    sims = [{D.simulation_key(r) for r in sh} for sh in shares]
    for i in range(4):
        for j in range(i + 1, 4):
            assert not sims[i] & sims[j]  # a simulation's criteria stay in one share
    assert min(len(sh) for sh in shares) > 0


def test_todays_reading_is_the_studys_whatever_the_section_says():
    """Today's reading is derived from the study (compression bound, integrator, grid; g
    9.81; survive), and joins the knobs' values when the section lacks it."""
    s = section()
    assert s["today"] == {
        "max_compression": 0.3,
        "stability": "survive",
        "integrator": "dop853",
        "g": 9.81,
        "grid": 64,
    }
    cfg = copy.deepcopy(BASE)
    cfg.update(max_compression=0.301, integrator={"rtol": 1e-10, "atol": 1e-12})
    cfg["grid"].update(n_k=48, n_alpha=48)
    cfg["readings"]["stability"].pop("survive")
    cfg["readings"]["g"] = [9.8]
    s = D.check_readings(cfg)
    t = s["today"]
    assert t["max_compression"] == 0.301 and 0.301 in s["max_compression"]
    assert s["max_compression"][-1] == "none"
    assert s["integrator"][t["integrator"]] == {"method": "dop853", "rtol": 1e-10, "atol": 1e-12}
    assert t["integrator"] == "study"
    assert s["stability"][t["stability"]] == {"rule": "survive"}
    assert s["g"] == [9.81, 9.8] and s["grid"] == [48, 64, 127, 253]
    assert cfg["readings"]["g"] == [9.8]  # the config itself is left as it is


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda c: c["readings"]["stability"].update(bad={"rule": "period1"}), "needs tol"),
        (lambda c: c["readings"].update(factorial_exclude=["speed"]), "unknown knob 'speed'"),
        (lambda c: c["grid"].update(n_k=32), "refines square grids"),
        (
            lambda c: (
                c["integrator"].update(rtol=1e-9),
                c["readings"]["integrator"].update(study={"method": "rk4", "dt": 1e-3}),
            ),
            "readings.integrator.study: the name of the study's own integrator",
        ),
    ],
)
def test_a_bad_readings_section_is_refused(edit, message):
    cfg = copy.deepcopy(BASE)
    edit(cfg)
    with pytest.raises(D.ReadingsError, match=message):
        D.check_readings(cfg)


def test_a_bad_readings_section_fails_only_the_readings_target(tmp_path):
    """`snakemake` of the study does not read the section; `snakemake readings` names the
    key."""
    from workflow import snakemake

    cfg = copy.deepcopy(yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text()))
    cfg["readings"]["stability"]["bad"] = {"rule": "period1"}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    ok = snakemake(tmp_path, path, "-n", "-q")
    assert ok.returncode == 0
    bad = snakemake(tmp_path, path, "-n", "-q", "--", "readings", check=False)
    assert bad.returncode != 0
    out = bad.stdout + bad.stderr
    assert "readings.stability.bad: rule period1 needs tol" in out
    assert "Traceback" not in out and out.count("needs tol") == 1  # one line


def test_the_schema_refuses_an_unknown_integrator_method(tmp_path):
    from springlegs.pipeline.config import ConfigError, validate

    cfg = copy.deepcopy(BASE)
    cfg["readings"]["integrator"]["euler"] = {"method": "euler", "dt": 1e-3}
    with pytest.raises(ConfigError, match="readings.integrator.euler.method"):
        validate(cfg, root=ROOT)
    cfg = copy.deepcopy(BASE)
    cfg["readings"]["integrator"]["rk"] = {"method": "rk4"}
    with pytest.raises(ConfigError, match="readings.integrator.rk.*dt"):
        validate(cfg, root=ROOT)


# ----------------------------------------------------------------- the criteria
def _apex_distances(model, k, beta0, v0, alpha0):
    r = sl.steps_to_fall(sl.leg(model, k, beta0), v0, alpha0, early_exit=False)
    y = r.apex_heights
    if r.steps < 50:
        return r.steps, math.nan, math.nan
    return r.steps, abs(y[-1] - y[-2]), abs(y[-1] - y[-3])


def test_kernel_orbit_distances_are_those_of_the_apex_heights():
    """The kernel's period-1 / period-2 distances against the apex heights the point API
    records (run to 50 steps, no early exit), cell for cell."""
    k = np.array([20.0, 30.0, 41.0])
    a = np.array([44.0, 46.0, 48.0, 52.0, 60.0])
    steps, fall, conv = cells_at_speed(
        "jcurve", 115.0, 29.0, k, a, early_exit=False, convergence=True
    )
    n_stable = 0
    for i, kk in enumerate(k):
        for j, aa in enumerate(a):
            n, d1, d2 = _apex_distances("jcurve", kk, 115.0, 29.0, aa)
            assert steps[i, j] == n
            if n == 50:
                n_stable += 1
                assert conv[i, j, 0] == d1 and conv[i, j, 1] == d2
            else:
                assert np.isnan(conv[i, j]).all()
    assert n_stable >= 3


def test_orbit_distance_matches_the_scipy_reference():
    """SLIP at 29 m/s, a cell that survives 50 steps on a slowly damped oscillation (not yet
    a period-1 orbit): the kernel's distances against solve_ivp's apex heights."""
    from reference import RefLeg, ref_steps_to_fall

    g = sl.Grid()
    k, a = g.k_tilde[56], g.alpha0[19]
    n, f, y = ref_steps_to_fall(RefLeg("slip", k, None), 29.0, a, rtol=1e-11)
    assert n == 50
    _s, _f, conv = cells_at_speed("slip", None, 29.0, [k], [a], convergence=True)
    d1, d2 = abs(y[-1] - y[-2]), abs(y[-1] - y[-3])
    assert d1 > 1e-3  # not converged: the criteria disagree here
    assert conv[0, 0, 0] == pytest.approx(d1, rel=1e-6)
    assert conv[0, 0, 1] == pytest.approx(d2, rel=1e-5)


def test_a_damped_two_cycle_is_stable_only_for_the_period_two_rule():
    g = sl.Grid()
    k, a = g.k_tilde[17], g.alpha0[30]
    steps, _f, conv = cells_at_speed("jcurve", 115.0, 10.0, [k], [a], convergence=True)
    assert steps[0, 0] == 50
    assert conv[0, 0, 1] < 1e-6 < conv[0, 0, 0]  # y_N close to y_N-2, not to y_N-1
    p1 = stable_cells(steps, conv, 50, {"rule": "period1", "tol": 1e-6})
    p12 = stable_cells(steps, conv, 50, {"rule": "period12", "tol": 1e-6})
    assert not p1[0, 0] and p12[0, 0]


def test_stability_rules():
    steps = np.array([50, 50, 50, 50, 12])
    conv = np.array([[1e-9, 1e-9], [1e-2, 1e-9], [1e-4, 2e-2], [1e-2, 1e-2], [np.nan, np.nan]])
    assert stable_cells(steps, conv, 50, None).tolist() == [1, 1, 1, 1, 0]
    p1 = {"rule": "period1", "tol": 1e-3}
    assert stable_cells(steps, conv, 50, p1).tolist() == [1, 0, 1, 0, 0]
    p1b = {"rule": "period1", "tol": 1e-6}
    assert stable_cells(steps, conv, 50, p1b).tolist() == [1, 0, 0, 0, 0]
    p12 = {"rule": "period12", "tol": 1e-3}
    assert stable_cells(steps, conv, 50, p12).tolist() == [1, 1, 1, 0, 0]
    with pytest.raises(ValueError, match="stability rule"):
        stable_cells(steps, conv, 50, {"rule": "period3", "tol": 1.0})


def test_early_exit_counts_as_a_converged_orbit():
    # jcurve 115 at 29 m/s, k~ 30, alpha0 52: the apex repeats within 1e-12 m early on
    s, _f, conv = cells_at_speed("jcurve", 115.0, 29.0, [30.0], [52.0], convergence=True)
    assert s[0, 0] == 50
    assert conv[0, 0, 0] == conv[0, 0, 1] <= 1e-12


# ----------------------------------------------------------------- knobs in the kernels
def test_no_compression_bound_has_no_over_compression_fall():
    kw = dict(k_tilde=np.linspace(5, 50, 6), alpha0=np.linspace(40, 70, 7))
    _s, fall = cells_at_speeds("jcurve", 115.0, [10.0, 29.0], **kw)
    assert (fall == int(sl.Fall.OVER_COMPRESSION)).any()
    _s, fall = cells_at_speeds("jcurve", 115.0, [10.0, 29.0], max_compression=None, **kw)
    assert not (fall == int(sl.Fall.OVER_COMPRESSION)).any()


def test_providers_of_two_grids_of_one_size_share_no_map():
    """The shared cache was keyed by the grid's size: a provider on other k~ values of the
    same length got the first one's maps."""
    params = {"jcurve-115": sweep_params(BASE, "jcurve-115")}
    a = np.linspace(40, 60, 5)
    cache = {}
    one = ComputeProvider(params, {}, np.array([10.0, 40.0]), a, {}, cache=cache)
    two = ComputeProvider(params, {}, np.array([20.0, 45.0]), a, {}, cache=cache)
    first, second = one.stable("jcurve-115", 29.0), two.stable("jcurve-115", 29.0)
    alone = ComputeProvider(params, {}, np.array([20.0, 45.0]), a, {}).stable("jcurve-115", 29.0)
    np.testing.assert_array_equal(second, alone)
    assert not np.array_equal(first, second)


def test_provider_knobs_reach_the_kernels():
    params = {"jcurve-115": sweep_params(BASE, "jcurve-115")}
    k, a = np.array([25.0, 40.0]), np.linspace(40, 60, 11)
    knobs = {
        "g": 9.8,
        "max_compression": 0.31,
        "integrator": {"method": "rk4", "dt": 1e-4},
    }
    p = ComputeProvider(params, knobs, k, a, {"jcurve-115": [29.0]})
    got = p.stable("jcurve-115", 29.0)
    steps, _f = cells_at_speed(
        "jcurve",
        115.0,
        29.0,
        k,
        a,
        integrator=sl.Integrator(method="rk4", dt=1e-4),
        g=9.8,
        max_compression=0.31,
    )
    np.testing.assert_array_equal(got, steps == 50)
    assert p.cells[0] == steps.size
    p.stable("jcurve-115", 29.0, rows=[1])  # cached: nothing recomputed
    assert p.cells[0] == steps.size


def _base_store(tmp_path, params, speeds):
    """The study's store of one configuration (its path) at ``speeds``."""
    from springlegs.pipeline.jobs.sweep import sweep_chunk

    sweep_chunk(str(tmp_path / "base.zarr"), params, speeds)
    return str(tmp_path / "base.zarr")


@pytest.mark.parametrize("spelled", [False, True])
@pytest.mark.parametrize("mc", [0.300001, 0.31, 0.95, None])
def test_a_looser_bound_takes_the_other_cells_from_the_store_exactly(tmp_path, mc, spelled):
    """A reading that only loosens the compression bound computes again only the cells that
    fell by over-compression and takes the others from the configuration's store: every
    cell's steps equal computing them all (the bound never changes a step before it is
    crossed; if it did, this would fail). ``spelled``: the other knobs named at the
    study's values, as the readings study's ``as_provider_knobs`` gives them."""
    cfg = copy.deepcopy(BASE)
    cfg["grid"].update(n_k=12, n_alpha=12)
    params = {"jcurve-115": sweep_params(cfg, "jcurve-115")}
    g = sl.Grid(**cfg["grid"])
    speeds = [8.0, 29.0]
    base = {"jcurve-115": _base_store(tmp_path, params["jcurve-115"], speeds)}
    stored = read_store(base["jcurve-115"])
    fell = stored.fall.values == int(sl.Fall.OVER_COMPRESSION)
    assert fell.any() and not fell.all()
    knobs = {"max_compression": mc}
    if spelled:
        integ = {"method": "dop853", **cfg["integrator"]}
        knobs.update(integrator=integ, g=9.81, stability={"rule": "survive"})
    full = ComputeProvider(params, knobs, g.k_tilde, g.alpha0, {})
    part = ComputeProvider(params, knobs, g.k_tilde, g.alpha0, {}, base=base)
    for v in speeds:
        np.testing.assert_array_equal(part.stable("jcurve-115", v), full.stable("jcurve-115", v))
        for key, got in full._cache.items():
            if key != "__cells__" and key[4] == v:  # (name, knobs, n_k, n_alpha, v0, reused, row)
                reused = part._cache[key[:5] + (True,) + key[6:]]
                np.testing.assert_array_equal(reused[0], got[0])
    assert part.cells[0] == fell.sum() < full.cells[0] == fell.size
    # the looser bound changed some of the cells it computed again
    steps, _f = cells_at_speeds("jcurve", 115.0, speeds, g.k_tilde, g.alpha0, max_compression=mc)
    assert (steps[fell] != stored.steps.values[fell]).any() or mc == 0.300001


@pytest.mark.parametrize(
    "knobs",
    [
        {"max_compression": 0.29},  # tighter: cells that passed may now fall
        {"max_compression": 0.95, "integrator": {"rtol": 1e-9, "atol": 1e-10}},
        {"max_compression": 0.95, "g": 9.8},
        {"max_compression": 0.95, "stability": {"rule": "period1", "tol": 1e-3}},
    ],
)
def test_other_knobs_compute_every_cell(tmp_path, knobs):
    cfg = copy.deepcopy(BASE)
    cfg["grid"].update(n_k=4, n_alpha=4)
    params = {"jcurve-115": sweep_params(cfg, "jcurve-115")}
    g = sl.Grid(**cfg["grid"])
    base = {"jcurve-115": _base_store(tmp_path, params["jcurve-115"], [29.0])}
    p = ComputeProvider(params, knobs, g.k_tilde, g.alpha0, {}, base=base)
    p.stable("jcurve-115", 29.0)
    assert p.cells[0] == g.k_tilde.size * g.alpha0.size


def test_todays_reading_measures_what_the_study_computes():
    """A cheap slice of the real study: C8 (stable cells at 29 m/s) under today's reading
    equals the count of the sweep's own cells at 29 m/s."""
    s = section()
    params = {n: sweep_params(BASE, n) for n in BASE["configurations"]}
    reg = {"C8": REGISTRY["C8"]}
    tol = {"C8": {n: 3.0 for n in reg["C8"]["published"]}}
    ctx = M.Context(reg, params, [29.0], BASE["grid"], {}, tol)
    knobs = M.as_provider_knobs(s, s["today"])
    doc = M.measure_reading(ctx, "today", s["today"], knobs, BASE["grid"]["n_k"], {})
    g = sl.Grid(**BASE["grid"])
    area = M.metrics_area(g)
    for name in reg["C8"]["published"]:
        steps, _f = cells_at_speed(
            params[name]["model"], params[name]["beta0"], 29.0, g.k_tilde, g.alpha0
        )
        n = int((steps == 50).sum())
        c = doc["claims"]["C8"][name]
        assert c["measured"] == n
        assert c["gridfree"] == pytest.approx(n * area)
        pub = reg["C8"]["published"][name]
        want = "reproduced" if n == pub else ("not reproduced" if abs(n - pub) > 3 else None)
        if want:
            assert c["verdict"].startswith(want[:7])


def test_a_count_on_another_grid_is_judged_only_in_grid_free_units():
    """C8 counts cells of the paper's 64 x 64 grid. A study on a 6 x 6 grid: today's
    reading (its own grid) does not evaluate it, as the report does not; a refined
    reading (11 x 11) compares the stable area with the published count times the
    paper's cell area, not the study's (16 x 0.756, not 16 x 120 deg x k~)."""
    s = section()
    cfg = copy.deepcopy(BASE)
    cfg["grid"].update(n_k=6, n_alpha=6)
    params = {"slip": sweep_params(cfg, "slip")}
    reg = {"C8": {**REGISTRY["C8"], "published": {"slip": REGISTRY["C8"]["published"]["slip"]}}}
    ctx = M.Context(reg, params, [29.0], cfg["grid"], {}, {})
    knobs = M.as_provider_knobs(s, s["today"])
    today = M.measure_reading(ctx, "today", s["today"], knobs, 6, {})["claims"]["C8"]["slip"]
    assert today["verdict"] == "not evaluated" and today["measured"] is None
    fine = M.measure_reading(ctx, "grid=11", s["today"], knobs, 11, {})["claims"]["C8"]["slip"]
    g = sl.Grid(**{**cfg["grid"], "n_k": 11, "n_alpha": 11})
    steps, _f = cells_at_speed("slip", None, 29.0, g.k_tilde, g.alpha0)
    n = int((steps == 50).sum())
    assert fine["measured"] == n and fine["gridfree"] == pytest.approx(n * M.metrics_area(g))
    paper = M.metrics_area(sl.Grid(**REGISTRY["C8"]["grid"]))
    assert paper == pytest.approx((50 / 63) * (60 / 63))
    assert fine["published_gridfree"] == pytest.approx(REGISTRY["C8"]["published"]["slip"] * paper)
    assert fine["verdict"] != "not evaluated"


# ----------------------------------------------------------------- the summary
def _reading(name, design, knobs, c1, c2):
    def rec(v, pub):
        ok = v == pub
        return {
            "measured": v,
            "gridfree": v,
            "published_gridfree": pub,
            "verdict": "reproduced" if ok else "not reproduced",
            "distance": abs(v - pub),
        }

    return {
        "name": name,
        "design": design,
        "knobs": knobs,
        "claims": {"C4": {"a": rec(c1, 40.0)}, "C8": {"a": rec(c2, 10.0)}},
    }


def test_summary_counts_sensitivity_and_findings():
    today = {"max_compression": 0.3, "stability": "s", "integrator": "i", "g": 9.81, "grid": 64}
    rs = [
        _reading("today", "one-at-a-time", today, 40.0, 12.0),
        _reading("g=9.8", "one-at-a-time", {**today, "g": 9.8}, 40.0, 11.0),
        _reading("mc=0.31", "one-at-a-time", {**today, "max_compression": 0.31}, 42.0, 12.0),
        _reading("both", "factorial", {**today, "g": 9.8, "max_compression": 0.31}, 41.0, 10.0),
    ]
    reg = {"C4": {"kind": "highest_speed"}, "C8": {"kind": "stable_cells"}}
    s = S.summarize(rs, reg)
    assert s["claims"]["C4"]["reproduced"] == 2 and s["claims"]["C4"]["of"] == 4
    assert s["claims"]["C4"]["sensitive_to"] == ["max_compression"]
    assert s["claims"]["C8"]["sensitive_to"] == ["g"]
    assert s["claims"]["C8"]["reproduced_by"] == ["both"]
    assert s["all_quantitative"]["any_reading"] is False
    assert s["all_quantitative"]["closest"] in ("g=9.8", "today", "both")
    # no reading reproduces C8 when "both" misses too: the closest value is reported
    rs[3]["claims"]["C8"]["a"].update(verdict="not reproduced", gridfree=10.5, distance=0.5)
    s = S.summarize(rs, reg)
    assert s["claims"]["C8"]["reproduced_by"] == []
    assert s["claims"]["C8"]["closest"]["reading"] == "both"
    assert s["claims"]["C8"]["closest"]["values"]["a"]["measured"] == 10.5


def test_a_claim_no_reading_evaluates_is_reported_as_such_not_by_a_closest_value(
    tmp_path, monkeypatch
):
    """A study of its own to 20 m/s in steps of 5 on a 6 x 6 grid: C4's legs are stable at
    its top (censored against 92 and 40 m/s) and C8 is counted at 29 m/s, which it does not
    sweep, under every reading. The summary said "no reading reproduces it; closest: g=9.8"
    (the first name among readings that judged nothing) and the resolution table "none"
    for C8's count; now each names why, and C4's values are marked as not judged."""
    from paper_checks.readings.render import report_md

    s = section()
    cfg = copy.deepcopy(BASE)
    cfg["grid"].update(n_k=6, n_alpha=6)
    names = ["jcurve-115", "jcurve-165"]
    params = {n: sweep_params(cfg, n) for n in names}
    reg = {"C4": REGISTRY["C4"], "C8": {**REGISTRY["C8"], "published": {"jcurve-115": 247}}}
    speeds = [5.0, 10.0, 15.0, 20.0]
    g = sl.Grid(**cfg["grid"])
    per_speed = {}  # the study's own per-speed counts, where the walks start
    for n in names:
        steps, _f = cells_at_speeds("jcurve", params[n]["beta0"], speeds, g.k_tilde, g.alpha0)
        per_speed[n] = tmp_path / f"{n}.csv"
        counts = [int((st == 50).sum()) for st in steps]
        rows = [f"{v:g},{c}" for v, c in zip(speeds, counts, strict=True)]
        per_speed[n].write_text("\n".join(["v0,stable_cells", *rows]) + "\n")
    ctx = M.Context(reg, params, speeds, cfg["grid"], per_speed, {})
    docs = []
    for name, r in (
        ("today", s["today"]),
        ("g=9.8", {**s["today"], "g": 9.8}),
        ("grid=11", {**s["today"], "grid": 11}),
    ):
        n = None if r["grid"] == s["today"]["grid"] else int(r["grid"])
        doc = M.measure_reading(ctx, name, r, M.as_provider_knobs(s, r), n, {})
        docs.append({**doc, "design": "one-at-a-time"})
    for d in docs:
        assert {x["verdict"] for c in d["claims"].values() for x in c.values()} == {"not evaluated"}
    c4 = docs[0]["claims"]["C4"]
    assert c4["jcurve-115"]["measured"] == 20.0  # stable at the sweep's top
    assert c4["jcurve-115"]["why"].startswith("stable at the sweep's top, 20 m/s")
    assert c4["jcurve-115"]["bound"] == "at least"  # the leg may run faster
    summary = S.summarize(docs, reg)
    assert summary["claims"]["C4"]["not_evaluated"] == (
        f"jcurve-115: {c4['jcurve-115']['why']}; jcurve-165: {c4['jcurve-165']['why']}"
    )
    assert "closest" not in summary["claims"]["C4"]
    why8 = summary["claims"]["C8"]["not_evaluated"]
    assert why8.startswith("counted on this run's grid (6 k~ rows")
    assert summary["all_quantitative"]["not_evaluated"] == ["C4", "C8"]
    assert summary["all_quantitative"]["missing"] == []
    res = S.resolution(docs, reg)
    assert res["C4"]["jcurve-115"]["values"] == {"64": 20.0, "11": 20.0}
    assert res["C4"]["jcurve-115"]["not_judged"] == ["11", "64"]  # in grid order
    assert res["C4"]["jcurve-115"]["bounds"] == {"11": "at least", "64": "at least"}
    assert "bounds" not in res["C8"]["jcurve-115"]
    assert res["C8"]["jcurve-115"]["values"] == {"64": None, "11": None}
    md = report_md(summary, res, {**s, "chunks": 0}, reg, [])
    assert (
        f"| C8 | not evaluated | 0 of 3 | nothing | not evaluated under any reading: {why8} |" in md
    )
    assert "reproduces 0 of them (not evaluated: C4, C8)." in md
    assert "| C4 | jcurve-115 | m/s | ≥ 20 † | ≥ 20 † | 92 |" in md
    assert "| C8 | jcurve-115 | deg x k~ (area) | not evaluated | not evaluated |" in md
    assert "† not judged: the study's speeds leave the value open or censor it" in md
    # the resolution figure: C8's panels say so, C4's values are hollow, the key says why
    import json

    from springlegs.pipeline import figures

    drawn = {}
    monkeypatch.setattr(figures, "_save", lambda fig, out: drawn.setdefault("fig", fig))
    (tmp_path / "s.json").write_text(json.dumps({"resolution": res}))
    figures.plot_resolution(str(tmp_path / "s.json"), "r.pdf")
    axes = {ax.get_title(): ax for ax in drawn["fig"].axes if ax.get_title()}
    note = "not evaluated at any grid\n(the replication report says why)"
    assert [t.get_text() for t in axes["C8 jcurve-115"].texts] == [note]
    assert len(axes["C4 jcurve-115"].texts) == 0
    hollow = [ln for ln in axes["C4 jcurve-115"].lines if ln.get_markerfacecolor() == "white"]
    assert [list(ln.get_xdata()) for ln in hollow] == [[0, 1]]
    up = [ln for ln in axes["C4 jcurve-115"].lines if ln.get_marker() == "^"]
    assert [list(ln.get_xdata()) for ln in up] == [[0], [1]]  # at least this, both grids
    assert not [ln for ln in axes["C8 jcurve-115"].lines if ln.get_marker() == "^"]
    (key,) = drawn["fig"].legends
    assert [t.get_text() for t in key.get_texts()[-2:]] == [
        "not judged (the speeds leave it open or censor it)",
        "at least this: the sweep's top",
    ]


def test_verdict_is_the_reports_rule():
    assert verdict(5.0, 5.0, 0.0, 0.0) == "reproduced"
    assert verdict(5.004, 5.0, 0.005, 0.5) == "reproduced"
    assert verdict(5.3, 5.0, 0.005, 0.5) == "reproduced within tolerance"
    assert verdict(5.6, 5.0, 0.005, 0.5) == "not reproduced"
    assert verdict(None, 5.0, 0.0, 1.0) == "not reproduced"
    assert verdict([1.0, 2.0], [1.0, 2.0], 0.0, 0.0) == "reproduced"


# ----------------------------------------------------------------- the workflow
def test_snakemake_readings_on_the_smoke_study(smoke_workflow, tmp_path):
    """`snakemake readings` on the smoke study: today's reading measures what checks.json
    measured from the full sweeps (so computing only what each claim needs changes
    nothing), every output is there and consistent, and the same readings in other
    shares give the same matrix, summary and report section byte for byte."""
    import csv
    import json
    import re

    from workflow import snakemake

    w = smoke_workflow
    snakemake(
        w.workdir,
        w.config,
        "-j2",
        "-q",
        "--",
        "readings",
        snakefile=w.repo / "Snakefile",
        env=w.env,
    )
    res = w.workdir / "results"
    checks = json.loads((res / "report/checks.json").read_text())
    oat = json.loads((res / "readings/one-at-a-time.json").read_text())
    today = next(r for r in oat["readings"] if r["name"] == "today")
    evaluated = 0
    assert set(today["claims"]) == set(REGISTRY)  # every claim of the registry
    for cid, c in today["claims"].items():
        if checks[cid]["verdict"] == "not evaluated":
            assert all(x["verdict"] == "not evaluated" for x in c.values()), cid
            continue
        evaluated += 1
        if REGISTRY[cid]["kind"] in QUANTITATIVE:
            for name, x in c.items():
                assert x["measured"] == checks[cid]["measured"][name], (cid, name)
                assert x["verdict"] == checks[cid]["verdict_per_configuration"][name], (cid, name)
        else:
            assert c["all"]["measured"] == checks[cid]["measured"], cid
            assert c["all"]["verdict"] == checks[cid]["verdict"], cid
    # the smoke study evaluates 6 of 19 (C5, Q1, Q2, Q7-Q9): its 8-point grid has no node
    # at C1-C3's k~ and is not C6-C10's, C4 is censored by its 10 m/s top, the rest need
    # speeds it does not sweep (Q4: every whole speed of 7-40 m/s; it sweeps 5-10)
    # (tests/test_claims_on_outputs.py measures all 19 at the smoke study's coordinates)
    assert evaluated == 6
    sec = D.check_readings(w.study)
    n_oat = 1 + sum(len(D.knob_values(sec, k)) - 1 for k in D.KNOBS)
    summary = json.loads((res / "readings/summary.json").read_text())
    assert summary["one_at_a_time"] == n_oat
    moving = oat["moving_knobs"]
    assert summary["factorial"] == len(D.factorial(sec, moving))
    with open(res / "readings/matrix.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    per_reading = sum(len(c) for c in today["claims"].values())
    assert len(rows) == summary["readings"] * per_reading
    md = (res / "readings/readings.md").read_text()
    for cid in today["claims"]:
        assert f"| {cid} | " in md
    for f in ("readings", "resolution"):
        assert (res / f"figures/{f}.pdf").stat().st_size > 10_000
    # readings.chunks is a job layout: the factorial's readings dealt into three shares,
    # last first, give the same files (the shares' order once decided the matrix's)
    from paper_checks.readings.render import write_matrix

    docs = [json.loads(p.read_text()) for p in sorted((res / "readings/factorial").glob("*"))]
    assert len(docs) == sec["chunks"] > 1
    got = [r for d in docs for r in d["readings"]][::-1]
    paths = []
    for i in range(3):
        paths.append(tmp_path / f"share{i}.json")
        paths[-1].write_text(json.dumps({"readings": got[i::3]}))
    out = [tmp_path / f for f in ("matrix.csv", "summary.json", "readings.md")]
    registry = yaml.safe_load((w.repo / "paper_checks" / "claims.yaml").read_text())
    write_matrix(res / "readings/one-at-a-time.json", paths, registry, sec, *out)
    for f in out:
        assert f.read_bytes() == (res / "readings" / f.name).read_bytes(), f.name
    n = len(got)
    assert n == summary["factorial"] >= 2
    paths[0].write_text(json.dumps({"readings": got[1:]}))  # a reading lost
    with pytest.raises(ValueError, match=f"shares hold {n - 1} readings, the design {n}"):
        write_matrix(res / "readings/one-at-a-time.json", paths[:1], registry, sec, *out)
    paths[0].write_text(json.dumps({"readings": [got[0], *got[:-1]]}))  # one twice, one lost
    with pytest.raises(ValueError, match=f"design {n}; held twice: {re.escape(got[0]['name'])}"):
        write_matrix(res / "readings/one-at-a-time.json", paths[:1], registry, sec, *out)
    # and Snakemake reruns a job whose params change: re-splitting the factorial reruns its
    # shares and what reads them, never the one-at-a-time set (5 minutes at the paper's size)
    from workflow import dry_run_jobs

    cfg = yaml.safe_load(Path(w.config).read_text())
    cfg["readings"]["chunks"] = sec["chunks"] + 1
    resplit = tmp_path / "resplit.yaml"
    resplit.write_text(yaml.safe_dump(cfg, sort_keys=False))
    r = snakemake(w.workdir, resplit, "-n", "--quiet", "rules", "--", "readings",
                  snakefile=w.repo / "Snakefile", env=w.env)  # fmt: skip
    assert dry_run_jobs(r.stdout + r.stderr) == {
        "readings_factorial": sec["chunks"] + 1,
        "readings_matrix": 1,
        "plot_readings": 1,
        "readings": 1,
    }


def test_a_store_without_a_probed_speed_is_a_store_error_naming_it(tmp_path):
    from springlegs.store import StoreError

    cfg = copy.deepcopy(BASE)
    cfg["grid"].update(n_k=4, n_alpha=4)
    params = {"jcurve-115": sweep_params(cfg, "jcurve-115")}
    g = sl.Grid(**cfg["grid"])
    base = {"jcurve-115": _base_store(tmp_path, params["jcurve-115"], [29.0])}
    p = ComputeProvider(params, {"max_compression": 0.31}, g.k_tilde, g.alpha0, {}, base=base)
    with pytest.raises(StoreError, match=r"no sweep at v0 = 31 m/s, which the claims probe"):
        p.stable("jcurve-115", 31.0)


def test_the_default_runs_readings_are_one_knob_at_a_time_in_the_readings_terms():
    """readings.noise and readings.explain (what check_claims computes) name knob values as
    the readings study does; each value is one reading, the rest at today's (the study's
    own), and a value equal to today's is today's reading, left out."""
    cfg = copy.deepcopy(BASE)
    cfg["readings"]["noise"] = {
        "max_compression": [0.299999, cfg["max_compression"]],
        "integrator": {
            "again": {"method": "dop853", **cfg["integrator"]},  # today's: left out
            "tight": {"method": "dop853", "rtol": 1e-12, "atol": 1e-13},
        },
        "g": [9.81, 9.8],
    }
    got = D.group_readings(cfg, "noise")
    assert [(r["name"], r["slug"], r["knobs"], r["provider"]) for r in got] == [
        ("max_compression=0.299999", "max-compression-0.299999", {"max_compression": 0.299999},
         {"max_compression": 0.299999}),
        ("integrator=tight", "integrator-tight", {"integrator": "tight"},
         {"integrator": {"method": "dop853", "rtol": 1e-12, "atol": 1e-13}}),
        ("g=9.8", "g-9.8", {"g": 9.8}, {"g": 9.8}),
    ]  # fmt: skip
    explain = D.group_readings(BASE, "explain")
    assert [r["provider"] for r in explain] == [
        {"max_compression": 0.31},
        {"max_compression": None},  # none: no bound, as everywhere
        {"integrator": {"method": "dop853", "rtol": 1e-6, "atol": 1e-8}},
    ]
    del cfg["readings"]
    assert D.group_readings(cfg, "noise") == []  # no readings section: rounding only

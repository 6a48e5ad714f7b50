"""The spring search (`snakemake optimize`, springlegs.pipeline.optimize): designs, exact
objectives, a seeded study the same for any timing of its workers, a killed worker, bad
input."""

import copy
import json
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from springlegs import metrics
from springlegs.objectives import leg_objectives
from springlegs.pipeline import config as study
from springlegs.pipeline import optimize as opt
from springlegs.pipeline.jobs.design import design_row, edge_bound
from springlegs.pipeline.jobs.optimize import TABLE_ROWS, bounds
from springlegs.simulate import sweep_cells
from springlegs.springs import Spring
from workflow import ROOT, repo_env, snakemake, tool

SMOKE = study.load_yaml(ROOT / "config" / "smoke.yaml")


def search_config(storage: str = "sqlite:////tmp/unused.db", **optimize) -> dict:
    """The smoke study on more speeds (so the three objectives differ between springs)
    with a small search."""
    c = copy.deepcopy(SMOKE)
    c["speeds"] = {"start": 1, "stop": 29, "step": 4}  # 1 m/s: a speed range ending at 5 is exact
    c["figures"]["fig6_speeds"] = [5, 9, 13]
    c["optimize"] = {**c["optimize"], "v0": 9, "storage": storage, **optimize}
    return c


def _complete(cfg):
    return opt.complete_trials(cfg, opt.settings(cfg))


# -- designs ------------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4), st.floats(100, 175))
def test_every_draw_is_a_monotone_spring_through_the_ends(dy, beta0):
    s = opt.settings(search_config("sqlite:////tmp/unused.db"))
    params = {"beta0": beta0} | {f"dy{i + 1}": v for i, v in enumerate(dy)}
    c = opt.design_of(params, s)
    pts = c["spring"]["points"]
    assert pts[0] == [0.0, 0.0] and pts[-1] == [1.0, 1.0]
    assert [p[0] for p in pts[1:-1]] == s["interior_x"]
    ys = [p[1] for p in pts]
    assert all(a <= b for a, b in zip(ys, ys[1:], strict=False))
    curve = Spring(tuple(map(tuple, pts)), "pchip")  # the library's own checks, the curve's too
    x = np.linspace(0, 1, 401)
    assert np.all(np.diff(curve(x)) >= -1e-12)


def test_a_design_pastes_into_a_configuration_and_the_cli():
    from springlegs.pipeline.jobs.optimize import spring_points_text
    from springlegs.springs import parse_points

    s = opt.settings(search_config("sqlite:////tmp/unused.db"))
    c = opt.design_of({"beta0": 131.0, "dy1": 0.1, "dy2": 0.3, "dy3": 0.2, "dy4": 0.7}, s)
    text = spring_points_text(c["spring"]["points"])
    assert [list(p) for p in parse_points(text)] == c["spring"]["points"]  # exact floats
    cfg = copy.deepcopy(SMOKE)
    cfg["configurations"]["found"] = json.loads(json.dumps(c))
    study.validate(cfg, root=ROOT)


# -- objectives: exact, as the full sweep's metrics ----------------------------------------


LEGS = [
    {"model": "jcurve", "beta0": 115},
    {"model": "constant", "beta0": 165},
    {"model": "slip"},
    {
        "model": "segmented",
        "beta0": 140,
        "spring": {"points": [[0, 0], [0.3, 0.05], [0.6, 0.3], [1, 1]], "interpolation": "pchip"},
    },
]


@pytest.mark.parametrize("leg", LEGS, ids=lambda c: f"{c['model']}-{c.get('beta0', '')}")
def test_objectives_are_the_full_sweeps_metrics(leg, tmp_path):
    """The objectives from the cells they need equal the design table's values from the
    whole sweep's metrics (every speed, every cell)."""
    cfg = search_config("sqlite:////tmp/unused.db")
    s = opt.settings(cfg)
    p = study.leg_sweep_params(cfg, leg)
    v = study.speeds(cfg)
    steps, _ = sweep_cells(p, v)
    import xarray as xr

    g = p["grid"]
    ds = xr.Dataset(
        {"steps": (("v0", "k_tilde", "alpha0"), steps)},
        coords={
            "v0": v,
            "k_tilde": np.linspace(g["k_min"], g["k_max"], g["n_k"]),
            "alpha0": np.linspace(g["alpha_min"], g["alpha_max"], g["n_alpha"]),
        },
        attrs={"max_steps": p["max_steps"]},
    )
    metrics.write_csv(metrics.per_speed(ds), tmp_path / "s.csv")
    metrics.write_csv(metrics.per_k_tilde(ds), tmp_path / "k.csv")
    row = design_row(
        {"leg": "x", "beta0": 0, "name": "x"},
        tmp_path / "s.csv",
        tmp_path / "k.csv",
        s["k_tilde"],
        s["v0"],
    )
    got, bounded = leg_objectives(p, v, s["k_tilde"], s["v0"])
    assert got == {
        "speed_range": np.nan_to_num(row["range_high"] - row["range_low"]),
        "highest_speed": np.nan_to_num(row["v_highest"]),
        "stable_cells": row["stable_cells"],
    }
    # and the same on one thread: a trial is a pure function of its parameters
    assert leg_objectives(p, v, s["k_tilde"], s["v0"], threads=1) == (got, bounded)
    # the highest speed alone reads no row: any k_tilde, on the grid or off, gives it
    for k in (0.0, 40.0, 50.0):
        assert leg_objectives(p, v, k, s["v0"], ("highest_speed",))[0] == {
            "highest_speed": got["highest_speed"]
        }


# -- the study: seeded, shared, resumable ----------------------------------------------------


def test_one_seeded_worker_gives_the_same_study_run_to_run(tmp_path):
    runs = []
    for i in range(2):
        cfg = search_config(f"sqlite:///{tmp_path}/{i}.db", trials=8, workers=1, round_size=50)
        opt.create_study(cfg)
        rec = opt.run_worker(cfg, 0, 0, progress=False)
        assert rec["ran"] == rec["slots"] == list(range(8))
        runs.append([(r["params"], r["values"]) for r in _complete(cfg)])
    assert runs[0] == runs[1]
    assert len({json.dumps(p) for p, _ in runs[0]}) == 8  # eight different draws


def test_the_default_one_worker_search_is_the_same_bytes_run_to_run(tmp_path):
    """`snakemake -j2 optimize` with one worker (the default config's layout), twice from
    scratch: the worker runs its maps on both cores, and the tables, findings and figure are
    byte-identical."""
    outs = []
    for i in range(2):
        wd = tmp_path / f"run{i}"
        wd.mkdir()
        cfg = wd / "search.yaml"
        search = search_config("sqlite:///results/optimize/search.db", trials=6, workers=1)
        cfg.write_text(yaml.safe_dump(search))
        snakemake(wd, cfg, "-j2", "optimize", "-q", env=repo_env(ROOT))
        record = json.loads((wd / "results" / "optimize" / "workers" / "0-0.json").read_text())
        assert record["threads"] == 2 and record["slots"] == list(range(6))
        outs.append(
            [
                (wd / "results" / rel).read_bytes()
                for rel in (
                    *(f"optimize/{t}.csv" for t in ("trials", "pareto", "references")),
                    "optimize/optimize.md",
                    "figures/optimize.pdf",
                )
            ]
        )
    assert outs[0] == outs[1]
    assert b"holds" in outs[0][3]  # the findings, written


def _run_all(cfg, order=lambda jobs: jobs):
    """Every job of the search in process, round by round, each round's jobs in
    ``order``; returns the trials (slot, params, values)."""
    s = opt.settings(cfg)
    opt.create_study(cfg)
    jobs = study.search_jobs(s)
    for r in sorted({r for r, _, _ in jobs}):
        for _, w, _ in order([j for j in jobs if j[0] == r]):
            opt.run_worker(cfg, r, w, progress=False)
    return [(r["trial"], r["params"], r["values"]) for r in _complete(cfg)]


def test_a_rerun_with_more_trials_continues_as_a_search_never_stopped(tmp_path):
    """5 trials, then 9 in a rerun (the first five kept, nothing redone), equal a search
    of 9 from scratch: a draw depends on its slot and history, not on the runs."""
    cfg = search_config(f"sqlite:///{tmp_path}/s.db", trials=5, workers=1, round_size=50)
    first = _run_all(cfg)
    assert opt.run_worker(cfg, 0, 0, progress=False)["ran"] == []  # nothing left to do
    cfg["optimize"]["trials"] = 9
    assert opt.run_worker(cfg, 0, 0, progress=False)["ran"] == [5, 6, 7, 8]
    rows = _run_all(cfg)
    assert rows[:5] == first and [r[0] for r in rows] == list(range(9))
    assert len({json.dumps(r[1]) for r in rows}) == 9
    once = search_config(f"sqlite:///{tmp_path}/once.db", trials=9, workers=1, round_size=3)
    assert _run_all(once) == rows


def test_one_worker_draws_the_same_in_any_rounds(tmp_path):
    """With one worker a slot's history is every slot before it: rounds of 3 (three jobs)
    give the search of one round, and the study is the same (one name)."""
    one = search_config(f"sqlite:///{tmp_path}/a.db", trials=7, workers=1, round_size=50)
    three = search_config(f"sqlite:///{tmp_path}/b.db", trials=7, workers=1, round_size=3)
    assert len(study.search_jobs(three["optimize"])) == 3
    assert opt.study_name(one, opt.settings(one)) == opt.study_name(three, opt.settings(three))
    assert _run_all(one) == _run_all(three)


def test_the_history_is_fixed_by_slots():
    """Round r sees every slot before it and its worker's own earlier slots of the round."""
    s = {"trials": 10, "round_size": 4, "workers": 2}
    assert study.search_jobs({"trials": 10, "workers": 2, "round_size": 4}) == [
        (0, 0, [0, 2]), (0, 1, [1, 3]), (1, 0, [4, 6]), (1, 1, [5, 7]), (2, 0, [8]), (2, 1, [9])
    ]  # fmt: skip
    assert [opt.history(k, s) for k in (0, 1, 3, 4, 6, 7, 9)] == [
        [], [], [1], [0, 1, 2, 3], [0, 1, 2, 3, 4], [0, 1, 2, 3, 5], [0, 1, 2, 3, 4, 5, 6, 7]
    ]  # fmt: skip
    assert opt.history(5, {"trials": 10, "round_size": 4, "workers": 1}) == [0, 1, 2, 3, 4]
    # without round_size: rounds of 50
    jobs = study.search_jobs({"trials": 120, "workers": 1})
    assert [(r, w, len(k)) for r, w, k in jobs] == [(0, 0, 50), (1, 0, 50), (2, 0, 20)]


def _worker_process(cfg, round_, worker, tmp_path):
    path = tmp_path / f"cfg-{round_}-{worker}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    code = (
        "import sys; from springlegs.pipeline import config, optimize as o;"
        "o.run_worker(config.load_yaml(sys.argv[1]), *map(int, sys.argv[2:]), progress=False)"
    )
    return subprocess.Popen(
        [sys.executable, "-c", code, str(path), str(round_), str(worker)],
        env=repo_env(ROOT),
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.parametrize("storage", ["sqlite", "journal"])
def test_two_workers_give_the_same_search_however_they_interleave(tmp_path, storage):
    """Two workers in rounds of 4: side by side as processes on one storage, one after
    the other, and in the other order, the same trials, exactly those asked for, each run
    by its round's worker. (Before, each worker was seeded by the trials complete when it
    started and drew from whatever the storage held: the two orders gave other trials in
    all 9 slots.)"""

    def spec(i):
        return f"sqlite:///{tmp_path}/{i}.db" if storage == "sqlite" else f"journal:{tmp_path}/{i}"

    cfg = search_config(spec(0), trials=9, workers=2, round_size=4)
    opt.create_study(cfg)
    for r in range(3):
        procs = [_worker_process(cfg, r, w, tmp_path) for w in (0, 1) if r < 2 or w == 0]
        for p in procs:
            assert p.wait(timeout=300) == 0, p.stderr.read()
    side_by_side = [(r["trial"], r["params"], r["values"]) for r in _complete(cfg)]
    rows = _complete(cfg)
    assert [r["trial"] for r in rows] == list(range(9))
    assert [(r["round"], r["worker"]) for r in rows] == [
        (0, 0), (0, 1), (0, 0), (0, 1), (1, 0), (1, 1), (1, 0), (1, 1), (2, 0)
    ]  # fmt: skip
    assert len({json.dumps(r["params"]) for r in rows}) == 9
    in_order = _run_all(search_config(spec(1), trials=9, workers=2, round_size=4))
    reversed_ = _run_all(search_config(spec(2), trials=9, workers=2, round_size=4), reversed)
    assert side_by_side == in_order == reversed_
    # another layout is another search, with its own study
    other = search_config(spec(3), trials=9, workers=2, round_size=3)
    assert opt.study_name(other, opt.settings(other)) != opt.study_name(cfg, opt.settings(cfg))


def test_a_round_before_its_history_is_refused(tmp_path):
    """A job whose history is not in the storage (its round's jobs not run, or the storage
    removed under their records) says which slots are missing and runs nothing."""
    cfg = search_config(f"sqlite:///{tmp_path}/s.db", trials=6, workers=2, round_size=2)
    opt.create_study(cfg)
    missing = r"slot 2.s history has no complete trial of slot\(s\) \[0, 1\] .* before round 1"
    with pytest.raises(RuntimeError, match=missing):
        opt.run_worker(cfg, 1, 0, progress=False)
    assert _complete(cfg) == []


def _slow_search(spec: str, **optimize) -> dict:
    """A search on a finer grid, its study made: a trial lasts about ten polls of
    :func:`_kill_mid_search` on sqlite, so the poll stops a worker between trials' ends."""
    cfg = search_config(spec, **optimize)
    cfg["grid"] |= {"n_k": 97, "n_alpha": 97}
    cfg["optimize"]["k_tilde"] = 50 * 84 / 96
    opt.create_study(cfg)
    return cfg


def _kill_mid_search(cfg, tmp_path, after: int) -> int:
    """Start worker 0 of round 0 as a process and SIGKILL it once ``after`` trials are
    complete in the storage (while the next one computes); returns the trials complete
    then."""
    s = opt.settings(cfg)
    p = _worker_process(cfg, 0, 0, tmp_path)
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None:
        if len(_complete(cfg)) >= after:
            p.send_signal(signal.SIGKILL)
            break
        time.sleep(0.02)
    p.wait()
    assert p.returncode == -signal.SIGKILL, "the worker ended before it was killed"
    return len(opt.complete_trials(cfg, s))


@pytest.mark.parametrize("storage", ["sqlite", "journal"])
def test_a_killed_worker_leaves_complete_trials_only_and_its_rerun_ends_the_same(tmp_path, storage):
    """A worker killed mid-search leaves its finished trials and nothing else (a trial is
    stored once complete); its rerun runs the rest, and the search equals one never
    killed."""
    import optuna
    from optuna.trial import TrialState

    def spec(i):
        return f"sqlite:///{tmp_path}/{i}.db" if storage == "sqlite" else f"journal:{tmp_path}/{i}"

    cfg = _slow_search(spec(0), trials=4, workers=1)
    kept = _kill_mid_search(cfg, tmp_path, after=2)
    assert 2 <= kept < 4
    name = opt.study_name(cfg, opt.settings(cfg))
    ts = optuna.load_study(study_name=name, storage=opt.open_storage(spec(0))).trials
    assert {t.state for t in ts} == {TrialState.COMPLETE} and len(ts) == kept
    assert opt.run_worker(cfg, 0, 0, progress=False)["ran"] == list(range(kept, 4))
    whole = _slow_search(spec(1), trials=4, workers=1)
    assert _run_all(cfg) == _run_all(whole)


# -- bad input: one line naming the key, before any work ----------------------------------


BAD = [
    ({"beta0": {"low": 170, "high": 110}}, "optimize.beta0"),
    ({"interior_x": [0.5, 0.25]}, "optimize.interior_x"),
    ({"interior_x": []}, "interior_x"),
    ({"objectives": ["fastest"]}, "optimize.objectives"),
    ({"trials": 0}, "optimize.trials"),
    ({"round_size": 0}, "optimize.round_size"),
    ({"storage": f"sqlite:///{__file__}/s.db"}, "optimize.storage"),  # under a file
    ({"storage": "not a url"}, "optimize.storage"),
    ({"v0": 11}, "optimize.v0"),
    ({"k_tilde": 40}, "optimize.k_tilde"),
    ({"speeds": {"start": 29, "stop": 1, "step": 4}}, "optimize.speeds.stop"),
    ({"speeds": {"start": 1, "stop": 29, "step": 0}}, "optimize.speeds"),
    ({"speeds": {"start": 2, "stop": 30, "step": 4}}, "optimize.v0"),  # 9 is not swept
]


def test_a_search_without_the_speed_range_takes_any_k_tilde():
    """optimize.k_tilde names the speed range's row; a search of other objectives does not
    ask it to be a node of the grid (40 is none; the error above is for speed_range)."""
    cfg = search_config(k_tilde=40, objectives=["highest_speed", "stable_cells"])
    study.validate(cfg, root=ROOT)
    assert opt.settings(cfg)["k_tilde"] == 40


@pytest.mark.parametrize("change,key", BAD, ids=[k + str(i) for i, (_, k) in enumerate(BAD)])
def test_bad_search_input_is_one_line_naming_the_key(change, key):
    cfg = search_config(**change)
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        study.validate(cfg, root=ROOT)
        opt.settings(cfg)


@pytest.mark.parametrize("change,key", [BAD[0], BAD[5]])
def test_snakemake_optimize_refuses_bad_input_before_any_job(tmp_path, change, key):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(search_config(**{"storage": "sqlite:///s.db", **change})))
    r = snakemake(tmp_path, cfg, "-j1", "optimize", check=False)
    out = r.stdout + r.stderr
    # Snakemake's banner, then the one line as it builds the DAG (the search's keys are
    # checked only when it is asked for), no job run
    assert r.returncode != 0 and "Traceback" not in out, out
    assert out.splitlines()[-1].startswith("invalid configuration: config key " + key), out
    assert out.count("invalid configuration") == 1
    assert not (tmp_path / "results").exists() and not (tmp_path / "s.db").exists()


# -- the pipeline: the Pareto designs recomputed as configurations -------------------------


@pytest.fixture(scope="module")
def searched(tmp_path_factory):
    """`snakemake -j2 optimize` on the small search, in a directory of its own."""
    wd = tmp_path_factory.mktemp("search")
    cfg = wd / "search.yaml"
    cfg.write_text(yaml.safe_dump(search_config("sqlite:///results/optimize/search.db")))
    snakemake(wd, cfg, "-j2", "optimize", "-q", env=repo_env(ROOT))
    return wd


def test_more_trials_rerun_only_the_jobs_that_gain_trials(searched, tmp_path):
    """The finished small search (12 trials, two workers in rounds of 6) asked for 15:
    the dry run has the jobs of the new round 2 (trials 12-14), none of rounds 0 and 1
    (their trials and params are unchanged), and the tables and figure again."""
    cfg = tmp_path / "more.yaml"
    more = search_config("sqlite:///results/optimize/search.db")
    more["optimize"]["trials"] = 15
    cfg.write_text(yaml.safe_dump(more))
    r = snakemake(searched, cfg, "-n", "optimize", env=repo_env(ROOT))
    jobs = re.findall(r"wildcards: round=(\d+), worker=(\d+)", r.stdout + r.stderr)
    assert sorted(jobs) == [("2", "0"), ("2", "1")]
    assert "rule optimize_tables:" in r.stdout + r.stderr


def test_the_search_writes_its_tables_and_figure(searched):
    res = searched / "results"
    trials = metrics.read_csv(res / "optimize" / "trials.csv")
    assert [t["trial"] for t in trials] == list(range(12))  # by slot, each once
    # the smoke's two workers in rounds of 6, each trial run by its round's worker
    assert [(t["round"], t["worker"]) for t in trials] == [(k // 6, k % 2) for k in range(12)]
    pareto = metrics.read_csv(res / "optimize" / "pareto.csv")
    objs = opt.settings(search_config("sqlite:///results/optimize/search.db"))["objectives"]
    front = opt.pareto_front([{"values": t, "bounds": bounds(t)} for t in trials], objs)
    assert sorted(p["trial"] for p in pareto) == sorted(t["values"]["trial"] for t in front)
    md = (res / "optimize" / "optimize.md").read_text()
    assert f"holds {len(pareto)} design(s)" in md and "jcurve-115" in md
    refs = metrics.read_csv(res / "optimize" / "references.csv")
    censored = [r["name"] for r in refs if r["role"] == "configuration" and bounds(r)]
    assert "jcurve-115" in censored  # stable at the sweep's top, 29 m/s
    for name in censored:  # never beaten for sure where it is a bound
        assert re.search(rf"- {name} \([^)]*\) is on the front: no trial surely", md), name
    for p in pareto[:TABLE_ROWS]:  # a value the sweep censors is written as a bound
        cells = [f"{'≥ ' if o in bounds(p) else ''}{p[o]:g}" for o in objs]
        assert f"| {p['trial']} | {p['beta0']:g} | {' | '.join(cells)} |" in md
    assert "**The study's configurations against the front**" in md  # a study's own legs too
    import statistics

    b = statistics.median(p["beta0"] for p in pareto)
    assert f"- the Pareto designs: beta0 {min(p['beta0'] for p in pareto):g}" in md
    assert f"(median {b:g})" in md
    for o in objs:  # the best tenth (3 of 12) and every trial tied with the third
        third = sorted((t[o] for t in trials), reverse=True)[2]
        best = [t for t in trials if t[o] >= third]
        soft = sum(all(t[f"y{i}"] <= x for i, x in ((1, 0.25), (2, 0.5), (3, 0.75))) for t in best)
        line = next(ln for ln in md.splitlines() if f"best trials by {o}" in ln)
        assert line.startswith(f"- the {len(best)} best trials by {o}"), line
        assert f"{soft} of {len(best)} on or below the linear spring at every x" in line
    assert (res / "figures" / "optimize.pdf").stat().st_size > 10_000
    # a second run has nothing to do
    r = snakemake(searched, searched / "search.yaml", "-n", "optimize", env=repo_env(ROOT))
    assert "Nothing to be done" in r.stdout + r.stderr


def test_the_best_tenth_by_an_objective_never_splits_a_tie(searched):
    """The search's own trials: the best 3 of 12 by each objective, and with the fourth
    trial's value made equal to the third's (as at the sweep's top, where many trials are
    "at least" the same speed), the fourth is among them too."""
    from springlegs.pipeline.jobs import optimize as jobs

    res = searched / "results" / "optimize"
    cfg = search_config("sqlite:///results/optimize/search.db")
    trials, pareto, refs = (
        metrics.read_csv(res / f"{t}.csv") for t in ("trials", "pareto", "references")
    )
    perturbed = 0
    for o in ("speed_range", "highest_speed", "stable_cells"):
        ranked = sorted(trials, key=lambda t: (-t[o], t["trial"]))
        best, share = jobs.best_trials(trials, o)
        assert share == 3 and best == [t for t in ranked if t[o] >= ranked[2][o]]
        if ranked[3][o] < ranked[2][o]:
            tied = [*ranked[:3], {**ranked[3], o: ranked[2][o]}, *ranked[4:]]
            assert len(jobs.best_trials(tied, o)[0]) == len(best) + 1
            md = jobs.findings(cfg, opt.settings(cfg), tied, pareto, refs)
            n = len(best) + 1
            assert f"- the {n} best trials by {o} (the best 3 and every trial tied with them)" in md
            perturbed += 1
    assert perturbed  # the search's trials have an objective to tie


def test_a_long_front_is_listed_in_part_and_the_front_by_values_named(searched, monkeypatch):
    """The findings list the first TABLE_ROWS designs of a long front, and where bounds keep
    designs on the front, the smaller front the values alone would give."""
    from springlegs.pipeline.jobs import optimize as jobs

    res = searched / "results" / "optimize"
    cfg = search_config("sqlite:///results/optimize/search.db")
    s = opt.settings(cfg)
    tables = [metrics.read_csv(res / f"{t}.csv") for t in ("trials", "pareto", "references")]
    pareto = tables[1]
    monkeypatch.setattr(jobs, "TABLE_ROWS", 2)
    md = jobs.findings(cfg, s, *tables)
    rows = [ln for ln in md.splitlines() if re.match(r"\| \d+ \|", ln)]
    assert len(rows) == min(2, len(pareto)) and rows[0].startswith(f"| {pareto[0]['trial']} |")
    assert (f"(The first 2: all {len(pareto)} are in `pareto.csv`.)" in md) == (len(pareto) > 2)
    by_value = opt.pareto_front([{"values": p, "bounds": ()} for p in pareto], s["objectives"])
    named = f"the front would be {len(by_value)} design(s)" in md
    assert named == (len(by_value) < len(pareto))
    # the front without bounds is the front by the values: nothing more is named
    plain = [{**p, "bounds": ""} for p in pareto if p in [q["values"] for q in by_value]]
    assert "the front would be" not in jobs.findings(cfg, s, tables[0], plain, tables[2])


def test_each_pareto_design_through_the_pipeline_gives_the_searchs_values(searched, tmp_path):
    pareto = metrics.read_csv(searched / "results" / "optimize" / "pareto.csv")
    cfg = search_config("sqlite:///results/optimize/search.db")
    s = opt.settings(cfg)
    found = {f"found-{p['trial']}": json.loads(p["configuration"]) for p in pareto}
    cfg["configurations"] |= found
    del cfg["optimize"]
    # every sweep in one job: the layout is no parameter of a cell (test_robustness)
    cfg |= {"speeds_per_job": 100, "configurations_per_job": len(cfg["configurations"])}
    path = tmp_path / "found.yaml"
    path.write_text(yaml.safe_dump(cfg))
    targets = [f"results/metrics/{n}_per_{w}.csv" for n in found for w in ("speed", "k")]
    snakemake(tmp_path, path, "-j2", *targets, "-q", env=repo_env(ROOT))
    for p in pareto:
        n = f"found-{p['trial']}"
        row = design_row(
            {"leg": n, "beta0": 0, "name": n},
            tmp_path / f"results/metrics/{n}_per_speed.csv",
            tmp_path / f"results/metrics/{n}_per_k.csv",
            s["k_tilde"],
            s["v0"],
        )
        assert p["speed_range"] == np.nan_to_num(row["range_high"] - row["range_low"])
        assert p["highest_speed"] == np.nan_to_num(row["v_highest"])
        assert p["stable_cells"] == row["stable_cells"]
        # a value the sweep censors is a bound by the design map's rule too
        ends = [edge_bound(row, k) for k in ("range_low", "range_high")]
        assert ("speed_range" in bounds(p)) == any(ends)
        assert ("highest_speed" in bounds(p)) == bool(edge_bound(row, "v_highest"))


def test_a_value_at_the_sweeps_edge_is_a_lower_bound():
    """SLIP on 1-29 m/s: its highest stable speed (21) and its speed range in the row (5 to
    17) are values. Cut the sweep at 21 m/s and the same 21 is "at least 21"; start it at 5
    and the range is "at least 12", since the leg may be stable slower."""

    def slip(**speeds):
        cfg = search_config()
        cfg["speeds"] |= speeds
        return opt.evaluate(cfg, opt.settings(cfg), {"model": "slip"})

    values, bounded = slip()
    assert (values["highest_speed"], values["speed_range"], bounded) == (21.0, 12.0, ())
    assert slip(stop=21) == (values, ("highest_speed",))
    assert slip(start=5) == (values, ("speed_range",))


def test_the_searchs_own_speeds_rank_what_the_studys_sweep_censors():
    """optimize.speeds sweeps the search's legs past the study's top: SLIP's "at least 21"
    on a study cut at 21 m/s is the exact 21 on the search's 1-29 m/s, as on a study swept
    that far. The study's own speeds given explicitly are the same study (a storage of the
    default search continues); other speeds are another."""
    cut = search_config()
    cut["speeds"] |= {"stop": 21}
    s = opt.settings(cut)
    assert opt.evaluate(cut, s, {"model": "slip"})[1] == ("highest_speed",)
    own = search_config(speeds={"start": 1, "stop": 29, "step": 4})
    own["speeds"] |= {"stop": 21}
    study.validate(own, root=ROOT)
    s_own = opt.settings(own)
    assert s_own["speeds"] == study.speeds(search_config())
    got = opt.evaluate(own, s_own, {"model": "slip"})
    assert got == opt.evaluate(search_config(), opt.settings(search_config()), {"model": "slip"})
    assert got[1] == ()
    same = search_config(speeds=dict(search_config()["speeds"]))
    assert opt.study_name(same, opt.settings(same)) == opt.study_name(
        search_config(), opt.settings(search_config())
    )
    assert opt.study_name(own, s_own) != opt.study_name(cut, s)


def test_the_study_name_hashes_the_coordinates_only_their_objectives_read():
    """The highest speed is the same from any row (and the stable cells' v0 only a lower
    bound of it), so a search without speed_range continues from another k_tilde, and one
    without stable_cells from another v0; with them, each is another study."""

    def search(**optimize):
        cfg = search_config(**optimize)
        s = opt.settings(cfg)
        return opt.study_name(cfg, s), opt.evaluate(cfg, s, {"model": "slip"})

    fast = ["highest_speed"]
    assert search(objectives=fast, k_tilde=40, v0=13) == search(objectives=fast, v0=5)
    assert search(objectives=["speed_range"], k_tilde=0)[0] != search(objectives=["speed_range"])[0]
    assert search(objectives=["stable_cells"], v0=13)[0] != search(objectives=["stable_cells"])[0]


def test_no_design_surely_dominates_a_value_the_sweep_censors():
    """Design a is known to beat b only where b's value is exact: b's "at least 29 m/s" may
    be faster than a's 29, so the front keeps b, and a bound of a's own does not protect a."""
    objs = ("highest_speed", "stable_cells")
    a = {"values": {"highest_speed": 29.0, "stable_cells": 16}, "bounds": ("highest_speed",)}
    b = {"values": {"highest_speed": 29.0, "stable_cells": 13}, "bounds": ("highest_speed",)}
    c = {"values": {"highest_speed": 25.0, "stable_cells": 12}, "bounds": ()}
    assert opt.dominates(a["values"], b["values"], objs)  # by the values alone
    assert not opt.dominates(a["values"], b["values"], objs, b["bounds"])
    assert opt.dominates(a["values"], c["values"], objs, c["bounds"])
    assert opt.dominates(c["values"], b["values"], objs[1:], b["bounds"]) is False
    assert opt.pareto_front([a, b, c], objs) == [a, b]
    assert opt.pareto_front([a, {**b, "bounds": ()}, c], objs) == [a]


def test_the_ci_check_of_a_search_passes_and_fails_on_a_broken_table(searched, tmp_path):
    import shutil

    problems = tool("check_search").problems

    cfg = search_config("sqlite:///results/optimize/search.db")
    assert problems(searched, cfg) == []
    copy_ = tmp_path / "copy"
    shutil.copytree(searched / "results", copy_ / "results")
    trials = copy_ / "results" / "optimize" / "trials.csv"
    lines = trials.read_text().splitlines(keepends=True)
    trials.write_text("".join(lines[:-1]))  # a trial lost
    assert any("once each" in p for p in problems(copy_, cfg))
    trials.write_text("".join(lines))
    rows = metrics.read_csv(trials)
    rows[7]["worker"] = 0  # a trial of worker 1's slot said to be worker 0's
    metrics.write_csv(rows, trials)
    assert any("not run by their round's worker" in p for p in problems(copy_, cfg))
    trials.write_text("".join(lines))
    pareto = copy_ / "results" / "optimize" / "pareto.csv"
    rows = metrics.read_csv(pareto)
    rows[0]["stable_cells"] += 1  # a Pareto value that is not its trial's
    metrics.write_csv(rows, pareto)
    assert any("not its trials.csv row" in p for p in problems(copy_, cfg))


def test_the_leg_family_searches_slips_leg_spring(tmp_path):
    """Family leg: the design is slip with a pchip leg spring (no beta0), compared with
    SLIP's linear spring; the tables and findings are written."""
    from springlegs.pipeline.jobs.optimize import write_tables

    cfg = search_config(f"sqlite:///{tmp_path}/s.db", family="leg", trials=3, workers=1)
    opt.create_study(cfg)
    opt.run_worker(cfg, 0, 0, progress=False)
    rows = _complete(cfg)
    assert all(set(r["params"]) == {"dy1", "dy2", "dy3", "dy4"} for r in rows)
    c = opt.design_of(rows[0]["params"], opt.settings(cfg))
    assert c["model"] == "slip" and "beta0" not in c
    out = {k: tmp_path / f"{k}.csv" for k in ("trials", "pareto", "references")}
    out["md"] = tmp_path / "optimize.md"
    got = write_tables(cfg, out, threads=1)
    names = [r["name"] for r in got["references"]]
    assert names == [*cfg["configurations"], "slip"]
    assert {r["role"] for r in got["references"]} == {"configuration", "same beta0"}
    slip, _ = opt.evaluate(cfg, opt.settings(cfg), {"model": "slip"})
    for p in got["pareto"]:
        assert all(p[f"gain_{o}"] == p[o] - slip[o] for o in slip)
    assert "gain over the slip leg" in out["md"].read_text().lower()

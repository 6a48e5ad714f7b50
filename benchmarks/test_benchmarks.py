"""Benchmarks (pytest-benchmark). Run:

    .venv/bin/python -m pytest benchmarks --benchmark-json results/benchmarks/bench.json
    .venv/bin/python benchmarks/report.py        # table, scaling plot, BENCHMARKS.md

Each benchmark stores in ``extra_info`` the number of stance phases a plain
implementation needs for its work (successful steps + the failing stance), so
that throughputs and the speed-up over the scipy reference come from one run.
"""

import math
import os
import re
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from reference import RefLeg, ref_steps_to_fall

import springlegs as sl
from springlegs import kernels
from springlegs.integrators import Dop853
from springlegs.pipeline.config import design_points, load_yaml, study_work, sweep_params
from springlegs.pipeline.config import speeds as study_speeds
from springlegs.simulate import cells_at_speeds, sweep_cells

GRID = sl.Grid()
ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = load_yaml(ROOT / "config" / "config.yaml")
SMOKE_CONFIG = load_yaml(ROOT / "config" / "smoke.yaml")
APEX = int(sl.Fall.APEX_BELOW_TOUCHDOWN)


def stance_phases(steps, fall) -> int:
    """Stance phases a plain method integrates: each step, plus the stance that failed."""
    steps = np.asarray(steps, dtype=np.int64)
    fall = np.asarray(fall)
    return int(steps.sum() + ((fall != 0) & (fall != APEX)).sum())


# a fixed sample of the jcurve-115 grid at 29 m/s: every 97th cell (42 cells)
SAMPLE = [(i // 64, i % 64) for i in range(0, 4096, 97)]


@pytest.fixture(scope="module", autouse=True)
def compiled():
    cells_at_speeds("jcurve", 115.0, [29.0], GRID.k_tilde[:2], GRID.alpha0[:2])


def test_one_stance_phase(benchmark):
    m = sl.leg("jcurve", 30.0, 115.0)
    a = math.radians(50.0)
    args = (
        -math.cos(a),
        math.sin(a),
        29.0,
        -1.0,
        m.kernel_leg(),
        Dop853(kernels.RTOL, kernels.ATOL),
    )
    r = benchmark(kernels.stance, *args)
    assert r[0] == 0
    benchmark.extra_info["stance_phases"] = 1


def test_one_grid_64x64(benchmark):
    s, f = benchmark(sl.grid_at_speed, "jcurve", 115.0, 29.0)
    benchmark.extra_info["stance_phases"] = stance_phases(s, f)
    benchmark.extra_info["cells"] = int(s.size)


@pytest.mark.parametrize("n", [64, 128, 256])
def test_grid_scaling(benchmark, n):
    g = sl.Grid(n_k=n, n_alpha=n)
    s, f = benchmark.pedantic(sl.grid_at_speed, ("jcurve", 115.0, 29.0, g), rounds=1, iterations=1)
    benchmark.extra_info["cells"] = n * n
    benchmark.extra_info["stance_phases"] = stance_phases(s, f)


def _cli_sweep(out, early_exit=True):
    cmd = [
        sys.executable,
        "-m",
        "springlegs.cli",
        "sweep",
        "--model",
        "jcurve",
        "--beta0",
        "115",
        "--v0",
        *[str(v) for v in range(5, 93)],
        "--out",
        str(out),
        "--no-progress",
        "--force",  # rounds after the first replace the store
    ]
    if not early_exit:
        cmd.append("--no-early-exit")
    subprocess.run(cmd, check=True, capture_output=True)


@pytest.mark.parametrize("early_exit", [True, False], ids=["early-exit", "no-early-exit"])
def test_full_jcurve115_sweep_whole_process(benchmark, early_exit):
    """`springlegs sweep`, jcurve 115, 5..92 m/s, 64x64, as a separate process."""
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "s.zarr"
        benchmark.pedantic(_cli_sweep, (out, early_exit), rounds=1, iterations=1)
        ds = xr.open_zarr(out, consolidated=False)
        benchmark.extra_info["stance_phases"] = stance_phases(ds.steps.values, ds.fall.values)
        benchmark.extra_info["cells"] = int(ds.steps.size)
    # peak resident memory of the largest child process so far [MB]
    benchmark.extra_info["peak_rss_mb"] = (
        resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    )


def _reference_sample():
    steps, falls = [], []
    for i, j in SAMPLE:
        n, f, _ = ref_steps_to_fall(
            RefLeg("jcurve", GRID.k_tilde[i], 115.0), 29.0, GRID.alpha0[j], rtol=1e-9, atol=1e-10
        )
        steps.append(n)
        falls.append(f)
    return steps, falls


def test_scipy_reference_sample(benchmark):
    """The straightforward solve_ivp implementation (DOP853, rtol 1e-9, events)."""
    steps, falls = benchmark.pedantic(_reference_sample, rounds=3, iterations=1)
    benchmark.extra_info["stance_phases"] = stance_phases(steps, falls)
    # the same steps-to-fall as the compiled kernel on this sample
    s, f = sl.grid_at_speed("jcurve", 115.0, 29.0)
    assert steps == [int(s[i, j]) for i, j in SAMPLE]
    assert falls == [int(f[i, j]) for i, j in SAMPLE]


def _whole_study():
    total = 0
    for _name, params, v in study_work(DEFAULT_CONFIG):
        s, f = sweep_cells(params, v)
        total += stance_phases(s, f)
    return total


def _study_at(n):
    total = 0
    for _name, params, v in study_work(DEFAULT_CONFIG):
        params = {**params, "grid": {**params["grid"], "n_k": n, "n_alpha": n}}
        s, f = sweep_cells(params, v)
        total += stance_phases(s, f)
    return total


def test_whole_default_study_256_in_process(benchmark):
    """The default study at 256 x 256 (16x the cells; issue 13 §3: under 3 minutes on 2
    cores, cost linear in cells against test_whole_default_study_in_process)."""
    if benchmark.disabled:  # quick mode (CI): 161 s of the same kernels as the 64 x 64 study
        pytest.skip("quick mode: the 64 x 64 study's benchmark runs the same code")
    sweep_cells(study_work(DEFAULT_CONFIG)[0][1], [29.0])
    n = benchmark.pedantic(_study_at, (256,), rounds=1, iterations=1)
    benchmark.extra_info["stance_phases"] = n
    n_speeds = len(study_speeds(DEFAULT_CONFIG))
    benchmark.extra_info["cells"] = 256 * 256 * n_speeds * len(DEFAULT_CONFIG["configurations"])


def _design_map():
    total = 0
    speeds = study_speeds(DEFAULT_CONFIG)
    for point in design_points(DEFAULT_CONFIG):
        s, f = sweep_cells(point["params"], speeds)
        total += stance_phases(s, f)
    return total


def test_design_map_in_process(benchmark):
    """The default config's design map (issue 13 §2: 16 knee angles x 2 knee springs, the
    study's speeds and 64x64 grid; the points the study already has included), in this
    process (JIT excluded). Target: under 90 s on 2 cores."""
    if benchmark.disabled:  # quick mode (CI): .ci/run runs the design map through snakemake
        pytest.skip("quick mode: CI runs the design map as `snakemake -j2 design` instead")
    sweep_cells(design_points(DEFAULT_CONFIG)[0]["params"], [29.0])
    n = benchmark.pedantic(_design_map, rounds=1, iterations=1)
    benchmark.extra_info["stance_phases"] = n
    benchmark.extra_info["sweeps"] = len(design_points(DEFAULT_CONFIG))


def test_whole_default_study_in_process(benchmark):
    """The default config's whole study (five configurations, its speeds, 64x64), in this
    process (JIT excluded)."""
    for model in ("slip", "constant"):  # compile the other model branches' callers too
        cells_at_speeds(
            model, None if model == "slip" else 115.0, [29.0], GRID.k_tilde[:2], GRID.alpha0[:2]
        )
    n = benchmark.pedantic(_whole_study, rounds=1, iterations=1)
    benchmark.extra_info["stance_phases"] = n


#: Table 1 of the paper as data (issue 13 §1)
TABLE1 = ((0, 0), (0.25, 0.04), (0.5, 0.17), (0.75, 0.48), (1, 1))
SPRINGS = {
    "builtin-jcurve": ("jcurve", None),
    "table1-polynomial": ("segmented", {"points": TABLE1, "interpolation": "polynomial"}),
    "table1-pchip": ("segmented", {"points": TABLE1, "interpolation": "pchip"}),
}


@pytest.mark.parametrize("spring", list(SPRINGS))
def test_stance_cost_of_a_data_spring(benchmark, spring):
    """Cost per stance of a knee spring given as data against the built-in J (issue 13 §1:
    at most 1.3x): a 32 x 32 grid at 29 m/s, beta0 115, one thread, no early exit; the
    time per stance is in extra_info (compare the three back to back)."""
    model, curve = SPRINGS[spring]
    g = sl.Grid(n_k=32, n_alpha=32)
    kw = dict(threads=1, early_exit=False, spring=curve)
    cells_at_speeds(model, 115.0, [29.0], g.k_tilde[:2], g.alpha0[:2], **kw)
    s, f = benchmark(cells_at_speeds, model, 115.0, [29.0], g.k_tilde, g.alpha0, **kw)
    n = stance_phases(s, f)
    benchmark.extra_info["stance_phases"] = n
    if benchmark.stats is not None:
        benchmark.extra_info["us_per_stance"] = benchmark.stats.stats.min / n * 1e6


def _readings_context(cfg: dict, d: Path):
    """The inputs of the readings jobs for the study ``cfg``, made in ``d`` as its rules
    make them (each configuration's store and per-speed metrics), and the
    :class:`~paper_checks.readings.Context` the one-at-a-time job builds of them, with the
    rounding alone as tolerance (no checks.json)."""
    from paper_checks import readings
    from springlegs import _jit
    from springlegs.pipeline.jobs.metrics import sweep_metrics
    from springlegs.pipeline.jobs.sweep import sweep_chunk

    _jit.set_threads(None)  # both cores, as the workflow's job (earlier benchmarks set one)
    speeds = study_speeds(cfg)
    params = {n: sweep_params(cfg, n) for n in cfg["configurations"]}
    stores, per_speed = {}, {}
    for n, p in params.items():
        stores[n], per_speed[n] = str(d / f"{n}.zarr"), str(d / f"{n}_per_speed.csv")
        sweep_chunk(stores[n], p, speeds, threads=_jit.max_threads())
        sweep_metrics(stores[n], p, speeds, per_speed[n], str(d / f"{n}_per_k.csv"))
    registry = load_yaml(ROOT / cfg["claims_registry"])
    grid, curves = dict(cfg["grid"]), readings.curve_inputs(cfg)
    return readings.Context(registry, params, speeds, grid, per_speed, {}, stores, curves)


def test_readings_one_at_a_time_in_process(benchmark, tmp_path):
    """The default config's one-at-a-time readings, every claim (issue 14 §2: under 3
    minutes on 2 cores; `snakemake -j2 readings` runs it as one job), by the job's own
    calls, JIT of the DOP853 kernels and the study's sweeps excluded (the other
    integrators compile on first use, as in the workflow). Quick mode (CI, untimed): the
    smoke study's, so that the job's path runs; CI times the default set through
    snakemake."""
    from paper_checks import readings

    cfg = SMOKE_CONFIG if benchmark.disabled else DEFAULT_CONFIG
    ctx = _readings_context(cfg, tmp_path)
    section = readings.without_layout(readings.check_readings(cfg))
    doc = benchmark.pedantic(
        readings.run_one_at_a_time, (section, ctx, tmp_path / "oat.json"), rounds=1, iterations=1
    )
    # each reading of the set, today's among them, with every claim of the registry
    assert len(doc["readings"]) == len(readings.design.one_at_a_time(section))
    (today,) = [r for r in doc["readings"] if r["name"] == "today"]
    assert set(today["claims"]) == set(ctx.registry)
    benchmark.extra_info["cells"] = sum(r["cells"] for r in doc["readings"])


# ------------------------------------------------ the workflow, whole process (issue 11 §3)
@pytest.fixture(scope="module")
def fresh_clone(tmp_path_factory):
    """The checkout's files as a fresh clone has them (tracked and new files, no results,
    no .snakemake) and an empty kernel cache: the jobs import the copy's packages."""
    d = tmp_path_factory.mktemp("clone")
    files = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for f in filter(None, files):
        src = ROOT / f.decode()
        if src.is_file():
            (d / f.decode()).parent.mkdir(parents=True, exist_ok=True)
            (d / f.decode()).write_bytes(src.read_bytes())
    env = {
        **os.environ,
        "NUMBA_CACHE_DIR": str(tmp_path_factory.mktemp("numba-cache")),
        "PYTHONPATH": os.pathsep.join([str(d / "src"), str(d)]),
    }
    return d, env


def _snakemake(clone, *args):
    d, env = clone
    cmd = [sys.executable, "-m", "snakemake", "-j2", "-q", *args]
    subprocess.run(cmd, cwd=d, env=env, check=True, capture_output=True)


def _jobs_run(clone) -> int:
    """Jobs of the last run (``all`` included), from Snakemake's log."""
    log = max((clone[0] / ".snakemake" / "log").glob("*.snakemake.log"))
    return sum(int(m) for m in re.findall(r"^Execute (\d+) jobs", log.read_text(), re.M))


def test_fresh_clone_snakemake_j2(benchmark, fresh_clone):
    """`snakemake -j2` of the default study from a fresh clone, the kernels' compilation
    included (empty cache): the README's first command less the install (issue 11 §3:
    under 30 s on 2 cores)."""
    if benchmark.disabled:  # quick mode (CI): .ci/run's replication step is this run
        pytest.skip("quick mode: CI's replication step is `snakemake -j2` of a fresh clone")
    benchmark.pedantic(_snakemake, (fresh_clone,), rounds=1, iterations=1)
    benchmark.extra_info["jobs"] = _jobs_run(fresh_clone)
    assert (fresh_clone[0] / "results" / "report" / "checks.json").is_file()


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"{path}: no {old!r}"
    path.write_text(text.replace(old, new, 1))


@pytest.mark.parametrize("edit", ["config", "code"])
def test_rerun_after_editing_one_figure(benchmark, fresh_clone, edit):
    """After the study: edit Fig. 6's speeds in the config (reruns plot_fig6 alone: the
    report's hash leaves them out) or the figures' code (reruns the five plots); time
    `snakemake -j2` (issue 26: under 10 s)."""
    d = fresh_clone[0]
    if not benchmark.disabled and not (d / "results" / "report" / "checks.json").is_file():
        _snakemake(fresh_clone)  # the study first, untimed
    if edit == "config":
        _edit(d / "config" / "config.yaml", "fig6_speeds: [7, 29, 36]", "fig6_speeds: [7, 29]")
    else:
        fig = d / "src" / "springlegs" / "pipeline" / "figures.py"
        fig.write_text(fig.read_text() + "\n# edited\n")
    if benchmark.disabled:  # quick mode (CI): the edit is made, the rerun only timed here
        pytest.skip("quick mode: test_dag dry-runs each edit; the rerun is timed only here")
    benchmark.pedantic(_snakemake, (fresh_clone,), rounds=1, iterations=1)
    benchmark.extra_info["jobs"] = _jobs_run(fresh_clone)


def _search_trials(n: int = 8, seed: int = 7) -> list[dict]:
    """``n`` designs of the default search's space, drawn uniformly with a fixed seed."""
    from springlegs.pipeline import optimize as opt

    s = opt.settings(DEFAULT_CONFIG)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        params = {"beta0": float(rng.integers(100, 176))}
        params |= {f"dy{i + 1}": float(rng.random()) for i in range(len(s["interior_x"]) + 1)}
        out.append(opt.design_of(params, s))
    return out


def test_one_search_trial(benchmark):
    """One trial of the default spring search (issue 27 §4: at most 2 s on 2 cores): the
    three objectives of a design drawn from the search's space, in this process (JIT
    excluded), averaged over eight seeded uniform draws."""
    from springlegs.pipeline import optimize as opt

    s = opt.settings(DEFAULT_CONFIG)
    # quick mode (CI): one draw, to see the trial runs; each draw costs about 2 s
    designs = _search_trials()[: 1 if benchmark.disabled else None]
    opt.evaluate(DEFAULT_CONFIG, s, {**designs[0], "beta0": 140.0})  # compile

    def trials():
        for c in designs:
            opt.evaluate(DEFAULT_CONFIG, s, c)

    benchmark.pedantic(trials, rounds=1, iterations=1)
    benchmark.extra_info["trials"] = len(designs)
    if not benchmark.disabled:
        benchmark.extra_info["seconds_per_trial"] = benchmark.stats.stats.mean / len(designs)


def test_default_search_whole_process(benchmark, fresh_clone):
    """`snakemake -j2 optimize` of the default config from a fresh clone: 200 trials, one
    worker on both cores in four rounds of 50 (four jobs), the kernels' compilation
    included (issue 27 §4: at most 10 min)."""
    if benchmark.disabled:  # quick mode (CI): .ci/run runs a small search instead
        pytest.skip("quick mode: CI runs the small search of config/smoke.yaml")
    d, env = fresh_clone
    cmd = [sys.executable, "-m", "snakemake", "optimize", "-j2", "-q"]
    benchmark.pedantic(
        subprocess.run, (cmd,), {"cwd": d, "env": env, "check": True}, rounds=1, iterations=1
    )
    assert (d / "results" / "optimize" / "pareto.csv").is_file()

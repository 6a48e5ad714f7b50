"""Robustness: interrupted runs, damaged stores, reruns and determinism (issue 5)."""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

import springlegs as sl
from springlegs import store
from springlegs.simulate import cells_at_speeds
from workflow import snakemake

ROOT = Path(__file__).resolve().parents[1]
SMOKE = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())


def write_config(path, **changes):
    cfg = yaml.safe_load(yaml.safe_dump(SMOKE))
    for k, v in changes.items():
        cfg[k] = v
    path.write_text(yaml.safe_dump(cfg))
    return cfg


def expected_grids(cfg, name):
    c = cfg["configurations"][name]
    g = sl.Grid(**cfg["grid"])
    s = cfg["speeds"]
    v = np.arange(s["start"], s["stop"] + 1e-9, s["step"])
    return cells_at_speeds(
        c["model"],
        c.get("beta0"),
        v,
        g.k_tilde,
        g.alpha0,
        cfg["max_steps"],
        cfg["y0"],
        sl.Integrator(**cfg["integrator"]),
        max_compression=c.get("max_compression", cfg["max_compression"]),
    )


def assert_sweeps_match_library(workdir, cfg):
    for name in cfg["configurations"]:
        ds = store.read_store(workdir / "results" / "sweeps" / f"{name}.zarr")
        steps, fall = expected_grids(cfg, name)
        np.testing.assert_array_equal(ds.steps.values, steps)
        np.testing.assert_array_equal(ds.fall.values, fall)


# ---------------------------------------------------------------- stores
def _small_ds():
    return store.sweep("slip", None, [7.0], sl.Grid(30, 50, 4, 50, 70, 3), progress=False)


def test_store_killed_mid_write_is_never_complete(tmp_path, monkeypatch):
    out = tmp_path / "s.zarr"
    ds = _small_ds()

    def dying_to_zarr(self, path, **kw):  # writes part of the store, then the job dies
        Path(path).mkdir(parents=True)
        (Path(path) / "zarr.json").write_text("{")
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_zarr", dying_to_zarr)
    with pytest.raises(KeyboardInterrupt):
        store.write_store(ds, out)
    assert not out.exists()  # only the temporary sibling holds the partial write
    monkeypatch.undo()
    store.write_store(ds, out)  # a rerun replaces the leftovers
    assert store.read_store(out).steps.shape == (1, 4, 3)


def test_sweep_process_killed_leaves_no_store(tmp_path):
    out = tmp_path / "big.zarr"
    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "springlegs.cli",
            "sweep",
            "--model",
            "jcurve",
            "--v0",
            *map(str, range(5, 60)),
            "--out",
            str(out),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    time.sleep(3.0)
    p.kill()
    p.wait()
    assert not out.exists()


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda p: None, "no such store"),
        (lambda p: p.mkdir(), "not a readable zarr store"),
    ],
)
def test_missing_or_empty_store_names_the_file(tmp_path, damage, message):
    path = tmp_path / "x.zarr"
    damage(path)
    with pytest.raises(store.StoreError, match=message) as e:
        store.read_store(path)
    assert str(path) in str(e.value)


def test_store_missing_variable_or_wrong_dims(tmp_path):
    ds = _small_ds()
    store.write_store(ds.drop_vars("fall"), tmp_path / "a.zarr")
    with pytest.raises(store.StoreError, match=r"a\.zarr.*missing variable 'fall'"):
        store.read_store(tmp_path / "a.zarr")
    bad = ds.assign(steps=(("k_tilde", "alpha0"), ds.steps.values[0]))
    store.write_store(bad, tmp_path / "b.zarr")
    with pytest.raises(store.StoreError, match=r"b\.zarr.*'steps' has dims"):
        store.read_store(tmp_path / "b.zarr")
    foreign = xr.Dataset({"t": ("x", np.arange(3))})
    foreign.to_zarr(tmp_path / "c.zarr", zarr_format=3, consolidated=False)
    with pytest.raises(store.StoreError, match=r"c\.zarr.*missing variable"):
        store.read_store(tmp_path / "c.zarr")


def test_damaged_store_stops_a_later_stage(tmp_path):
    from springlegs.pipeline.jobs import sweep_metrics

    ds = _small_ds()
    store.write_store(ds.drop_vars("steps"), tmp_path / "s.zarr")
    with pytest.raises(store.StoreError, match=r"s\.zarr.*'steps'"):
        sweep_metrics(str(tmp_path / "s.zarr"), str(tmp_path / "a.csv"), str(tmp_path / "b.csv"))


# ---------------------------------------------------------------- pipeline runs
@pytest.fixture(scope="module")
def run_j2(tmp_path_factory):
    """The smoke study run with -j2 from a copy of the workflow (so its sources can change)."""
    wd = tmp_path_factory.mktemp("j2")
    repo = wd / "repo"
    shutil.copytree(
        ROOT,
        repo,
        ignore=shutil.ignore_patterns(
            ".venv", ".git", "results", ".snakemake", "__pycache__", "*.egg-info", ".*cache"
        ),
    )
    cfg = wd / "smoke.yaml"
    write_config(cfg)
    snakemake(wd, cfg, "-j2", "-q", snakefile=repo / "Snakefile")
    return wd, cfg


def test_j1_and_j2_and_job_size_give_identical_results(run_j2, tmp_path):
    wd2, cfg2 = run_j2
    wd1 = tmp_path / "j1"
    wd1.mkdir()
    cfg1 = wd1 / "smoke.yaml"
    write_config(cfg1)
    snakemake(wd1, cfg1, "-j1", "-q")
    for name in SMOKE["configurations"]:
        a = store.read_store(wd1 / "results" / "sweeps" / f"{name}.zarr")
        b = store.read_store(wd2 / "results" / "sweeps" / f"{name}.zarr")
        np.testing.assert_array_equal(a.steps.values, b.steps.values)
        np.testing.assert_array_equal(a.fall.values, b.fall.values)
    # byte-identical figures, report and metrics between the two runs from scratch
    for rel in [
        "report/replication.md",
        "report/checks.json",
        *[f"figures/fig{i}.pdf" for i in range(4, 9)],
        "metrics/jcurve-115_per_speed.csv",
        "returnmaps/fig7a.json",
    ]:
        assert (wd1 / "results" / rel).read_bytes() == (wd2 / "results" / rel).read_bytes(), rel
    # another job size: one speed per job
    wd3 = tmp_path / "size1"
    wd3.mkdir()
    cfg3 = wd3 / "smoke.yaml"
    write_config(cfg3, speeds_per_job=1)
    snakemake(wd3, cfg3, "-j2", "-q", "--until", "merge_sweep")
    for name in SMOKE["configurations"]:
        a = store.read_store(wd3 / "results" / "sweeps" / f"{name}.zarr")
        b = store.read_store(wd2 / "results" / "sweeps" / f"{name}.zarr")
        np.testing.assert_array_equal(a.steps.values, b.steps.values)
        np.testing.assert_array_equal(a.fall.values, b.fall.values)
        assert a.attrs["config_hash"] == b.attrs["config_hash"]  # job size is not a parameter
    assert_sweeps_match_library(wd2, SMOKE)


def _dry_jobs(wd, cfg):
    r = snakemake(wd, cfg, "-n", "--quiet", "rules", snakefile=wd / "repo" / "Snakefile")
    out = r.stdout + r.stderr
    jobs = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            jobs[parts[0]] = int(parts[1])
    return jobs, out


def test_rerun_and_change_one_configuration(run_j2, tmp_path):
    wd, cfg = run_j2
    jobs, out = _dry_jobs(wd, cfg)
    assert jobs.get("sweep_chunk", 0) == 0 and "Nothing to be done" in out
    changed = wd / "changed.yaml"
    c = write_config(changed)
    c["configurations"]["slip"]["max_compression"] = 0.31
    changed.write_text(yaml.safe_dump(c))
    r = snakemake(wd, changed, "-n", snakefile=wd / "repo" / "Snakefile")
    text = r.stdout + r.stderr
    chunk_jobs = [
        ln for ln in text.splitlines() if "results/sweeps/chunks/" in ln and "output:" in ln
    ]
    assert chunk_jobs and all("/slip/" in ln for ln in chunk_jobs), chunk_jobs
    assert "results/sweeps/jcurve-115.zarr" not in "\n".join(
        ln for ln in text.splitlines() if "output:" in ln
    )


def _jobs_after_editing(wd, cfg, rel):
    """Dry-run job counts with one source file of the workflow copy changed."""
    src = wd / "repo" / "src" / "springlegs" / rel
    original = src.read_text()
    try:
        src.write_text(original + "\n# a change\n")
        return _dry_jobs(wd, cfg)[0]
    finally:
        src.write_text(original)


def test_changing_library_source_reruns_sweeps(run_j2):
    wd, cfg = run_j2
    jobs = _jobs_after_editing(wd, cfg, "kernels.py")
    assert jobs.get("sweep_chunk", 0) == sum(
        len(range(0, 3, SMOKE["speeds_per_job"])) for _ in SMOKE["configurations"]
    )
    # figure code is not a sweep input: changing it reruns no sweep
    assert _jobs_after_editing(wd, cfg, "pipeline/figures.py").get("sweep_chunk", 0) == 0


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_interrupted_run_resumes_to_identical_results(tmp_path, sig):
    cfg = tmp_path / "slow.yaml"
    c = write_config(
        cfg,
        grid={**SMOKE["grid"], "n_k": 24, "n_alpha": 24},
        speeds={"start": 5, "stop": 29, "step": 6},
        speeds_per_job=1,
        max_steps=50,
    )
    p = snakemake(tmp_path, cfg, "-j2", start_new_session=True)
    chunks = tmp_path / "results" / "sweeps" / "chunks"
    deadline = time.time() + 120
    while time.time() < deadline and not any(chunks.glob("*/*.zarr")):
        time.sleep(0.2)
    assert any(chunks.glob("*/*.zarr")), "no sweep job finished in time"
    if sig == signal.SIGKILL:
        os.killpg(p.pid, signal.SIGKILL)  # like a crash: snakemake and its jobs die at once
    else:
        p.send_signal(signal.SIGINT)
    p.wait(timeout=120)
    assert not (tmp_path / "results" / "report" / "replication.md").exists()
    if sig == signal.SIGKILL:
        snakemake(tmp_path, cfg, "--unlock")  # a crash leaves Snakemake's lock behind
    snakemake(tmp_path, cfg, "-j2", "-q", "--rerun-incomplete", "--until", "merge_sweep")
    assert_sweeps_match_library(tmp_path, c)


def test_kernel_cache_is_keyed_on_every_package_module(tmp_path):
    """numba checks a cached function only against its own file; the cache directory is
    named after all the package's modules, so editing the generated step (called from
    kernels.py) cannot reuse stale machine code."""
    from springlegs import _jit
    from springlegs import kernels as k

    if _jit.NO_JIT:
        pytest.skip("kernels not compiled")
    pkg = Path(_jit.__file__).parent
    for f in pkg.glob("*.py"):
        shutil.copy(f, tmp_path / f.name)
    d0 = _jit.source_digest(tmp_path)
    assert d0 == _jit.source_digest(pkg) and _jit.CACHE_DIR.name == f"numba-{d0}"
    with open(tmp_path / "_dop853_step.py", "a") as fh:
        fh.write("# edited\n")
    assert _jit.source_digest(tmp_path) != d0
    assert str(k.stance._cache._cache_path).startswith(str(_jit.CACHE_DIR))

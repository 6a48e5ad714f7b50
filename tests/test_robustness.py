"""Robustness: interrupted runs, damaged or foreign stores, determinism (issues 5, 9)."""

import copy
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
    cfg = copy.deepcopy(SMOKE)
    for k, v in changes.items():
        cfg[k] = v
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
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


@pytest.mark.parametrize("error", [KeyboardInterrupt, OSError])
def test_store_killed_mid_write_is_never_complete(tmp_path, monkeypatch, error):
    """A write that dies leaves neither a store nor its temporary sibling (issue 9)."""
    out = tmp_path / "s.zarr"
    ds = _small_ds()

    def dying_to_zarr(self, path, **kw):  # writes part of the store, then the job dies
        Path(path).mkdir(parents=True)
        (Path(path) / "zarr.json").write_text("{")
        raise error("disk full")

    monkeypatch.setattr(xr.Dataset, "to_zarr", dying_to_zarr)
    with pytest.raises(error):
        store.write_store(ds, out)
    assert list(tmp_path.iterdir()) == []  # no store, no .s.zarr.tmp-<pid>
    monkeypatch.undo()
    store.write_store(ds, out)
    assert store.read_store(out).steps.shape == (1, 4, 3)


def test_a_killed_writers_leftover_is_removed_by_the_next_write(tmp_path):
    """kill -9 cannot clean up; the next write removes the siblings of dead processes
    and keeps those of live ones (they may be writing)."""
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    ).stdout.strip()
    leftover = tmp_path / f".s.zarr.tmp-{dead}"
    leftover.mkdir()
    busy = tmp_path / f".s.zarr.tmp-{os.getppid()}"  # our parent is alive
    busy.mkdir()
    store.write_store(_small_ds(), tmp_path / "s.zarr")
    assert sorted(p.name for p in tmp_path.iterdir()) == [busy.name, "s.zarr"]


def test_sweep_process_killed_leaves_no_store(tmp_path):
    """Killed while computing, a sweep leaves nothing at --out. The kill follows an observed
    event, the progress bar on its terminal (issue 9: this test slept 3 s and sometimes
    lost the race against a sweep that had already finished)."""
    import fcntl
    import pty
    import struct
    import termios

    out = tmp_path / "big.zarr"
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))  # 80 columns
    speeds = [str(v) for v in range(5, 93)]
    p = subprocess.Popen(
        [sys.executable, "-m", "springlegs", "sweep", "--model", "jcurve", "--out", str(out)]
        + ["--v0", *speeds],
        stdout=subprocess.DEVNULL,
        stderr=slave,
    )
    os.close(slave)
    seen = b""
    while b"sweep jcurve" not in seen:
        chunk = os.read(master, 1024)  # blocks until the sweep writes to its terminal
        assert chunk, "the sweep ended without a progress bar"
        seen += chunk
    p.kill()
    p.wait()
    os.close(master)
    assert list(tmp_path.iterdir()) == []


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
    from springlegs.pipeline.jobs.metrics import sweep_metrics

    ds = _small_ds()
    store.write_store(ds.drop_vars("steps"), tmp_path / "s.zarr")
    with pytest.raises(store.StoreError, match=r"s\.zarr.*'steps'"):
        sweep_metrics(str(tmp_path / "s.zarr"), {}, None, str(tmp_path / "a"), str(tmp_path / "b"))


# ---------------------------------------------------------------- pipeline runs
@pytest.mark.e2e
def test_j1_and_j2_and_job_size_give_identical_results(smoke_workflow, tmp_path):
    """A second run from scratch, with -j1, one speed and three configurations per job and
    without the workflow's default profile (``--workflow-profile none``: Snakemake's own
    ILP job selection), gives the same stores and byte-identical metrics, return maps,
    figures and report as the -j2 run."""
    w = smoke_workflow
    wd1 = tmp_path / "j1"
    wd1.mkdir()
    cfg1 = tmp_path / "smoke-size1.yaml"
    write_config(cfg1, speeds_per_job=1, configurations_per_job=3)
    snakemake(
        wd1,
        cfg1,
        "-j1",
        "-q",
        "--workflow-profile",
        "none",
        snakefile=w.repo / "Snakefile",
        env=w.env,
    )
    for name in SMOKE["configurations"]:
        a = store.read_store(wd1 / "results" / "sweeps" / f"{name}.zarr")
        b = store.read_store(w.workdir / "results" / "sweeps" / f"{name}.zarr")
        np.testing.assert_array_equal(a.steps.values, b.steps.values)
        np.testing.assert_array_equal(a.fall.values, b.fall.values)
        assert a.attrs["sweep_hash"] == b.attrs["sweep_hash"]  # job size is not a parameter
    rels = [
        "report/checks.json",
        "report/replication.md",  # the job layout is not part of the config hash
        *[f"figures/fig{i}.pdf" for i in range(4, 9)],
        "metrics/jcurve-115_per_speed.csv",
        "metrics/fig4_forces.csv",
        "returnmaps/fig7a.json",
        "readings/noise/integrator-dop853-rtol1e-9.json",
    ]
    for rel in rels:
        a = (wd1 / "results" / rel).read_bytes()
        assert a == (w.workdir / "results" / rel).read_bytes(), rel
    assert_sweeps_match_library(w.workdir, SMOKE)


def _interrupt(p, log, presses=3, wait=10.0):
    """Ctrl-C as a user presses it: again when Snakemake does not say within ``wait``
    seconds that it is stopping. Once in about 25 runs (Snakemake 9.27.2) a SIGINT went
    unheard and the run went on to its end; where it was lost is not known. One place that
    loses it: Snakemake's console handler (``snakemake.logging.ColorizingTextHandler.emit``)
    catches a KeyboardInterrupt raised while it writes a line and goes on; that the lost
    ones went there is not shown. Parts of the main loop also run in asyncio, whose SIGINT
    handler cancels a task instead of raising."""
    for _ in range(presses):
        p.send_signal(signal.SIGINT)
        deadline = time.time() + wait
        while time.time() < deadline and p.poll() is None:
            if "Terminating processes on user request" in log.read_text():
                return
            time.sleep(0.2)
        if p.poll() is not None:
            return


@pytest.mark.e2e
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
    log = tmp_path / "snakemake.log"
    with open(log, "w") as out:
        p = snakemake(tmp_path, cfg, "-j2", start_new_session=True, stdout=out, stderr=out)
    chunks = tmp_path / "results" / "sweeps" / "chunks"
    deadline = time.time() + 120
    while time.time() < deadline and not any(chunks.glob("*/*/*.zarr")):
        time.sleep(0.2)
    assert any(chunks.glob("*/*/*.zarr")), "no sweep job finished in time"
    if sig == signal.SIGKILL:
        os.killpg(p.pid, signal.SIGKILL)  # like a crash: snakemake and its jobs die at once
    else:
        _interrupt(p, log)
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
    assert _jit.CACHE_DIR is not None, "the test machine has a writable cache"
    assert d0 == _jit.source_digest(pkg)
    assert _jit.CACHE_DIR.name == f"numba-{_jit.numba.__version__}-{d0}"
    with open(tmp_path / "_dop853_step.py", "a") as fh:
        fh.write("# edited\n")
    assert _jit.source_digest(tmp_path) != d0
    # numba was given that directory, the documented way (NUMBA_CACHE_DIR before import),
    # and writes the compiled kernels there
    assert _jit.numba.config.CACHE_DIR == str(_jit.CACHE_DIR)
    k.stance(
        -0.9, 0.9, 5.0, -1.0, sl.leg("jcurve", 25.0, 115.0).kernel_leg(), sl.Integrator().kernel()
    )
    assert any(_jit.CACHE_DIR.rglob("kernels.stance-*.nbi"))


def test_each_numba_release_keeps_kernels_of_its_own(tmp_path):
    """numba keeps one release's kernels per index file and overwrites another's (its
    index is stamped with numba's version): two environments of one user with other
    numba releases get a directory each, so switching between them loads the kernels
    instead of compiling them again (BENCHMARKS.md, "The oldest releases")."""
    from springlegs import _jit

    if _jit.NO_JIT:
        pytest.skip("kernels not compiled")
    env = {"XDG_CACHE_HOME": str(tmp_path)}
    old, new = (_jit.kernel_cache_dir(env, "d0", v) for v in ("0.60.0", "0.68.1"))
    assert old != new and old.parent == new.parent == tmp_path / "springlegs"
    assert _jit.kernel_cache_dir(env, "d0") == tmp_path / "springlegs" / (
        f"numba-{_jit.numba.__version__}-d0"
    )
    # a directory its parent chose for another release is not taken as this one's
    assert _jit.kernel_cache_dir({"NUMBA_CACHE_DIR": str(old)}, "d0", "0.68.1") != old
    assert _jit.kernel_cache_dir({"NUMBA_CACHE_DIR": str(new)}, "d0", "0.68.1") == new


def test_numba_imported_first_with_another_cache_compiles_uncached_and_says_so(tmp_path):
    """numba reads NUMBA_CACHE_DIR when it is imported: a process that imported numba
    before springlegs, with another cache directory, gets uncached kernels (never a stale
    cache) and one line saying why; importing springlegs first hands numba its cache and
    sets NUMBA_CACHE_DIR for the processes it starts (a Snakemake job)."""
    import json

    code = (
        "import json, os, sys\n"
        "if sys.argv[1] == 'numba-first':\n"
        "    os.environ['NUMBA_CACHE_DIR'] = sys.argv[2]\n"
        "    import numba\n"
        "    os.environ.pop('NUMBA_CACHE_DIR')\n"
        "from springlegs import _jit\n"
        "print(json.dumps([str(_jit.CACHE_DIR), os.environ.get('NUMBA_CACHE_DIR')]))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path / "xdg")
    other = str(tmp_path / "other")

    def run(how):
        r = subprocess.run(
            [sys.executable, "-c", code, how, other],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        return json.loads(r.stdout), r.stderr

    got, err = run("numba-first")
    assert got == ["None", None]
    assert "numba was imported first, with cache" in err and len(err.strip().splitlines()) == 1
    (d, env_d), err = run("plain")
    assert err == "" and d == env_d
    assert d.startswith(str(tmp_path / "xdg" / "springlegs" / "numba-"))
    # a child that inherits that NUMBA_CACHE_DIR uses it as it is (no nested directory)
    env["NUMBA_CACHE_DIR"] = env_d
    assert run("plain")[0] == [d, d]


def test_a_first_compile_says_so_once_and_a_cached_kernel_says_nothing(tmp_path, monkeypatch):
    """Issue 25 §6: the first run on a machine compiles for 10-20 s in silence."""
    import io
    import types

    from springlegs import _jit

    monkeypatch.setattr(_jit, "CACHE_DIR", tmp_path)
    monkeypatch.setattr(_jit, "_announced", set())

    def steps_to_fall_grid():
        pass

    steps_to_fall_grid.__module__ = "springlegs.kernels"
    steps_to_fall_grid.__qualname__ = "steps_to_fall_grid"
    kernel = types.SimpleNamespace(signatures=[], py_func=steps_to_fall_grid)
    out = io.StringIO()
    assert _jit.announce_first_compile(kernel, out) is True
    assert out.getvalue() == (
        "springlegs: compiling the simulation kernel steps_to_fall_grid (first run of this "
        f"source on this machine: about {_jit.FIRST_COMPILE}; cached in {tmp_path} after)\n"
    )
    assert _jit.announce_first_compile(kernel, out) is False  # once per process
    _jit._announced.clear()
    (tmp_path / "springlegs_abc").mkdir()
    (tmp_path / "springlegs_abc" / "kernels.steps_to_fall_grid-419.py311.nbi").write_bytes(b"")
    assert _jit.announce_first_compile(kernel, out) is False  # in the cache
    _jit._announced.clear()
    (tmp_path / "springlegs_abc" / "kernels.steps_to_fall_grid-419.py311.nbi").unlink()
    kernel.signatures = ["(float64,)"]
    assert _jit.announce_first_compile(kernel, out) is False  # compiled in this process

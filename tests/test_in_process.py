"""Issue 11 §3: the workflow's jobs run as threads of the Snakemake process
(``profiles/default``: ``force-use-threads``), so jobs running side by side must keep
their logs, their numba thread counts and their kernel calls apart."""

import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml

import springlegs as sl
from springlegs import _jit
from springlegs.simulate import cells_at_speeds

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow" / "scripts"))
import _common  # noqa: E402


def _run_jobs(tmp_path, jobs):
    """Run scripts with _common.run_script side by side, one thread each; the errors."""
    errors = {}

    def one(name, body, threads, log):
        script = tmp_path / f"{name}.py"
        script.write_text(body)
        try:
            _common.run_script(
                script, "rule", [], [str(tmp_path / f"{name}.out")], {}, {}, threads, log
            )
        except BaseException as e:  # noqa: BLE001 - reported to the test
            errors[name] = e

    ts = [threading.Thread(target=one, args=j) for j in jobs]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return errors


def test_jobs_side_by_side_write_their_own_logs(tmp_path, capsys):
    barrier = threading.Barrier(2, timeout=10)
    _common.BARRIER = barrier  # the scripts meet here, so their writes interleave
    body = (
        "import sys, _common\n"
        "for i in range(50):\n"
        "    if i == 10: _common.BARRIER.wait()\n"
        "    print('{name}', i, file=sys.stderr)\n"
    )
    logs = {n: tmp_path / f"{n}.log" for n in ("a", "b")}
    jobs = [(n, body.format(name=n), 1, [str(logs[n])]) for n in logs]
    assert _run_jobs(tmp_path, jobs) == {}
    for n, log in logs.items():
        lines = log.read_text().splitlines()
        assert lines == [f"{n} {i}" for i in range(50)]
    print("outside", file=sys.stderr)  # the main thread still writes to its own stderr
    assert "outside" in capsys.readouterr().err


def test_a_failing_job_raises_and_leaves_its_traceback_in_its_log(tmp_path):
    log = tmp_path / "bad.log"
    errors = _run_jobs(tmp_path, [("bad", "raise ValueError('no such leg')\n", 1, [str(log)])])
    assert isinstance(errors["bad"], ValueError)
    text = log.read_text()
    assert "Traceback" in text and "ValueError: no such leg" in text


@pytest.mark.skipif(_jit.NO_JIT, reason="numba's thread count needs the compiled kernels")
def test_each_job_runs_its_kernels_on_its_own_threads(tmp_path):
    if _jit.numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs two cores")
    barrier = threading.Barrier(2, timeout=10)
    _common.BARRIER = barrier
    body = (
        "import numba, _common\n"
        "_common.BARRIER.wait()\n"  # both jobs have set their threads before either reads
        "open(snakemake.output[0], 'w').write(str(numba.get_num_threads()))\n"
    )
    assert _run_jobs(tmp_path, [("one", body, 1, []), ("two", body, 2, [])]) == {}
    assert (tmp_path / "one.out").read_text() == "1"
    assert (tmp_path / "two.out").read_text() == "2"


def test_kernels_called_from_two_threads_give_the_serial_results():
    g = sl.Grid(n_k=12, n_alpha=12)
    cases = [("jcurve", 115.0, [29.0, 36.0]), ("constant", 165.0, [29.0]), ("slip", None, [20.0])]
    serial = [cells_at_speeds(m, b, v, g.k_tilde, g.alpha0, threads=1) for m, b, v in cases]
    got = {}

    def one(i):
        m, b, v = cases[i]
        got[i] = cells_at_speeds(m, b, v, g.k_tilde, g.alpha0, threads=1)

    ts = [threading.Thread(target=one, args=(i,)) for i in range(len(cases))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for i, want in enumerate(serial):
        for a, b in zip(got[i], want, strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("layer, side_by_side", [("workqueue", False), ("omp", True)])
def test_parallel_kernel_calls_take_turns_unless_the_layer_is_threadsafe(
    monkeypatch, layer, side_by_side
):
    if _jit.NO_JIT:
        pytest.skip("no threading layer without the compiled kernels")
    monkeypatch.setattr(_jit.numba, "threading_layer", lambda: layer)
    first_in, second_in = threading.Event(), threading.Event()
    seen = {}

    def first():
        with _jit.parallel_launch():
            first_in.set()
            seen["both inside"] = second_in.wait(timeout=1.0)

    def second():
        first_in.wait(timeout=10)
        with _jit.parallel_launch():
            second_in.set()

    ts = [threading.Thread(target=first), threading.Thread(target=second)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert seen["both inside"] is side_by_side


def test_the_workflow_runs_every_rule_in_process_by_default():
    """Each rule's job is a run: block calling _common.run_script (no script: directive,
    which would start a Python process per job), and the default profile asks Snakemake
    to run those blocks in its threads (and to choose jobs greedily, nothing else)."""
    profile = yaml.safe_load((ROOT / "profiles" / "default" / "config.yaml").read_text())
    assert profile == {"force-use-threads": True, "scheduler": "greedy"}
    rules = sorted((ROOT / "workflow" / "rules").glob("*.smk"))
    text = "\n".join(p.read_text() for p in rules)
    assert "script:" not in text
    scripts = {p.name for p in (ROOT / "workflow" / "scripts").glob("*.py")} - {"_common.py"}
    called = {s for s in scripts if f'run_script("{s}"' in text}
    assert called == scripts


@pytest.mark.skipif(_jit.NO_JIT, reason="one kernel without the compiled kernels")
def test_the_one_thread_kernels_give_the_parallel_kernels_values():
    """A job on one thread calls the serial grid and return-map kernels (no parallel
    kernel to compile on a fresh machine): the same cells, the same values."""
    from springlegs.models import leg
    from springlegs.returnmap import return_map

    g = sl.Grid(n_k=10, n_alpha=10)
    for model, beta0 in [("jcurve", 115.0), ("slip", None)]:
        one = cells_at_speeds(
            model, beta0, [20.0, 29.0], g.k_tilde, g.alpha0, threads=1, convergence=True
        )
        two = cells_at_speeds(
            model, beta0, [20.0, 29.0], g.k_tilde, g.alpha0, threads=2, convergence=True
        )
        for a, b in zip(one, two, strict=True):
            np.testing.assert_array_equal(a, b)
    m = leg("jcurve", 18.75, 115.0)
    _jit.set_threads(1)
    try:
        one = return_map(m, 50.0, 34424.8, n=40)
    finally:
        _jit.set_threads(None)
    two = return_map(m, 50.0, 34424.8, n=40)
    np.testing.assert_array_equal(one.y_next, two.y_next)
    assert one.fixed_points == two.fixed_points


def test_the_end_of_a_run_leaves_no_timer_for_the_exit_to_wait_for():
    fired = threading.Event()
    timer = threading.Timer(60, fired.set)  # like the scheduler's re-evaluation timer
    timer.start()
    try:
        _common.end_of_run()
        timer.join(timeout=5)
        assert not timer.is_alive() and not fired.is_set()
    finally:
        timer.cancel()
        import gc

        gc.unfreeze()


def test_a_process_that_parsed_the_workflow_exits_without_waiting_for_its_timers(tmp_path):
    """A cluster job's Snakemake processes run no onsuccess hook: the exit hook that the
    workflow registers while it is parsed (``_common.exit_without_waits``) cancels the
    scheduler's timers before the interpreter joins its threads, so the process exits
    without waiting for them (here a timer that would write a file after 2 s)."""
    import subprocess

    fired = tmp_path / "fired"
    code = (
        "import sys, threading; sys.path.insert(0, sys.argv[1]); import _common\n"
        "_common.exit_without_waits()\n"
        "threading.Timer(2.0, lambda: open(sys.argv[2], 'w').close()).start()\n"
    )
    scripts = str(ROOT / "workflow" / "scripts")
    subprocess.run([sys.executable, "-c", code, scripts, str(fired)], check=True, timeout=60)
    assert not fired.exists()
    # without the hook the interpreter waits for the timer, which fires
    plain = code.replace("_common.exit_without_waits()\n", "")
    subprocess.run([sys.executable, "-c", plain, scripts, str(fired)], check=True, timeout=60)
    assert fired.exists()

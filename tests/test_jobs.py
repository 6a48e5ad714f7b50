"""The workflow's jobs: Snakemake's ``script:`` directive, a Python process per job, each
rule its own script; a job's stderr in its log and its kernels on its ``threads``."""

import re
import subprocess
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
SCRIPTS = ROOT / "workflow" / "scripts"


def _rules():
    """{rule: its body} of every rule of the workflow."""
    text = "\n".join(p.read_text() for p in sorted((ROOT / "workflow" / "rules").glob("*.smk")))
    parts = re.split(r"^rule (\w+):\n", text, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2], strict=True))


def test_every_rule_runs_its_own_script_through_the_script_directive():
    """No run: blocks: each rule that computes names workflow/scripts/RULE.py in a script:
    directive, every script there serves exactly one rule, and the default profile runs
    jobs as Snakemake does (a process each), choosing them greedily and nothing else."""
    rules = _rules()
    assert not [r for r, body in rules.items() if re.search(r"^\s+run:", body, flags=re.M)]
    scripts = {r: re.search(r'script:\n\s+"\.\./scripts/(\w+)\.py"', b) for r, b in rules.items()}
    with_script = {r: m.group(1) for r, m in scripts.items() if m}
    assert all(r == s for r, s in with_script.items()), with_script
    # the rules without a script only gather targets (and `all`, in the Snakefile)
    assert {r for r in rules if r not in with_script} == {"design", "readings", "optimize"}
    on_disk = {p.stem for p in SCRIPTS.glob("*.py")} - {"_common"}
    assert on_disk == set(with_script.values())
    profile = yaml.safe_load((ROOT / "profiles" / "default" / "config.yaml").read_text())
    assert profile == {"scheduler": "greedy"}


def _job(tmp_path, body, threads=1, log=True):
    """Run ``body`` as a job script would run it (``_common.start`` first), in a process of
    its own, with a stand-in for Snakemake's ``snakemake`` object."""
    logfile = tmp_path / "job.log"
    code = (
        "import sys, types\n"
        f"sys.path.insert(0, {str(SCRIPTS)!r})\n"
        "from _common import start\n"
        f"snakemake = types.SimpleNamespace(log={[str(logfile)] if log else []!r}, "
        f"threads={threads})\n"
        f"start(snakemake, kernels=True)\n{body}"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    return r, logfile


def test_a_job_writes_its_stderr_to_its_log_and_runs_its_kernels_on_its_threads(tmp_path):
    body = "import numba\nprint('to the log', numba.get_num_threads(), file=sys.stderr)\n"
    r, log = _job(tmp_path, body, threads=1)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert log.read_text().splitlines() == ["to the log 1"]


def test_a_failing_job_fails_and_leaves_its_traceback_in_its_log(tmp_path):
    r, log = _job(tmp_path, "raise ValueError('no such leg')\n")
    assert r.returncode == 1
    text = log.read_text()
    assert "Traceback" in text and "ValueError: no such leg" in text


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

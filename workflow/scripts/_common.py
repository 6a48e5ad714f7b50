"""Shared glue of the rule scripts: running one in the Snakemake process, store paths.

Every rule runs its script through :func:`run_script` (a ``run:`` block). With
``--force-use-threads``, which the workflow's default profile (``profiles/default``)
sets, Snakemake runs such a block in one of its own threads: the jobs of a run then
share one Python process, so the packages are imported and the compiled kernels loaded
once per run instead of once per job (about a second each), and the kernels are
compiled once on a fresh machine instead of by the first jobs in parallel. Without it
(``--workflow-profile none``) or on a cluster node, each job runs in a Snakemake process
of its own, as Snakemake does for ``run:`` blocks. The scripts see the same
``snakemake`` object either way (its ``input``, ``output``, ``params``, ``wildcards``,
``threads``, ``log`` and ``rule``); ``springlegs`` and ``paper_checks`` are installed
with the project.
"""

import io
import runpy
import sys
import threading
import traceback
from pathlib import Path
from types import SimpleNamespace

SCRIPTS = Path(__file__).resolve().parent


def store_dir(root_file) -> str:
    """The zarr store whose root metadata file (``STORE/zarr.json``) a rule declares."""
    return str(Path(root_file).parent)


class _ThreadStderr(io.TextIOBase):
    """``sys.stderr`` that writes, in a thread running a job, to that job's log, and
    elsewhere to the stream it replaced (jobs running side by side keep their logs apart)."""

    def __init__(self, default):
        self.default = default
        self._local = threading.local()

    @property
    def target(self):
        return getattr(self._local, "stream", None) or self.default

    def write(self, s):
        return self.target.write(s)

    def flush(self):
        self.target.flush()

    def isatty(self):
        return False

    def fileno(self):
        return self.target.fileno()

    def redirect(self, stream):
        self._local.stream = stream


_STDERR_LOCK = threading.Lock()


def _thread_stderr() -> _ThreadStderr:
    with _STDERR_LOCK:
        if not isinstance(sys.stderr, _ThreadStderr):
            sys.stderr = _ThreadStderr(sys.stderr)
        return sys.stderr


def run_script(script, rule, input, output, params, wildcards, threads, log):  # noqa: A002
    """Run ``workflow/scripts/SCRIPT`` for one job, its stderr in the job's log (if any),
    its numba kernels on the job's ``threads``."""
    from springlegs import _jit

    sm = SimpleNamespace(
        rule=rule,
        input=input,
        output=output,
        params=params,
        wildcards=wildcards,
        threads=threads,
        log=log,
    )
    err = _thread_stderr()
    stream = open(log[0], "w") if log else None  # noqa: SIM115 - closed below
    err.redirect(stream)
    try:
        # numba's thread count is per calling thread: this job's, not its neighbour's
        _jit.set_threads(min(max(int(threads), 1), _jit.numba.config.NUMBA_NUM_THREADS))
        runpy.run_path(str(SCRIPTS / script), init_globals={"snakemake": sm}, run_name="__job__")
    except BaseException:
        if stream is not None:
            traceback.print_exc(file=stream)
        raise
    finally:
        err.redirect(None)
        if stream is not None:
            stream.close()


def exit_without_waits():
    """Have this process's exit skip ~2 s of waits, however its run ends.

    Called while the workflow is parsed (every Snakemake process parses it: a local run's,
    and the two of a cluster job, the sbatch step and the srun step), this runs
    :func:`end_of_run` when the interpreter shuts down, before it joins the threads left
    (``threading._register_atexit``, as ``concurrent.futures`` does; where a Python has no
    such hook nothing changes). A Snakefile ``onsuccess`` would not do: cluster jobs run
    with ``--no-hooks``, and each of their exits waited ~1 s.
    """
    register = getattr(threading, "_register_atexit", None)
    if register is not None:
        try:
            register(end_of_run)
        except RuntimeError:  # the interpreter is already shutting down
            pass


def end_of_run():
    """At the end of a run, spare the exit ~2 s.

    Snakemake's scheduler re-evaluates its job-rate limit with a ``threading.Timer`` of
    1 s, which is not a daemon thread, so the interpreter waits for the last one before it
    exits; the run is over, so they are cancelled. The heap is frozen so that the exit does
    not collect it (0.6 s after a run of the default study).
    """
    import gc

    for t in threading.enumerate():
        if isinstance(t, threading.Timer):
            t.cancel()
    gc.freeze()

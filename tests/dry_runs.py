"""Dry runs after editing files, all in one process (used by tests/workflow.py).

``python dry_runs.py WORKDIR CONFIG SNAKEFILE FILE...``: for each FILE, append a comment
line (Snakemake compares checksums, so a comment is a change), run the real
``snakemake -n --quiet rules`` command line in a child of this process, restore the file (bytes
and modification time). Prints
one JSON object: file -> {rule: jobs}.
"""

import contextlib
import importlib
import json
import multiprocessing
import os
import sys
import tempfile
from pathlib import Path

from snakemake.cli import main

from workflow import dry_run_jobs


@contextlib.contextmanager
def _output_to(tmp):
    """This process's stdout and stderr (the file descriptors: whatever stream objects a
    logger holds, e.g. Snakemake 9.0's handler bound at import) written to ``tmp``."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    os.dup2(tmp.fileno(), 1)
    os.dup2(tmp.fileno(), 2)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])


def dry_run(workdir, config, snakefile) -> dict:
    argv = ["-s", snakefile, "-d", workdir, "--configfile", config, "-n", "--quiet", "rules"]
    with tempfile.TemporaryFile(mode="w+") as tmp:
        failed = None
        with _output_to(tmp):
            try:
                main(argv)
            except SystemExit as e:
                failed = e.code not in (0, None)
        tmp.seek(0)
        out = tmp.read()
    if failed:
        raise RuntimeError(f"snakemake {' '.join(argv)} failed:\n{out}")
    return dry_run_jobs(out)


def _answer(queue, workdir, config, snakefile):
    """A dry run in a forked child: its jobs, and the modules it imported that this
    process had not (in the order they were imported)."""
    before = set(sys.modules)
    try:
        jobs = dry_run(workdir, config, snakefile)
        queue.put((True, jobs, [m for m in sys.modules if m not in before]))
    except Exception as e:  # noqa: BLE001 - reported by the parent
        queue.put((False, str(e), []))


def _in_child(workdir, config, snakefile):
    fork = multiprocessing.get_context("fork")
    answer = fork.SimpleQueue()
    child = fork.Process(target=_answer, args=(answer, workdir, config, snakefile))
    child.start()
    ok, got, imported = answer.get()
    child.join()
    if not ok:
        raise RuntimeError(got)
    return got, imported


def _import_too(names):
    """Import ``names`` here (the modules a dry run imported), so that each later child
    finds them loaded; one that cannot be imported by its name (a module an extension
    creates, say) is left to the children."""
    for name in names:
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001, S112 - the children import it as a run does
            continue


if __name__ == "__main__":
    import paper_checks
    import springlegs

    workdir, config, snakefile, *files = sys.argv[1:]
    out = {}
    # each dry run in a child forked from this process, which imported Snakemake and what
    # the workflow imports once: a run of Snakemake may leave its process's logging shut
    # down (Snakemake 9.0 does). The edits are comments: the modules imported here are
    # what the children would import.
    from snakemake.cli import get_argument_parser

    import paper_checks.claims  # noqa: F401
    import paper_checks.readings  # noqa: F401
    import springlegs.pipeline.config  # noqa: F401
    from springlegs.pipeline.sources import imported_files

    get_argument_parser()  # the plugin registries, filled once
    repo = Path(snakefile).parent
    roots = {  # as workflow/rules/common.smk has them
        "springlegs": Path(springlegs.__file__).parent,
        "paper_checks": Path(paper_checks.__file__).parent,
        "_common": repo / "workflow" / "scripts" / "_common.py",
    }
    for script in (repo / "workflow" / "scripts").glob("*.py"):
        imported_files(script, roots)  # every module parsed once (an edited one again)

    # a first dry run, of the unedited tree: what it imports (numba's typing for a spring's
    # curve check, Snakemake's lazy imports of its parameter check) is imported here once,
    # not again in each child (about 1.2 s of a 1.8 s dry run)
    _, imported = _in_child(workdir, config, snakefile)
    _import_too(imported)
    for f in files:
        p = Path(f)
        original, st = p.read_bytes(), p.stat()
        try:
            p.write_bytes(original + b"\n# a change\n")
            out[f], _ = _in_child(workdir, config, snakefile)
        finally:  # bytes and mtime: Snakemake compares a script's mtime with its outputs
            p.write_bytes(original)
            os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
    print(json.dumps(out))

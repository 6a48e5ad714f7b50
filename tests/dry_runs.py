"""Dry runs after editing files, all in one process (used by tests/workflow.py).

``python dry_runs.py WORKDIR CONFIG SNAKEFILE FILE...``: for each FILE, append a comment
line (Snakemake compares checksums, so a comment is a change), run the real
``snakemake -n --quiet rules`` command line in a child of this process, restore the file (bytes
and modification time). Prints
one JSON object: file -> {rule: jobs}.
"""

import contextlib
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
    try:
        queue.put((True, dry_run(workdir, config, snakefile)))
    except Exception as e:  # noqa: BLE001 - reported by the parent
        queue.put((False, str(e)))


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

    fork = multiprocessing.get_context("fork")
    for f in files:
        p = Path(f)
        original, st = p.read_bytes(), p.stat()
        try:
            p.write_bytes(original + b"\n# a change\n")
            answer = fork.SimpleQueue()
            child = fork.Process(target=_answer, args=(answer, workdir, config, snakefile))
            child.start()
            ok, got = answer.get()
            child.join()
            if not ok:
                raise RuntimeError(got)
            out[f] = got
        finally:  # bytes and mtime: Snakemake compares a script's mtime with its outputs
            p.write_bytes(original)
            os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
    print(json.dumps(out))

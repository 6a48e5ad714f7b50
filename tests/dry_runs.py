"""Dry runs after editing files, all in one process (used by tests/workflow.py).

``python dry_runs.py WORKDIR CONFIG SNAKEFILE FILE...``: for each FILE, append a comment
line (Snakemake compares checksums, so a comment is a change), run the real
``snakemake -n --quiet rules`` command line in this process, restore the file (bytes
and modification time). Prints
one JSON object: file -> {rule: jobs}.
"""

import contextlib
import io
import json
import os
import sys
from pathlib import Path

from snakemake.cli import main

from workflow import dry_run_jobs


def dry_run(workdir, config, snakefile) -> dict:
    buf = io.StringIO()
    argv = ["-s", snakefile, "-d", workdir, "--configfile", config, "-n", "--quiet", "rules"]
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            main(argv)
        except SystemExit as e:
            if e.code not in (0, None):
                msg = f"snakemake {' '.join(argv)} failed:\n{buf.getvalue()}"
                raise RuntimeError(msg) from None
    return dry_run_jobs(buf.getvalue())


if __name__ == "__main__":
    workdir, config, snakefile, *files = sys.argv[1:]
    out = {}
    for f in files:
        p = Path(f)
        original, st = p.read_bytes(), p.stat()
        try:
            p.write_bytes(original + b"\n# a change\n")
            out[f] = dry_run(workdir, config, snakefile)
        finally:  # bytes and mtime: Snakemake also compares a script's mtime with its outputs
            p.write_bytes(original)
            os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
    print(json.dumps(out))

"""Run the project's Snakefile from the tests, as a user would (the real command)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def snakemake(workdir, config, *extra, check=True, snakefile=ROOT / "Snakefile", **popen):
    """``snakemake -s SNAKEFILE -d WORKDIR --configfile CONFIG EXTRA...``.

    With Popen keyword arguments (e.g. ``start_new_session``) it returns the running
    process; otherwise the completed one, asserting success when ``check``.
    """
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(snakefile),
        "-d",
        str(workdir),
        "--configfile",
        str(config),
        *extra,
    ]
    if popen:
        return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **popen)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if check:
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r

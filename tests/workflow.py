"""Run the project's Snakefile from the tests, as a user would (the real command); import
the tools."""

import importlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def tool(name: str):
    """The module ``tools/<name>.py``, imported without leaving tools/ on sys.path."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(ROOT / "tools"))


#: what a copy of the workflow leaves out (generated or environment files)
_IGNORE = shutil.ignore_patterns(
    ".venv", ".git", "results", ".snakemake", "__pycache__", "*.egg-info", ".*cache", "build"
)


def copy_repo(dest: Path) -> Path:
    """A copy of the repository (sources, workflow, config) at ``dest``."""
    shutil.copytree(ROOT, dest, ignore=_IGNORE)
    return dest


def repo_env(repo: Path) -> dict:
    """Environment in which Snakemake and its jobs import the package of ``repo``."""
    env = dict(os.environ)
    # the copy's own packages before the installed ones (springlegs, paper_checks)
    env["PYTHONPATH"] = os.pathsep.join([str(repo / "src"), str(repo), env.get("PYTHONPATH", "")])
    return env


def snakemake(workdir, config, *extra, check=True, snakefile=ROOT / "Snakefile", env=None, **popen):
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
    # run from the workdir: `python -m` puts the current directory first on sys.path, and
    # from a checkout that would import its paper_checks instead of the copy's
    if popen:
        popen = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, **popen}
        return subprocess.Popen(cmd, env=env, cwd=workdir, **popen)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=env, cwd=workdir)
    if check:
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r


def dry_run_jobs(out: str) -> dict:
    """{rule: jobs} from the output of ``snakemake -n --quiet rules``."""
    jobs = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
            jobs[parts[0]] = int(parts[1])
    return jobs


def jobs_after_editing(workdir, config, repo: Path, files) -> dict:
    """{file: {rule: jobs}} that ``snakemake -n`` lists after appending a comment line to
    each file of ``repo`` in turn (restored after each). One process runs all the dry
    runs (tests/dry_runs.py), each forked from it: Snakemake and what a run imports are
    imported once, not in every dry run (BENCHMARKS.md, "The test suite on every core")."""
    r = subprocess.run(
        [
            sys.executable,
            str(Path(__file__).with_name("dry_runs.py")),
            str(workdir),
            str(config),
            str(repo / "Snakefile"),
            *[str(repo / f) for f in files],
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env=repo_env(repo),
        cwd=workdir,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    got = json.loads(r.stdout)
    return {f: got[str(repo / f)] for f in files}

"""The smoke study through the real ``snakemake`` command, end to end (config/smoke.yaml)."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from springlegs.store import read_store

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "config" / "smoke.yaml"


@pytest.fixture(scope="module")
def smoke_run(smoke_workflow):
    return smoke_workflow.workdir


def test_every_output_exists(smoke_run):
    res = smoke_run / "results"
    names = ["slip", "constant-115", "constant-165", "jcurve-115", "jcurve-165"]
    for n in names:
        assert (res / "sweeps" / f"{n}.zarr").is_dir()
        assert (res / "metrics" / f"{n}_per_speed.csv").is_file()
    for f in ("fig4", "fig5", "fig6", "fig7", "fig8"):
        assert (res / "figures" / f"{f}.pdf").read_bytes()[:5] == b"%PDF-"
    for f in ("checks.json", "provenance.json", "replication.md", "walltime.md"):
        assert (res / "report" / f).is_file()


def _jobs_per_rule(bench: Path) -> dict[str, int]:
    """The benchmark files under ``bench`` per rule, read off the folder layout."""
    jobs = {}
    for f in bench.rglob("*.tsv"):
        rule = f.relative_to(bench).parts[0].removesuffix(".tsv")
        jobs[rule] = jobs.get(rule, 0) + 1
    return jobs


def _table(md: Path) -> dict[str, int]:
    rows = md.read_text().splitlines()[4:]
    return {r.split(" | ")[0].strip("| "): int(r.split(" | ")[1]) for r in rows}


def test_walltime_table_has_a_row_per_timed_rule(smoke_run, tmp_path):
    """Each timed rule's jobs are summed under its own name, the one-job rules' too (a
    file directly under benchmarks/rules/ was once counted under a rule called "rules").
    The run's table has the default run's rules; the same function on every benchmark file
    present (those of the readings too, when their tests ran first) has a row for each."""
    from paper_checks.run import walltime_report

    res = smoke_run / "results"
    jobs = _jobs_per_rule(res / "benchmarks" / "rules")
    table = _table(res / "report" / "walltime.md")
    assert "compute_returnmaps" in table and "sweep_chunk" in table
    assert table == {r: jobs[r] for r in table}
    files = sorted(str(f) for f in (res / "benchmarks" / "rules").rglob("*.tsv"))
    walltime_report(files, tmp_path / "walltime.md", tmp_path / "walltime.html")
    assert _table(tmp_path / "walltime.md") == jobs


def test_slurm_resources_has_a_line_per_timed_rule(smoke_run, tmp_path):
    """tools/slurm_resources.py prints a set-resources line per rule under the rule's own
    name (it once printed "compute_returnmaps.tsv", a rule no profile can name), also for a
    copy of the benchmark files in a folder of another name."""
    bench = smoke_run / "results" / "benchmarks" / "rules"
    jobs = _jobs_per_rule(bench)
    copy = tmp_path / "timings"
    shutil.copytree(bench, copy)
    for root in (bench, copy):
        out = subprocess.run(
            [sys.executable, "tools/slurm_resources.py", str(root)],
            capture_output=True,
            text=True,
            check=True,
            cwd=ROOT,
        ).stdout.splitlines()
        assert out[0] == "set-resources:"
        got = {x.split(":")[0].strip(): int(x.split("# ")[1].split(" job")[0]) for x in out[1:]}
        assert got == jobs


def test_merged_store_matches_library(smoke_run, smoke_workflow):
    import springlegs as sl

    ds = read_store(smoke_run / "results" / "sweeps" / "jcurve-115.zarr")
    assert list(ds.v0.values) == [5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
    from springlegs.pipeline.config import sweep_params
    from springlegs.store import config_hash

    # the store's hash is comparable with the configuration's (issue 9)
    assert ds.attrs["sweep_hash"] == config_hash(sweep_params(smoke_workflow.study, "jcurve-115"))
    assert ds.attrs["git_commit"]
    for key in ("springlegs_version", "numba_version", "numpy_version", "zarr_version"):
        assert key in ds.attrs
    study = smoke_workflow.study
    steps, fall = sl.grid_at_speed(
        "jcurve",
        115.0,
        7.0,
        sl.Grid(**study["grid"]),
        max_steps=study["max_steps"],
        integrator=sl.Integrator(**study["integrator"]),
    )
    np.testing.assert_array_equal(ds.steps.sel(v0=7.0).values, steps)
    np.testing.assert_array_equal(ds.fall.sel(v0=7.0).values, fall)


def test_report_lists_every_claim(smoke_run):
    checks = json.loads((smoke_run / "results" / "report" / "checks.json").read_text())
    ids = set(checks)
    assert ids == {f"C{i}" for i in range(1, 11)} | {f"Q{i}" for i in range(1, 10)}
    for c in checks.values():
        assert {"claim", "published", "measured", "tolerance", "verdict"} <= set(c)
        assert c["verdict"] in (
            "reproduced",
            "reproduced within tolerance",
            "not reproduced",
            "not evaluated",
        )
    md = (smoke_run / "results" / "report" / "replication.md").read_text()
    assert "Figure 9" in md and "| C8 |" in md


def test_every_store_opens_without_a_warning(smoke_run):
    """Issue 10: xr.open_zarr warned twice per store (no consolidated metadata, Snakemake's
    .snakemake_timestamp inside the hierarchy)."""
    import subprocess
    import sys

    stores = sorted((smoke_run / "results" / "sweeps").glob("*.zarr"))
    assert len(stores) == 5
    for s in stores:
        assert sorted(p.name for p in s.iterdir()) == [
            "alpha0",
            "fall",
            "k_tilde",
            "steps",
            "v0",
            "zarr.json",
        ]
        code = f"import xarray as xr; xr.open_zarr({str(s)!r}).steps.values"
        r = subprocess.run(
            [sys.executable, "-W", "error", "-c", code], capture_output=True, text=True
        )
        assert r.returncode == 0 and r.stderr == "", r.stderr
    assert not list((smoke_run / "results" / "sweeps" / "chunks").rglob("*.zarr"))  # temp()


def test_stores_carry_cf_metadata(smoke_run):
    import xarray as xr

    from springlegs import Fall

    ds = xr.open_zarr(smoke_run / "results" / "sweeps" / "jcurve-115.zarr")
    assert ds.fall.attrs["flag_values"] == [int(f) for f in Fall]
    assert ds.fall.attrs["flag_meanings"].split() == [f.name for f in Fall]
    for v in (*ds.data_vars, *ds.coords):
        assert ds[v].attrs["long_name"] and "units" in ds[v].attrs, v
    units = {k: ds.attrs[f"{k}_units"] for k in ("m", "g", "l0", "y0", "beta0")}
    assert units == {"m": "kg", "g": "m s-2", "l0": "m", "y0": "m", "beta0": "deg"}


def test_the_report_has_a_section_per_claim_and_lists_the_deviations(smoke_run):
    """Issue 10 §3: every claim in its own section; the deviations apart, each with a
    computed finding; published values as printed."""
    checks = json.loads((smoke_run / "results" / "report" / "checks.json").read_text())
    md = (smoke_run / "results" / "report" / "replication.md").read_text()
    for cid, c in checks.items():
        assert f"### {cid}: {c['claim']}" in md
        assert f"- Where in the paper: {c['where']}" in md
    devs = md.split("## Deviations")[1].split("## Every claim")[0]
    listed = {line.split("**")[1] for line in devs.splitlines() if line.startswith("- **")}
    assert listed == {cid for cid, c in checks.items() if c["verdict"] == "not reproduced"}
    for cid in listed:
        assert checks[cid]["finding"] and checks[cid]["finding"] in devs
    c6 = md.split("### C6:")[1].split("###")[0]
    assert "slip: 3.8, 3.8" in c6 and "3.80" not in c6  # as the paper prints it
    html = (smoke_run / "results" / "report" / "replication.html").read_text()
    assert html.count("<h3>") == len(checks) and "<table>" in html

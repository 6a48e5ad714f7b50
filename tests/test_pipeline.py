"""The smoke study through the real ``snakemake`` command, end to end (config/smoke.yaml)."""

import json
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


def test_merged_store_matches_library(smoke_run, smoke_workflow):
    import springlegs as sl

    ds = read_store(smoke_run / "results" / "sweeps" / "jcurve-115.zarr")
    assert list(ds.v0.values) == [5.0, 7.0, 9.0]
    from springlegs.pipeline.config import sweep_params
    from springlegs.store import config_hash

    # the store's hash is comparable with the configuration's (issue 9)
    assert ds.attrs["sweep_hash"] == config_hash(sweep_params(smoke_workflow.study, "jcurve-115"))
    assert ds.attrs["git_commit"]
    for key in ("springlegs_version", "numba_version", "numpy_version", "zarr_version"):
        assert key in ds.attrs
    steps, fall = sl.grid_at_speed(
        "jcurve",
        115.0,
        7.0,
        sl.Grid(0, 50, 8, 30, 90, 8),
        max_steps=10,
        integrator=sl.Integrator(1e-10, 1e-12),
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

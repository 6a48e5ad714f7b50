"""Issue 9 §2: a store is what it says it is. Every stage that reads a sweep store checks
it against what the configuration says it must hold, and names the path and the first
mismatch; inputs are the paths a stage is given, nothing it rebuilds itself."""

import json
import shutil

import numpy as np
import pytest
import xarray as xr

import springlegs as sl
from paper_checks.providers import ResultsProvider
from paper_checks.readings import Context, group_readings, run_group_reading
from paper_checks.run import check_claims
from springlegs import store
from springlegs.pipeline import figures, styles
from springlegs.pipeline.config import speeds as config_speeds
from springlegs.pipeline.config import sweep_params, validate
from springlegs.pipeline.jobs.metrics import sweep_metrics
from workflow import ROOT

GRID = sl.Grid(0, 50, 8, 30, 90, 8)
INTEG = sl.Integrator(1e-10, 1e-12)


def _params(model="jcurve", beta0=115.0, grid=GRID, max_steps=10, mc=0.3):
    return sl.simulate.sweep_parameters(model, beta0, grid, max_steps, 1.0, INTEG, mc)


def _store(tmp_path, name, model="jcurve", beta0=115.0, speeds=(5.0, 7.0), **kw):
    grid = kw.pop("grid", GRID)
    ds = store.sweep(
        model, beta0, list(speeds), grid, kw.pop("max_steps", 10), 1.0, INTEG, progress=False, **kw
    )
    return store.write_store(ds, tmp_path / name)


@pytest.mark.parametrize(
    "written, message",
    [
        # issue 9: a slip 8x8 store written over jcurve-115.zarr flowed into the metrics
        (
            dict(model="slip", beta0=None),
            "holds model = 'slip', but the configuration says 'jcurve'",
        ),
        (dict(beta0=165.0), "holds beta0 = 165.0, but the configuration says 115.0"),
        (dict(max_steps=12), "holds max_steps = 12"),
        (dict(max_compression=0.31), "holds max_compression = 0.31"),
        (dict(grid=sl.Grid(0, 50, 8, 30, 90, 9)), "holds grid.n_alpha = 9"),
        (dict(speeds=(5.0, 9.0)), r"holds the speeds v0 = \[5.0, 9.0\].*missing \[7.0\]"),
    ],
)
def test_metrics_stage_refuses_a_store_that_is_not_the_configured_one(tmp_path, written, message):
    path = _store(tmp_path, "jcurve-115.zarr", **written)
    with pytest.raises(store.StoreError, match=message) as e:
        sweep_metrics(str(path), _params(), [5.0, 7.0], str(tmp_path / "a"), str(tmp_path / "b"))
    assert str(path) in str(e.value)
    assert not (tmp_path / "a").exists()


def test_a_store_with_matching_attributes_but_other_values_is_caught_by_its_hash(tmp_path):
    """Attributes edited to look right: the coordinates or the sweep_hash still tell."""
    path = _store(tmp_path, "s.zarr", beta0=140.0)
    ds = store.read_store(path)
    ds.attrs["beta0"] = 115.0  # as if edited by hand
    with pytest.raises(store.StoreError, match="sweep_hash"):
        store.check_store(ds, path, _params(), [5.0, 7.0])
    ds = store.read_store(_store(tmp_path, "t.zarr"))
    ds = ds.assign_coords(k_tilde=ds.k_tilde.values * 2)
    with pytest.raises(store.StoreError, match="coordinate k_tilde is not the configured grid"):
        store.check_store(ds, path, _params(), [5.0, 7.0])


def test_a_matching_store_passes_every_stage(tmp_path):
    path = _store(tmp_path, "s.zarr")
    ds = store.check_store(store.read_store(path), path, _params(), [5.0, 7.0])
    assert ds.attrs["sweep_hash"] == store.config_hash(_params())
    sweep_metrics(str(path), _params(), [5.0, 7.0], str(tmp_path / "a"), str(tmp_path / "b"))
    assert (tmp_path / "a").read_text().startswith("v0,stable_cells")


def test_config_and_store_hashes_agree(tmp_path):
    """The canonical parameters make a config's ints (beta0: 115) and a store's floats
    hash alike, so a store's sweep_hash is comparable with the configuration."""
    cfg = {
        **yaml_config(),
        "grid": {"k_min": 0, "k_max": 50, "n_k": 8, "alpha_min": 30, "alpha_max": 90, "n_alpha": 8},
        "max_steps": 10,
        "integrator": {"rtol": 1e-10, "atol": 1e-12},
    }
    path = _store(tmp_path, "s.zarr")
    assert store.read_store(path).attrs["sweep_hash"] == store.config_hash(
        sweep_params(cfg, "jcurve-115")
    )


def yaml_config():
    import yaml

    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_merge_refuses_a_foreign_chunk(tmp_path):
    a = _store(tmp_path, "a.zarr", speeds=(5.0,))
    b = _store(tmp_path, "b.zarr", speeds=(7.0,), beta0=140.0)
    with pytest.raises(store.StoreError, match=r"b\.zarr: holds beta0 = 140.0"):
        store.merge_stores([a, b], tmp_path / "m.zarr", expected=_params(), speeds=[5.0, 7.0])
    with pytest.raises(store.StoreError, match=r"m\.zarr: holds the speeds"):
        store.merge_stores([a], tmp_path / "m.zarr", expected=_params(), speeds=[5.0, 7.0])
    assert not (tmp_path / "m.zarr").exists()


def test_figure_and_claims_stages_check_their_stores(tmp_path):
    good = _store(tmp_path, "good.zarr")
    bad = _store(tmp_path, "bad.zarr", model="slip", beta0=None)
    expected = {"jcurve-115": _params(), "slip": _params()}
    stores = {"jcurve-115": good, "slip": bad}
    with pytest.raises(store.StoreError, match=r"bad\.zarr: holds model = 'slip'"):
        figures.plot_fig6(
            stores,
            tmp_path / "f.pdf",
            [5.0],
            styles.styles({"jcurve-115": {"model": "jcurve", "beta0": 115}}, {}),
            expected=expected,
            speeds=[5.0, 7.0],
        )
    with pytest.raises(store.StoreError, match=r"bad\.zarr: holds model = 'slip'"):
        ResultsProvider(stores, {}, tmp_path / "forces.csv", expected, [5.0, 7.0])


# ------------------------------------------------------------- declared inputs only
def test_claims_and_readings_read_only_the_paths_they_are_given(smoke_workflow, tmp_path):
    """Issue 9: check_claims and the default run's readings were handed "results" and
    rebuilt paths. Given the smoke run's files under other names, in another directory,
    they give the same checks.json and reading files as the workflow did."""
    res = smoke_workflow.workdir / "results"
    study = smoke_workflow.study
    validate(study, root=ROOT)
    names = list(study["configurations"])
    moved = tmp_path / "elsewhere"
    moved.mkdir()
    stores, per_speed = {}, {}
    for i, n in enumerate(names):
        stores[n] = shutil.copytree(res / "sweeps" / f"{n}.zarr", moved / f"s{i}.zarr")
        per_speed[n] = shutil.copy(res / "metrics" / f"{n}_per_speed.csv", moved / f"p{i}.csv")
    rms = {
        r: shutil.copy(res / "returnmaps" / f"{r}.json", moved / f"rm-{r}")
        for r in study["returnmaps"]
    }
    forces = shutil.copy(res / "metrics" / "fig4_forces.csv", moved / "f.csv")
    params = {n: sweep_params(study, n) for n in names}
    speeds = config_speeds(study)
    registry = ROOT / "paper_checks" / "claims.yaml"
    import yaml

    reg = yaml.safe_load(registry.read_text())
    reading_files = []
    ctx = Context(reg, params, speeds, study["grid"], per_speed, stores={**stores})
    for g in ("noise", "explain"):
        for r in group_readings(study, g):
            out = moved / f"reading-{g}-{r['slug']}"
            run_group_reading(g, r, ctx, out)
            assert out.read_bytes() == (res / "readings" / g / f"{r['slug']}.json").read_bytes()
            reading_files.append(out)
    assert reading_files  # the smoke study has a noise reading
    from springlegs.pipeline.config import study_of

    check_claims(
        study_of(study),
        registry,
        stores,
        rms,
        forces,
        reading_files,
        [],
        params,
        speeds,
        moved / "checks.json",
        moved / "report.md",
    )
    assert json.loads((moved / "checks.json").read_text()) == json.loads(
        (res / "report" / "checks.json").read_text()
    )


def test_stored_parameters_round_trip(tmp_path):
    path = _store(tmp_path, "s.zarr")
    assert store.stored_parameters(store.read_store(path)) == _params()
    assert np.array_equal(xr.open_zarr(path, consolidated=False).v0.values, [5.0, 7.0])


def test_no_compression_bound_means_none_in_sweep_as_everywhere():
    """`store.sweep(max_compression=None)` ran under the 0.3 bound, while the leg, the
    config readings and the stored parameters read None as no bound."""
    kw = dict(grid=sl.Grid(20, 45, 3, 40, 70, 3), max_steps=5, progress=False)
    free = store.sweep("jcurve", 115.0, [29.0], max_compression=None, **kw)
    bound = store.sweep("jcurve", 115.0, [29.0], **kw)
    assert free.attrs["max_compression"] is None and bound.attrs["max_compression"] == 0.3
    assert (bound.fall.values == int(sl.Fall.OVER_COMPRESSION)).any()
    assert not (free.fall.values == int(sl.Fall.OVER_COMPRESSION)).any()

"""Config validation: every bad value stops the run with a message naming the key."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from paper_checks.claims import RegistryError, check_registry
from springlegs.pipeline.config import ConfigError, batches, chunks, speeds, validate
from workflow import snakemake

ROOT = Path(__file__).resolve().parents[1]

BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
REGISTRY = yaml.safe_load((ROOT / "paper_checks" / "claims.yaml").read_text())


def _with(path, value):
    c = copy.deepcopy(BASE)
    d = c
    for k in path[:-1]:
        d = d[k]
    if value is _DELETE:
        del d[path[-1]]
    else:
        d[path[-1]] = value
    return c


_DELETE = object()

CASES = [
    (("colour",), "red", "colour"),
    (("grid", "n_q"), 3, "n_q"),
    (("max_steps",), "fifty", "max_steps"),
    (("configurations", "jcurve-115", "model"), "kangaroo", "model"),
    (("configurations", "jcurve-115", "beta0"), 180, "beta0"),
    (("configurations", "jcurve-115", "beta0"), 0, "beta0"),
    (("configurations", "jcurve-115", "beta0"), _DELETE, "beta0"),
    (("speeds", "start"), 0, "speeds.start"),
    (("speeds", "stop"), -4, "speeds.stop"),
    (("speeds", "stop"), math.inf, "speeds.stop"),
    (("speeds", "start"), math.nan, "speeds.start"),
    (("grid", "n_k"), 1, "grid.n_k"),
    (("grid", "n_alpha"), 1, "grid.n_alpha"),
    (("grid", "k_max"), -1, "grid.k_max"),
    (("grid", "alpha_max"), 20, "grid.alpha_max"),
    (("grid", "k_min"), 60, "grid.k_max"),  # reversed bounds: k_min 60 > k_max 50
    (("max_steps",), 0, "max_steps"),
    (("max_compression",), 1.0, "max_compression"),
    (("max_compression",), 0, "max_compression"),
    (("speeds_per_job",), 0, "speeds_per_job"),
    (("configurations_per_job",), 0, "configurations_per_job"),
    (("configurations_per_job",), 1.5, "configurations_per_job"),
    (("integrator", "rtol"), 0, "integrator.rtol"),
    # issue 9: .nan passed `snakemake -n` and failed inside the jobs
    (("y0",), math.nan, "y0"),
    (("max_compression",), math.nan, "max_compression"),
    (("returnmaps", "fig8", "k_tilde"), math.nan, "returnmaps.fig8.k_tilde"),
    (("returnmaps", "fig8", "alpha0"), [44, math.inf], "returnmaps.fig8.alpha0.1"),
    (
        ("readings", "noise", "integrator", "dop853-rtol1e-9", "atol"),
        math.inf,
        "readings.noise.integrator.dop853-rtol1e-9.atol",
    ),
    (
        ("readings", "explain", "integrator", "dop853-rtol1e-6", "rtol"),
        0,
        "readings.explain.integrator.dop853-rtol1e-6.rtol",
    ),
    (("readings", "noise", "grid"), [127], "readings.noise"),  # the grid is no noise knob
    # the key of earlier versions points to where it went
    (("variants",), {"rtol-1e-9": {"kind": "noise"}}, "variants: now readings.noise"),
    # issue 9: 40000 steps overflowed the int16 store (stored -25536, "0 stable cells")
    (("max_steps",), 32768, "max_steps"),
    # issue 9: SLIP has no knee angle; it was silently ignored
    (("configurations", "slip", "beta0"), 115, "configurations.slip.beta0"),
    (("returnmaps", "fig8", "model"), "slip", "returnmaps.fig8.beta0"),
    (("returnmaps", "fig8", "beta0"), _DELETE, "returnmaps.fig8.beta0"),
    # duplicate values in a return map's lists would draw the same curve twice
    (("returnmaps", "fig7b", "v0"), [25, 25], "returnmaps.fig7b.v0"),
    # issue 9: grids whose arrays cannot fit in memory are refused before any job
    (("grid", "n_k"), 1000000, "grid.n_k x grid.n_alpha"),
]


@pytest.mark.parametrize("path,value,key", CASES)
def test_bad_config_names_the_key(path, value, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        validate(_with(path, value), root=ROOT)


def test_default_and_smoke_configs_are_valid():
    validate(copy.deepcopy(BASE), root=ROOT)
    check_registry(REGISTRY, BASE)
    smoke = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    validate(smoke, root=ROOT)
    check_registry(REGISTRY, smoke)


def test_speeds_and_chunks():
    s = speeds(BASE)
    assert s[0] == 1.0 and s[-1] == 100.0 and len(s) == 100
    ch = chunks(BASE)
    assert sorted(sum(ch, [])) == s and all(len(c) <= BASE["speeds_per_job"] for c in ch)
    assert len({len(c) for c in ch}) == 1  # balanced jobs


@pytest.mark.parametrize("k", [1, 2, 3, 5, 7])
def test_batches_take_every_configuration_once_in_order(k):
    names = [f"c{i}" for i in range(5)]
    b = batches({"configurations_per_job": k}, names)
    assert [n for ns in b.values() for n in ns] == names
    assert all(1 <= len(ns) <= k for ns in b.values()) and len(b) == -(-5 // k)
    for bid, ns in b.items():  # one configuration: its name; several: first..last
        assert bid == (ns[0] if len(ns) == 1 else f"{ns[0]}..{ns[-1]}")
    assert batches({}, names) == {n: [n] for n in names}  # the default: one each


@pytest.mark.parametrize(
    "mutate,match",
    [
        (lambda r: r.update({"c11": r["C1"]}), "'c11' is not a capital letter and a number"),
        (lambda r: r["Q8"].update({"explorashuns": []}), "Q8: unknown key.*'explorashuns'"),
        (lambda r: r["Q7"].pop("by"), "Q7: kind returnmap_fixed_points needs key 'by'"),
        (lambda r: r["C8"].update({"v0": "29"}), r"C8\.v0: expected a speed"),
        (lambda r: r["C9"].update({"published": True}), r"C9\.published: expected configuration"),
        (lambda r: r["Q6"].update({"published": 205}), r"Q6\.published: expected true or false"),
        (lambda r: r["Q7"].update({"claim": "E = {map.enrgy} J"}), "Q7.claim: bad placeholder"),
        (lambda r: r["C1"].update({"claim": "at {k_tilda}"}), "C1.claim: bad placeholder"),
        (lambda r: r["C1"]["published"].update({"jcurve-999": [1, 2]}), "jcurve-999"),
        (lambda r: r["Q2"]["configurations"].append("walker"), "walker"),
        (lambda r: r["Q7"].update({"returnmap": "fig99"}), "fig99"),
        (lambda r: r["C1"].update({"kind": "vibes"}), "vibes"),
        (lambda r: r["C8"].pop("published"), "published"),
        (lambda r: r["C8"].pop("grid"), "C8: kind stable_cells needs key 'grid'"),
        (lambda r: r["C6"].update({"grid": {"n_k": 64}}), r"C6\.grid: expected a grid"),
    ],
)
def test_bad_registry_names_the_entry(mutate, match):
    reg = copy.deepcopy(REGISTRY)
    mutate(reg)
    with pytest.raises(RegistryError, match=match):
        check_registry(reg, BASE)


def test_a_study_without_the_knee_angles_of_fig4s_claim_is_refused_naming_it():
    """Q1 reads Fig. 4's forces at beta0 = 115/140/165 deg, and the forces table holds the
    angles of figures.fig4_beta0: a study drawing others is refused before any job, naming
    the claim and the angles (check_claims failed on it with a KeyError)."""
    cfg = copy.deepcopy(BASE)
    cfg["figures"]["fig4_beta0"] = [115, 130, 150]
    with pytest.raises(
        RegistryError,
        match=r"Q1: reads Fig\. 4's forces at beta0 = 140/165 deg, which figures\.fig4_beta0 "
        r"\(115/130/150\) does not draw \(a study of your own keeps what the claims read",
    ):
        check_registry(REGISTRY, cfg)
    cfg["figures"]["fig4_beta0"] = [165, 130, 140.0, 115]  # any order, others beside
    check_registry(REGISTRY, cfg)


@pytest.mark.parametrize(
    "name, leg, message",
    [
        ("jcurve-115", {"model": "jcurve", "beta0": 140}, "is jcurve at beta0 = 140 deg"),
        ("slip", {"model": "constant", "beta0": 115}, "is constant at beta0 = 115 deg"),
        ("constant-115", {"model": "jcurve", "beta0": 115}, "is jcurve at beta0 = 115 deg"),
        ("slip", {"model": "slip", "beta0": 115}, "is slip at beta0 = 115 deg"),
        (
            "slip",
            {"model": "slip", "spring": {"kind": "pchip", "points": "x"}},
            "is slip with a spring as data",
        ),
        (
            "constant-115",
            {"model": "segmented", "beta0": 115, "spring": {"kind": "pchip", "points": "x"}},
            "is segmented at beta0 = 115 deg with a spring as data",
        ),
        ("jcurve-115", {"beta0": 115}, "is ? at beta0 = 115 deg"),  # no model (schema's job)
    ],
)
def test_a_paper_leg_the_claims_read_must_be_the_leg_its_name_says(name, leg, message):
    """The claims read the paper's legs by name: a study that keeps the name and changes
    the leg (jcurve-115 at 140 deg) had its claims judged on another leg as the paper's.
    It is refused before any job, naming the configuration and the leg its name says."""
    cfg = copy.deepcopy(BASE)
    cfg["configurations"][name] = leg
    with pytest.raises(RegistryError) as ex:
        check_registry(REGISTRY, cfg)
    want = {"slip": "slip", "jcurve-115": "jcurve at beta0 = 115 deg"}.get(
        name, "constant at beta0 = 115 deg"
    )
    assert f"configuration {name!r} {message}, not the paper's leg its name says ({want})" in str(
        ex.value
    )
    assert str(ex.value).endswith("(a study of your own adds its legs under names of their own)")
    # the same leg under a name of its own beside the paper's is a study's own
    cfg = copy.deepcopy(BASE)
    cfg["configurations"]["my-" + name] = leg
    check_registry(REGISTRY, cfg)
    # a max_compression of its own is a reading of the leg, not another leg
    cfg["configurations"]["jcurve-115"] = {
        "model": "jcurve",
        "beta0": 115.0,
        "max_compression": 0.31,
    }
    check_registry(REGISTRY, cfg)


def test_max_steps_boundary_is_what_the_store_holds():
    """The schema's bound is the library's (the int16 steps), and both ends are accepted."""
    import numpy as np

    from springlegs.simulate import MAX_STEPS_LIMIT

    assert MAX_STEPS_LIMIT == np.iinfo(np.int16).max
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    assert schema["properties"]["max_steps"]["maximum"] == MAX_STEPS_LIMIT
    for n in (1, MAX_STEPS_LIMIT):
        validate(_with(("max_steps",), n), root=ROOT)


def test_a_broken_yaml_file_is_named(tmp_path):
    from springlegs.pipeline.config import load_yaml

    bad = tmp_path / "claims.yaml"
    bad.write_text("C1:\n  claim: [unclosed\n  kind: speed_range\n")
    with pytest.raises(ConfigError, match=r"claims\.yaml: not valid YAML at line 3"):
        load_yaml(bad)


#: a few representative cases through the real `snakemake -n` (the rest run in-process above,
#: through the same `validate` the Snakefile calls)
SNAKEMAKE_CASES = [
    c for c in CASES if c[2] in ("colour", "y0", "configurations.slip.beta0") or c[1] == 32768
]


@pytest.mark.parametrize("path,value,key", SNAKEMAKE_CASES)
def test_snakemake_dry_run_stops_before_any_job(tmp_path, path, value, key):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(_with(path, value)))
    _assert_snakemake_refuses(tmp_path, cfg, key.split(".")[-1])


def test_snakemake_refuses_a_bad_registry(tmp_path):
    reg = copy.deepcopy(REGISTRY)
    reg["C1"]["published"] = {"jcurve-999": [5, 76]}
    (tmp_path / "claims.yaml").write_text(yaml.safe_dump(reg))
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(_with(("claims_registry",), str(tmp_path / "claims.yaml"))))
    _assert_snakemake_refuses(tmp_path, cfg, "jcurve-999")


def _assert_snakemake_refuses(tmp_path, cfg, key):
    r = snakemake(tmp_path, cfg, "-n", check=False)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert "invalid configuration" in out and key in out
    assert "Traceback" not in out
    # one line, message first: all but Snakemake's own profile notice
    lines = [x for x in out.splitlines() if not x.startswith("Using workflow specific profile")]
    assert len(lines) == 1 and lines[0].startswith("invalid configuration: "), out
    assert not (tmp_path / "results").exists()


def test_study_work_is_what_the_sweep_jobs_compute(tmp_path):
    """The study's work list (benchmarks, tools/compare_tolerances.py) gives, per
    configuration, the same cells as the sweep job writes, per-configuration keys included."""
    from springlegs.pipeline.config import study_work
    from springlegs.pipeline.jobs.sweep import chunk_store, sweep_batch, sweep_chunk
    from springlegs.simulate import sweep_cells
    from springlegs.store import read_store

    cfg = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    cfg["configurations"] = {
        "constant-165": {"model": "constant", "beta0": 165},
        "jcurve-115-loose": {"model": "jcurve", "beta0": 115, "max_compression": 0.25},
    }
    work = study_work(cfg)
    assert [w[0] for w in work] == list(cfg["configurations"])
    assert work[1][1]["max_compression"] == 0.25 and work[1][2] == speeds(cfg)
    # one job of both configurations (configurations_per_job: 2), and a job for each
    sweep_batch(str(tmp_path / "job"), [{"name": n, "sweep": p, "speeds": v} for n, p, v in work])
    for name, params, v in work:
        sweep_chunk(str(tmp_path / f"{name}.zarr"), params, v)
        s, f = sweep_cells(params, v)
        for path in (tmp_path / f"{name}.zarr", chunk_store(str(tmp_path / "job"), name)):
            ds = read_store(path)
            assert (s == ds.steps.values).all() and (f == ds.fall.values).all()
    # the bound is applied: the loose configuration falls in more cells than at 0.3
    p = dict(work[1][1], max_compression=0.3)
    assert (sweep_cells(work[1][1], work[1][2])[0] < sweep_cells(p, work[1][2])[0]).any()


def test_a_return_map_of_a_spring_given_as_data():
    """A return map takes a spring as data as a configuration does, checked as a curve,
    its errors naming the map's key; the map's curves are that leg's."""
    from springlegs.models import leg
    from springlegs.pipeline.jobs.returnmap import returnmap_curves
    from springlegs.returnmap import energy_of, extended_map
    from springlegs.simulate import Integrator

    spring = {"points": [[0, 0], [0.5, 0.25], [1, 1]], "interpolation": "pchip"}
    spec = {"model": "segmented", "beta0": [115], "k_tilde": 40, "alpha0": [50], "v0": [29]}
    cfg = copy.deepcopy(BASE)
    cfg["returnmaps"]["knee-data"] = {**spec, "spring": spring}
    validate(cfg, root=ROOT)
    (curve,) = returnmap_curves(cfg["returnmaps"]["knee-data"], 12, 1.0)
    m = leg("segmented", 40, 115, spring=spring)
    y, y_next, *_ = extended_map(m, 50, energy_of(m, 29), 12, 1.0, Integrator())
    np.testing.assert_array_equal(np.array(curve["y_next"], dtype=float), y_next)  # None: NaN
    np.testing.assert_array_equal(curve["y"], y)
    (jcurve,) = returnmap_curves({**spec, "model": "jcurve"}, 12, 1.0)
    assert jcurve["y_next"] != curve["y_next"]  # the spring is not dropped
    bad = copy.deepcopy(cfg)  # rising points, a falling curve between them
    bad["returnmaps"]["knee-data"]["spring"]["points"] = [[0, 0], [0.1, 0.9], [0.2, 0.9], [1, 1]]
    bad["returnmaps"]["knee-data"]["spring"]["interpolation"] = "polynomial"
    with pytest.raises(ConfigError, match=r"^config key returnmaps\.knee-data\.spring\.points: "
                       r"the polynomial curve through the points falls"):  # fmt: skip
        validate(bad, root=ROOT)
    bad = copy.deepcopy(cfg)
    del bad["returnmaps"]["knee-data"]["spring"]
    with pytest.raises(ConfigError, match=r"returnmaps\.knee-data\.spring\.points: is required"):
        validate(bad, root=ROOT)


def test_a_configuration_with_a_spring_given_as_data():
    """A new leg needs no code: model segmented with spring points; its errors name the key."""
    table1 = [[0, 0], [0.25, 0.04], [0.5, 0.17], [0.75, 0.48], [1, 1]]
    cfg = copy.deepcopy(BASE)
    cfg["configurations"]["j-data"] = {
        "model": "segmented",
        "beta0": 115,
        "spring": {"points": table1},
    }
    validate(cfg, root=ROOT)
    from springlegs.pipeline.config import sweep_params

    p = sweep_params(cfg, "j-data")
    assert p["spring"] == {"points": [[float(x), float(y)] for x, y in table1],
                           "interpolation": "polynomial"}  # fmt: skip
    assert "spring" not in sweep_params(cfg, "jcurve-115")
    bad = copy.deepcopy(cfg)
    bad["configurations"]["j-data"]["spring"]["points"][2] = [0.5, 0.01]
    with pytest.raises(ConfigError, match=r"^config key configurations\.j-data\.spring\.points: "
                       r"point 3 y = 0\.01 is below point 2's 0\.04"):  # fmt: skip
        validate(bad, root=ROOT)
    bad = copy.deepcopy(cfg)  # rising points, a falling curve between them (issue 25)
    bad["configurations"]["j-data"]["spring"]["points"] = [[0, 0], [0.1, 0.9], [0.2, 0.9], [1, 1]]
    with pytest.raises(ConfigError, match=r"^config key configurations\.j-data\.spring\.points: "
                       r"the polynomial curve through the points falls on x in "
                       r"\[0\.1485, 0\.7161\]"):  # fmt: skip
        validate(bad, root=ROOT)
    bad = copy.deepcopy(cfg)  # the curve beyond its last point, where the bound lets it go
    bad["configurations"]["j-data"]["max_compression"] = 0.9
    key = r"^config key configurations\.j-data\.spring\.points: "
    with pytest.raises(ConfigError, match=key + r"the polynomial curve .* falls on x in \[2\.101"):
        validate(bad, root=ROOT)
    bad = copy.deepcopy(cfg)
    del bad["configurations"]["j-data"]["spring"]
    with pytest.raises(ConfigError, match=r"configurations\.j-data\.spring\.points: is required"):
        validate(bad, root=ROOT)


def test_a_figure_only_setting_leaves_the_report_hash_so_the_drift_check_compares():
    """Issue 24: after editing figures.fig6_speeds, `paper_checks verify` said "nothing
    compared" and passed. Fig. 6's speeds reach no claim; Fig. 4's knee angles are the
    force table Q1 reads, so they stay in the hash."""
    from springlegs.pipeline.config import study_of
    from springlegs.store import config_hash

    h = config_hash(study_of(BASE))
    cfg = copy.deepcopy(BASE)
    cfg["figures"]["fig6_speeds"] = [5, 9]
    assert config_hash(study_of(cfg)) == h
    cfg["figures"]["fig4_beta0"] = [115]
    assert config_hash(study_of(cfg)) != h
    assert study_of(BASE)["figures"] == {"fig4_beta0": BASE["figures"]["fig4_beta0"]}

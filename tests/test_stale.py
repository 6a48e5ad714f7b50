"""Outputs of names the config no longer has (issue 25 §4): listed, removed on request."""

import copy
import subprocess
import sys

import yaml

from paper_checks.readings import group_readings
from paper_checks.stale import stale_outputs
from springlegs.pipeline.config import load_yaml
from workflow import ROOT, copy_repo, repo_env, snakemake

SMOKE = load_yaml(ROOT / "config" / "smoke.yaml")


def _slugs(cfg, group):
    return [r["slug"] for r in group_readings(cfg, group)]


def _results(tmp_path, sweeps, returnmaps, noise, old_variants=()):
    r = tmp_path / "results"
    for n in sweeps:
        (r / "sweeps" / f"{n}.zarr").mkdir(parents=True)
        (r / "sweeps" / f"{n}.zarr" / "zarr.json").write_text("{}")
        (r / "metrics").mkdir(exist_ok=True)
        for kind in ("per_speed", "per_k"):
            (r / "metrics" / f"{n}_{kind}.csv").write_text("v0\n")
    (r / "metrics" / "fig4_forces.csv").write_text("compression\n")
    for folder, names in (
        ("returnmaps", returnmaps),
        ("readings/noise", noise),
        ("variants", old_variants),  # an earlier version's
    ):
        (r / folder).mkdir(parents=True)
        for n in names:
            (r / folder / f"{n}.json").write_text("{}")
    return r


def test_outputs_of_names_no_longer_in_the_config_are_listed(tmp_path):
    cfg = copy.deepcopy(SMOKE)
    design = ["design-jcurve-140"]  # 115 and 165 are the configurations' own sweeps
    r = _results(
        tmp_path,
        [*cfg["configurations"], "jcurve-140", *design],
        [*cfg["returnmaps"], "fig9"],
        [*_slugs(cfg, "noise"), "integrator-gone"],
        ["rtol-1e-9"],
    )
    # a return map's own figure is the map's; the study's figures are no map's
    (r / "figures").mkdir()
    for f in ("fig8", "design", "returnmap-knee-data", "returnmap-fig9"):
        (r / "figures" / f"{f}.pdf").write_bytes(b"%PDF")
    got = {str(p.relative_to(r)) for p in stale_outputs(r, cfg)}
    assert got == {
        "sweeps/jcurve-140.zarr",
        "metrics/jcurve-140_per_speed.csv",
        "metrics/jcurve-140_per_k.csv",
        "returnmaps/fig9.json",
        "figures/returnmap-fig9.pdf",
        "readings/noise/integrator-gone.json",
        "variants/rtol-1e-9.json",
    }
    assert _slugs(cfg, "noise")  # the smoke study's own noise reading is kept
    # without its design section (the report's view) the design points are not listed
    study = {k: v for k, v in cfg.items() if k != "design"}
    assert {str(p.relative_to(r)) for p in stale_outputs(r, study, with_design=False)} == got
    # ... and dropped from the config, they are stale for the command
    del cfg["design"]
    assert len(stale_outputs(r, cfg)) == len(got) + 3 * len(design)


def test_shares_and_workers_of_an_earlier_split_are_listed(tmp_path):
    """readings.chunks and the search's workers and rounds are job layouts: after 6
    shares, a config of 2 leaves f2-f5, whose readings f0 and f1 now hold too; after 5
    search workers a round, the smoke's 2 leave workers 2-4 of both rounds, and a record
    named by worker alone (an older layout) is stale too. The report's view of the study
    has neither key and lists none of them (the report is not rerun for those targets'
    layout)."""
    from springlegs.pipeline.config import study_of

    cfg = copy.deepcopy(SMOKE)
    r = _results(tmp_path, list(cfg["configurations"]), list(cfg["returnmaps"]), [])
    for folder, stems in (("readings/factorial", [f"f{i}" for i in range(6)]),
                          ("optimize/workers",
                           ["0", *(f"{r}-{w}" for r in (0, 1) for w in range(5))])):  # fmt: skip
        (r / folder).mkdir(parents=True)
        for n in stems:
            (r / folder / f"{n}.json").write_text("{}")
    search = cfg["optimize"]
    assert cfg["readings"]["chunks"] == 2 and (search["workers"], search["round_size"]) == (2, 6)
    got = {str(p.relative_to(r)) for p in stale_outputs(r, cfg)}
    assert got == {f"readings/factorial/f{i}.json" for i in range(2, 6)} | {
        f"optimize/workers/{r}-{w}.json" for r in (0, 1) for w in range(2, 5)
    } | {"optimize/workers/0.json"}
    assert stale_outputs(r, study_of(cfg), with_design=False) == []


def test_the_command_lists_and_removes_them(tmp_path):
    cfg = copy.deepcopy(SMOKE)
    r = _results(tmp_path, [*cfg["configurations"], "gone"], list(cfg["returnmaps"]), [])
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "paper_checks", "stale", "--results", str(r)]
    cmd += ["--configfile", str(tmp_path / "c.yaml")]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT).stdout
    assert sorted(out.splitlines()) == [
        f"stale {r}/metrics/gone_per_k.csv",
        f"stale {r}/metrics/gone_per_speed.csv",
        f"stale {r}/sweeps/gone.zarr",
    ]
    assert (r / "sweeps" / "gone.zarr").exists()
    subprocess.run([*cmd, "--remove"], capture_output=True, text=True, check=True, cwd=ROOT)
    assert not (r / "sweeps" / "gone.zarr").exists() and (r / "sweeps" / "slip.zarr").exists()
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT).stdout
    assert "every output under" in out


def test_a_study_of_its_own_runs_in_its_own_directory_not_over_the_papers(tmp_path):
    """At the repository's root another study is refused in one line, naming the command;
    the README's command (Snakemake's --directory) runs it beside the paper's results."""
    repo = copy_repo(tmp_path / "repo")
    env = repo_env(repo)
    smoke = repo / "config" / "smoke.yaml"
    r = snakemake(repo, smoke, "-n", "-q", snakefile=repo / "Snakefile", env=env, check=False)
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "Traceback" not in out
    assert "not the paper's study (config/config.yaml)" in out and "-d studies/NAME" in out
    # the paper's own config and a job-layout change run at the root
    paper = repo / "config" / "config.yaml"
    snakemake(
        repo,
        paper,
        "-n",
        "-q",
        "--config",
        "speeds_per_job=100",
        env=env,
        snakefile=repo / "Snakefile",
    )
    # the README's command, as written, from the repository
    cmd = [sys.executable, "-m", "snakemake", "-n", "-j2", "-s", "Snakefile", "-d", "studies/smoke"]
    cmd += ["--configfile", "config/smoke.yaml"]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=repo, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "sweep_chunk" in done.stdout + done.stderr
    assert not (repo / "results").exists()


def test_a_study_with_no_claims_runs_its_own_leg_alone(tmp_path):
    """`claims_registry: null`: a study of one's own knee spring alone (no configuration or
    return map of the paper's) runs its sweep, metrics, Fig. 4-6 and the wall-time table;
    the checks, the report and the readings study stop in one line. With the paper's
    registry the same study is refused, naming what the claims read."""
    import numpy as np

    import springlegs as sl
    from springlegs import store
    from springlegs.metrics import read_csv
    from springlegs.simulate import cells_at_speeds
    from springlegs.springs import Spring

    cfg = copy.deepcopy(SMOKE)
    knee = {"points": [[0, 0], [0.5, 0.3], [1, 1]], "interpolation": "pchip"}
    cfg["configurations"] = {"my-knee": {"model": "segmented", "beta0": 140, "spring": knee}}
    cfg["returnmaps"] = {}
    cfg["claims_registry"] = None
    path = tmp_path / "own.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    wd = tmp_path / "wd"
    wd.mkdir()
    snakemake(wd, path, "-j2", "-q")
    res = wd / "results"
    assert sorted(p.name for p in (res / "figures").iterdir()) == [
        "fig4.pdf",
        "fig5.pdf",
        "fig6.pdf",
    ]
    assert not (res / "report" / "checks.json").exists() and not (res / "returnmaps").exists()
    assert "| sweep_chunk |" in (res / "report" / "walltime.md").read_text()
    ds = store.read_store(res / "sweeps" / "my-knee.zarr")
    g = sl.Grid(**cfg["grid"])
    steps, fall = cells_at_speeds(
        "segmented", 140.0, ds.v0.values, g.k_tilde, g.alpha0, cfg["max_steps"], cfg["y0"],
        sl.Integrator(**cfg["integrator"]), max_compression=cfg["max_compression"],
        spring=Spring(knee["points"], "pchip"),
    )  # fmt: skip
    assert np.array_equal(ds.steps.values, steps) and np.array_equal(ds.fall.values, fall)
    per_speed = read_csv(res / "metrics" / "my-knee_per_speed.csv")
    assert [r["v0"] for r in per_speed] == list(ds.v0.values)
    assert [r["stable_cells"] for r in per_speed] == list((steps == cfg["max_steps"]).sum((1, 2)))
    for target in ("readings", "results/report/checks.json"):
        r = snakemake(wd, path, "-j1", "-q", "--", target, check=False)
        out = r.stdout + r.stderr
        assert r.returncode != 0 and "Traceback" not in out, out[-2000:]
        assert "config claims_registry is null (a study with no claims)" in out
    cfg["claims_registry"] = SMOKE["claims_registry"]
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    r = snakemake(wd, path, "-n", "-q", check=False)
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "does not exist" in out and "claims_registry: null" in out


def test_the_report_lists_outputs_not_of_this_study(smoke_workflow):
    w = smoke_workflow
    gone = w.workdir / "results" / "sweeps" / "gone.zarr"
    gone.mkdir()
    run = ("-j1", "-q", "--forcerun", "check_claims")
    try:
        snakemake(w.workdir, w.config, *run, snakefile=w.repo / "Snakefile", env=w.env)
        md = (w.workdir / "results" / "report" / "replication.md").read_text()
        assert "## Outputs not of this study" in md and "- `results/sweeps/gone.zarr`" in md
    finally:
        gone.rmdir()
        snakemake(w.workdir, w.config, *run, snakefile=w.repo / "Snakefile", env=w.env)
    md = (w.workdir / "results" / "report" / "replication.md").read_text()
    assert "Outputs not of this study" not in md

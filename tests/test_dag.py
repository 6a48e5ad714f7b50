"""Issue 9 §1: the DAG tells the truth. Editing any code reruns exactly the jobs that run it.

The tables below are written by hand from what each rule's script imports and from the
DAG's edges; `snakemake -n` on the smoke study (after a comment line is appended to one
file) must list exactly those rules, each with all of its jobs.
"""

import re
from pathlib import Path

import pytest
import yaml

from paper_checks.readings import group_readings
from springlegs.pipeline.config import GROUPS, chunks
from workflow import ROOT, dry_run_jobs, jobs_after_editing, snakemake

ALL_RULES = {
    "sweep_chunk",
    "merge_sweep",
    "compute_metrics",
    "compute_forces",
    "compute_returnmaps",
    "plot_fig4",
    "plot_fig5",
    "plot_fig6",
    "plot_fig7",
    "plot_fig8",
    "plot_returnmap",
    "compute_reading",
    "check_claims",
    "report_walltime",
}
#: the design map's own rules (`snakemake design`; its sweeps are sweep_chunk jobs)
DESIGN_RULES = {"design_table", "plot_design", "design"}
OPTIMIZE_RULES = {
    "optimize_study",
    "optimize_worker",
    "optimize_tables",
    "plot_optimize",
    "optimize",
}
#: the readings study's rules (`snakemake readings`)
READINGS_RULES = {
    "readings_one_at_a_time",
    "readings_factorial",
    "readings_matrix",
    "plot_readings",
    "readings",
}
PLOTS = {"plot_fig4", "plot_fig5", "plot_fig6", "plot_fig7", "plot_fig8", "plot_returnmap"}
CHECKS = {"check_claims", "report_walltime"}

#: rule -> the rules that read its outputs (report_walltime reads the benchmark files)
CONSUMERS = {
    "sweep_chunk": {"merge_sweep", "report_walltime"},
    "merge_sweep": {"compute_metrics", "plot_fig6", "check_claims", "report_walltime"},
    "compute_metrics": {"plot_fig5", "compute_reading", "report_walltime"},
    "compute_forces": {"plot_fig4", "check_claims"},
    "compute_returnmaps": {
        "plot_fig7",
        "plot_fig8",
        "plot_returnmap",
        "check_claims",
        "report_walltime",
    },
    "compute_reading": {"check_claims", "report_walltime"},
    "check_claims": {"report_walltime"},
}

#: modules every job imports: the package's __init__ and what it imports, the store
CORE = [
    "src/springlegs/__init__.py",
    "src/springlegs/_dop853_step.py",
    "src/springlegs/_dop853_tableau.py",
    "src/springlegs/_jit.py",
    "src/springlegs/equations.py",
    "src/springlegs/errors.py",
    "src/springlegs/falls.py",
    "src/springlegs/integrators.py",
    "src/springlegs/kernels.py",
    "src/springlegs/models.py",
    "src/springlegs/pieces.py",
    "src/springlegs/simulate.py",
    "src/springlegs/springs.py",
    "src/springlegs/store.py",
    "src/springlegs/pipeline/__init__.py",
    "workflow/scripts/_common.py",
]
PAPER_CHECKS = {"compute_reading", "check_claims", "report_walltime"}

#: file -> the rules whose script imports it (directly or not); the rest of the rerun set
#: follows from CONSUMERS
RUN_BY = {
    **{f: ALL_RULES for f in CORE},
    "src/springlegs/metrics.py": {"compute_metrics", "compute_forces", *PLOTS, *PAPER_CHECKS},
    "src/springlegs/returnmap.py": {"compute_returnmaps", "compute_reading"},
    "src/springlegs/cli.py": set(),
    "src/springlegs/__main__.py": set(),
    "src/springlegs/pipeline/sources.py": set(),  # run by Snakemake itself, not by a job
    "src/springlegs/pipeline/config.py": PAPER_CHECKS,  # load_yaml
    "src/springlegs/pipeline/figures.py": PLOTS,
    "src/springlegs/pipeline/styles.py": PLOTS,
    "src/springlegs/pipeline/jobs/__init__.py": {
        "sweep_chunk",
        "merge_sweep",
        "compute_metrics",
        "compute_forces",
        "compute_returnmaps",
    },
    "src/springlegs/pipeline/jobs/sweep.py": {"sweep_chunk", "merge_sweep"},
    "src/springlegs/pipeline/jobs/metrics.py": {"compute_metrics", "compute_forces"},
    # ... and the readings package recomputes return maps (the readings study's curve claims)
    "src/springlegs/pipeline/jobs/returnmap.py": {"compute_returnmaps", "compute_reading"},
    "paper_checks/__init__.py": PAPER_CHECKS,
    "paper_checks/claims.py": PAPER_CHECKS,
    "paper_checks/providers.py": PAPER_CHECKS,
    "paper_checks/probing.py": {"compute_reading"},
    "paper_checks/stale.py": {"check_claims"},
    # the readings' verdicts are the report's (compute_reading)
    "paper_checks/verdicts.py": {*CHECKS, "compute_reading"},
    "paper_checks/report.py": CHECKS,
    "paper_checks/values.py": {*CHECKS, "compute_reading"},
    "paper_checks/run.py": CHECKS,
    "paper_checks/__main__.py": set(),
    "workflow/scripts/sweep_chunk.py": {"sweep_chunk"},
    "workflow/scripts/merge_sweep.py": {"merge_sweep"},
    "workflow/scripts/compute_metrics.py": {"compute_metrics"},
    "workflow/scripts/compute_forces.py": {"compute_forces"},
    "workflow/scripts/compute_returnmaps.py": {"compute_returnmaps"},
    **{f"workflow/scripts/{p}.py": {p} for p in PLOTS},
    "workflow/scripts/compute_reading.py": {"compute_reading"},
    "workflow/scripts/check_claims.py": {"check_claims"},
    "workflow/scripts/report_walltime.py": {"report_walltime"},
    # the design map is not part of `all` (snakemake design): editing it reruns none of it
    "src/springlegs/pipeline/jobs/design.py": set(),
    "workflow/scripts/design_table.py": set(),
    "workflow/scripts/plot_design.py": set(),
    # the readings package: the default run's readings (compute_reading) and the stale
    # listing of the report (check_claims) import it; the readings study's own scripts are
    # not part of `all` (snakemake readings)
    **{
        f"paper_checks/readings/{m}.py": {"compute_reading", "check_claims"}
        for m in ("__init__", "design", "measure", "summary", "render")
    },
    "workflow/scripts/readings_one_at_a_time.py": set(),
    "workflow/scripts/readings_factorial.py": set(),
    "workflow/scripts/readings_matrix.py": set(),
    "workflow/scripts/plot_readings.py": set(),
    # the spring search is not part of `all` (snakemake optimize)
    "src/springlegs/objectives.py": set(),
    "src/springlegs/pipeline/optimize.py": set(),
    "src/springlegs/pipeline/jobs/optimize.py": set(),
    **{f"workflow/scripts/{s}.py": set() for s in ("optimize_study", "optimize_worker")},
    **{f"workflow/scripts/{s}.py": set() for s in ("optimize_tables", "plot_optimize")},
}


#: rule -> the rules whose temp() outputs it reads: once merged they are gone, so
#: rerunning the reader reruns them too
TEMP_PRODUCERS = {"merge_sweep": {"sweep_chunk"}}


def reruns(rules) -> set:
    """``rules``, everything downstream of them, and the producers of the temporary files
    they read."""
    out, todo = set(), list(rules)
    while todo:
        r = todo.pop()
        if r not in out:
            out.add(r)
            todo.extend(CONSUMERS.get(r, ()))
            todo.extend(TEMP_PRODUCERS.get(r, ()))
    return out


def test_the_table_lists_every_source_file():
    """A new module must be classified here, or this fails."""
    files = {
        str(p.relative_to(ROOT))
        for d in ("src/springlegs", "paper_checks", "workflow/scripts")
        for p in (ROOT / d).rglob("*.py")
    }
    assert files == set(RUN_BY)


@pytest.fixture(scope="module")
def edited(smoke_workflow):
    w = smoke_workflow
    return jobs_after_editing(w.workdir, w.config, w.repo, sorted(RUN_BY))


def job_counts(study) -> dict:
    n_chunks = len(chunks(study))
    per = {
        "sweep_chunk": len(study["configurations"]) * n_chunks,
        "merge_sweep": len(study["configurations"]),
        "compute_metrics": len(study["configurations"]),
        "compute_returnmaps": 1,  # every map in one job: each costs less than a job's start
        "compute_reading": sum(len(group_readings(study, g)) for g in GROUPS),
    }
    return {r: per.get(r, 1) for r in ALL_RULES}


def test_nothing_to_do_after_a_run(smoke_workflow):
    w = smoke_workflow
    r = snakemake(w.workdir, w.config, "-n", snakefile=w.repo / "Snakefile", env=w.env)
    assert "Nothing to be done" in r.stdout + r.stderr


@pytest.mark.parametrize("path", sorted(RUN_BY))
def test_editing_code_reruns_exactly_the_jobs_that_run_it(edited, smoke_workflow, path):
    got = edited[path]
    want = reruns(RUN_BY[path])
    extra, missing = set(got) - want - {"all"}, want - set(got)
    assert not extra and not missing, f"{path}: reruns also {extra}, but not {missing}"
    counts = job_counts(smoke_workflow.study)
    assert {r: n for r, n in got.items() if r != "all"} == {r: counts[r] for r in want}
    assert ("all" in got) == bool(want)


def _dry_run_with(smoke_workflow, tmp_path, change) -> dict:
    w = smoke_workflow
    cfg = yaml.safe_load(Path(w.config).read_text())
    change(cfg)
    path = tmp_path / "changed.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))  # key order is part of params
    r = snakemake(
        w.workdir, path, "-n", "--quiet", "rules", snakefile=w.repo / "Snakefile", env=w.env
    )
    return dry_run_jobs(r.stdout + r.stderr)


def _files_of(rule: str, key: str, dry_run: str) -> list[str]:
    """The ``key`` (input, output) files of the one job of ``rule`` in the text of a
    ``snakemake -n``."""
    (job,) = [b for b in dry_run.split("\nrule ")[1:] if b.startswith(f"{rule}:")]
    line = next(x for x in job.splitlines() if x.strip().startswith(f"{key}:"))
    return [f.strip() for f in line.split(":", 1)[1].split(",")]


def test_the_figures_draw_the_explorations_the_registry_names(tmp_path):
    """Fig. 7's and Fig. 8's exploration panels are the maps the claims registry names as
    explorations of theirs, whatever the maps are called: the study's Q9 exploration
    renamed "steep" is drawn there; a map named like one that no claim names is not, and
    gets a figure of its own."""
    cfg = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    registry = yaml.safe_load((ROOT / "paper_checks" / "claims.yaml").read_text())
    maps = cfg["returnmaps"]
    maps["steep"] = maps.pop("fig8-alpha0-50-58")
    maps["fig8-unclaimed"] = {**maps["fig8"], "alpha0": [60]}
    q9 = next(e for e in registry.values() if e.get("returnmap") == "fig8")
    q9["explorations"] = ["steep"]
    (tmp_path / "claims.yaml").write_text(yaml.safe_dump(registry, sort_keys=False))
    cfg["claims_registry"] = str(tmp_path / "claims.yaml")
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    (tmp_path / "run").mkdir()
    r = snakemake(tmp_path / "run", tmp_path / "study.yaml", "-n", "--", "all")

    def maps_of(rule, key="input"):
        return sorted(Path(f).stem for f in _files_of(rule, key, r.stdout) if "returnmaps/" in f)

    assert maps_of("plot_fig7") == ["fig7a", "fig7b", "fig7b-bound-0.35"]
    assert maps_of("plot_fig8") == ["fig8", "steep"]
    # the maps no figure of the paper draws get a figure of their own: the one no claim
    # names, and the study's own map (a knee spring as data)
    assert "fig8-unclaimed" in maps_of("compute_returnmaps", "output")
    own = re.findall(r"results/figures/returnmap-([a-z0-9.-]+)\.pdf", r.stdout)
    assert sorted(set(own)) == ["fig8-unclaimed", "knee-data"]


def test_editing_one_return_map_reruns_only_the_maps_their_figures_and_the_checks(
    smoke_workflow, tmp_path
):
    """Issue 9: `params: study=config` made every config edit rerun every variant (now the
    default run's readings). The maps
    are one job (each costs less than a job's start), so all are recomputed, and the two
    figures that draw them are redrawn; nothing else."""
    jobs = _dry_run_with(
        smoke_workflow, tmp_path, lambda c: c["returnmaps"]["fig8"].update(k_tilde=41)
    )
    assert jobs == {
        "compute_returnmaps": 1,
        "plot_fig7": 1,
        "plot_fig8": 1,
        "plot_returnmap": 1,  # the smoke study's own map, rewritten by the one job
        "check_claims": 1,
        "report_walltime": 1,
        "all": 1,
    }


def test_editing_one_configuration_reruns_only_its_sweep_and_what_reads_it(
    smoke_workflow, tmp_path
):
    jobs = _dry_run_with(
        smoke_workflow,
        tmp_path,
        lambda c: c["configurations"]["slip"].update(max_compression=0.31),
    )
    n_chunks = len(chunks(smoke_workflow.study))
    assert jobs == {
        "sweep_chunk": n_chunks,
        "merge_sweep": 1,
        "compute_metrics": 1,
        "plot_fig5": 1,
        "plot_fig6": 1,
        "compute_reading": sum(len(group_readings(smoke_workflow.study, g)) for g in GROUPS),
        "check_claims": 1,
        "report_walltime": 1,
        "all": 1,
    }


def test_configurations_per_job_batches_the_sweeps(smoke_workflow, tmp_path):
    """Two configurations per job: the smoke study's five in batches of 2, 2 and 1. The
    configurations of the new batches are recomputed (a new job layout is new work, as a
    new speeds_per_job is), in one sweep job per batch and chunk of speeds; the last, alone
    in its batch as before, keeps its store."""
    jobs = _dry_run_with(smoke_workflow, tmp_path, lambda c: c.update(configurations_per_job=2))
    n = len(smoke_workflow.study["configurations"])
    assert n == 5
    assert jobs["sweep_chunk"] == 2 * len(chunks(smoke_workflow.study))
    assert jobs["merge_sweep"] == 4


def test_editing_fig6s_speeds_reruns_only_fig6(smoke_workflow, tmp_path):
    """Fig. 6's speeds reach no claim: they are outside the report's hash (issue 24), so
    the report is not rewritten and the drift check still compares."""
    jobs = _dry_run_with(smoke_workflow, tmp_path, lambda c: c["figures"].update(fig6_speeds=[5]))
    assert jobs == {"plot_fig6": 1, "all": 1}


def test_editing_the_design_map_reruns_nothing_of_the_study(smoke_workflow, tmp_path):
    """The design map is its own target: its config is not part of the claims' study."""
    jobs = _dry_run_with(smoke_workflow, tmp_path, lambda c: c["design"]["beta0"].update(start=100))
    assert jobs == {}


def test_a_design_points_sweep_is_one_job_of_all_its_speeds(smoke_workflow, tmp_path):
    """`snakemake design`: each design point the study does not have is one sweep job of
    every speed and one merge (the study's configurations are split into chunks of
    speeds_per_job, which would make the smoke study's each a job per two speeds)."""
    from springlegs.pipeline.config import design_points

    w = smoke_workflow
    new = [p for p in design_points(w.study) if p["name"] not in w.study["configurations"]]
    assert new and len(chunks(w.study)) > 1
    r = snakemake(
        w.workdir, w.config, "-n", "--quiet", "rules", "--", "design",
        snakefile=w.repo / "Snakefile", env=w.env,
    )  # fmt: skip
    jobs = dry_run_jobs(r.stdout + r.stderr)
    assert jobs == {
        "sweep_chunk": len(new),
        "merge_sweep": len(new),
        "compute_metrics": len(new),
        "design_table": 1,
        "plot_design": 1,
        "design": 1,
    }


def test_editing_the_readings_study_reruns_nothing_of_the_study(smoke_workflow, tmp_path):
    """The readings study is its own target too (`snakemake readings`)."""
    jobs = _dry_run_with(smoke_workflow, tmp_path, lambda c: c["readings"].update(chunks=3))
    assert jobs == {}


def test_the_return_maps_follow_the_configs_integrator(smoke_workflow, tmp_path):
    """The config's stance integrator reaches every stance: the sweeps and the return maps
    (which used the library's default before; the default config's are the same)."""

    def change(c):
        c["integrator"].update(rtol=2.0e-10)
        c["readings"]["integrator"]["study"].update(rtol=2.0e-10)  # today's must follow

    jobs = _dry_run_with(smoke_workflow, tmp_path, change)
    assert jobs["compute_returnmaps"] == 1
    assert jobs["sweep_chunk"] == len(chunks(smoke_workflow.study)) * len(
        smoke_workflow.study["configurations"]
    )


def _localrules() -> set:
    """The rules the Snakefile's ``localrules:`` directive lists."""
    text = (ROOT / "Snakefile").read_text().split("localrules:\n", 1)[1].split("\n\n", 1)[0]
    return {w.strip().rstrip(",") for w in text.split() if w.strip().rstrip(",")}


def test_the_slurm_profile_names_only_rules_of_the_workflow():
    """profiles/slurm/config.yaml: every rule either runs where Snakemake runs (localrules)
    or is a cluster job with measured resources; the heavy stages are cluster jobs."""
    prof = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    local, cluster = _localrules(), set(prof["set-resources"])
    rules = ALL_RULES | {"all"} | DESIGN_RULES | READINGS_RULES | OPTIMIZE_RULES
    assert local <= rules and cluster <= rules
    assert not local & cluster
    assert local | cluster == rules
    assert {"sweep_chunk", "readings_one_at_a_time", "readings_factorial"} <= cluster
    assert {"optimize_worker", "optimize_tables"} <= cluster
    assert "groups" not in prof  # measured slower: one srun step and Snakemake start each
    assert prof["slurm-status-command"] == "squeue"  # the CI cluster has no accounting
    assert prof["executor"] == "slurm"


def test_an_import_anywhere_in_a_module_counts(tmp_path):
    """The code of a job includes the modules imported in nested blocks too (a function,
    a class, if/else, for/while-else, with, try/except/else/finally, match): each of
    ten modules imported from one place only is found, and an unused one is not."""
    from springlegs.pipeline.sources import imported_files

    pkg = tmp_path / "pkg"
    pkg.mkdir()
    names = [f"m{i}" for i in range(10)]
    for n in [*names, "unused"]:
        (pkg / f"{n}.py").write_text("X = 1\n")
    (pkg / "__init__.py").write_text("")
    (tmp_path / "script.py").write_text(
        "def f():\n    import pkg.m0\n"
        "class C:\n    from pkg import m1\n"
        "if X:\n    pass\nelse:\n    from pkg import m2\n"
        "for _ in ():\n    pass\nelse:\n    import pkg.m3\n"
        "while False:\n    pass\nelse:\n    from pkg import m4\n"
        "with open('x') as fh:\n    from pkg import m5\n"
        "try:\n    pass\nexcept ImportError:\n    import pkg.m6\nelse:\n    from pkg import m7\n"
        "finally:\n    from pkg import m8\n"
        "match X:\n    case 1:\n        if X:\n            import pkg.m9\n"
        "print([i for i in range(3)])\n"
    )
    found = {Path(f).name for f in imported_files(tmp_path / "script.py", {"pkg": pkg})}
    assert found == {"script.py", "__init__.py", *(f"{n}.py" for n in names)}


def test_an_edited_module_is_read_again(tmp_path):
    """A file's imports are resolved once per version of it: an import added to a module
    already read, two levels down, is found by the next call, and one taken out is gone."""
    from springlegs.pipeline.sources import imported_files

    pkg = tmp_path / "pkg"
    pkg.mkdir()
    for n in ("__init__", "a", "b", "c"):
        (pkg / f"{n}.py").write_text("X = 1\n")
    (pkg / "a.py").write_text("from pkg import b\n")
    (tmp_path / "script.py").write_text("import pkg.a\n")

    def found():
        return {Path(f).name for f in imported_files(tmp_path / "script.py", {"pkg": pkg})}

    assert found() == {"script.py", "__init__.py", "a.py", "b.py"}
    (pkg / "b.py").write_text("from pkg import c  # now\n")
    assert found() == {"script.py", "__init__.py", "a.py", "b.py", "c.py"}
    (pkg / "a.py").write_text("X = 2\n")
    assert found() == {"script.py", "__init__.py", "a.py"}

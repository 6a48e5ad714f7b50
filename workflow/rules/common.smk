# Helpers shared by the rules: config validation, paths, parameter functions.
import sys
from pathlib import Path

import springlegs
from springlegs.pipeline import config as study
from springlegs.pipeline.sources import imported_files

import paper_checks
from paper_checks.claims import beta0s_read, check_registry, explorations_of
from paper_checks.readings import (
    check_readings,
    curve_inputs,
    group_readings,
    without_layout,
)

try:
    study.validate(config, root=workflow.basedir)
    #: None: a study of its own with no claims (config claims_registry: null)
    REGISTRY_PATH, REGISTRY = None, {}
    if config["claims_registry"] is not None:
        REGISTRY_PATH = str(Path(workflow.basedir) / config["claims_registry"])
        REGISTRY = study.load_yaml(REGISTRY_PATH)
        check_registry(REGISTRY, config)
    study.check_own_directory(config, workflow.basedir, Path.cwd())
except ValueError as err:
    # one line, message first (a WorkflowError adds the file, line and a traceback frame)
    sys.exit(f"invalid configuration: {err}")


wildcard_constraints:
    name="[a-z][a-z0-9-]*",
    batch="[a-z][a-z0-9.-]*",
    chunk="c[0-9]+",
    rm="[a-z0-9][a-z0-9.-]*",
    group="noise|explain",
    reading="[a-z0-9][a-z0-9.+-]*",
    fig="fig[0-9]+",
    worker="[0-9]+",


NAMES = list(config["configurations"])
SPEEDS = study.speeds(config)
RETURNMAPS = list(config["returnmaps"])
#: the readings the default run computes for check_claims: group -> slug -> reading
RUN_READINGS = {
    g: {r["slug"]: r for r in group_readings(config, g)} if REGISTRY_PATH else {}
    for g in study.GROUPS
}
SWEEP_PARAMS = {n: study.sweep_params(config, n) for n in NAMES}
STUDY_SWEEPS = dict(SWEEP_PARAMS)  # the study's own (what figures and checks are given)
# the design map's sweeps (rules/design.smk): extra configurations of the sweep rules
DESIGN = study.design_points(config)
for _p in DESIGN:
    if _p["name"] not in SWEEP_PARAMS:
        SWEEP_PARAMS[_p["name"]] = _p["params"]
#: sweep jobs: the configurations each computes (configurations_per_job), the study's and
#: the design map's apart, so that neither target runs the other's sweeps
STUDY_BATCHES = study.batches(config, NAMES)
BATCHES = {**STUDY_BATCHES, **study.batches(config, [n for n in SWEEP_PARAMS if n not in NAMES])}
BATCH_OF = {n: b for b, names in BATCHES.items() for n in names}
#: the speeds of each sweep job of a batch: the study's in chunks of speeds_per_job; a
#: design point's all in one job (the design map's parallel work is its many points, and
#: each job's start costs about as much as computing half its speeds)
SPEED_CHUNKS = {b: study.chunks(config) if b in STUDY_BATCHES else [SPEEDS] for b in BATCHES}
#: the paper's knee angles, which the design map marks: those of the configurations the
#: claims read (none in a study with no claims; a study's own legs are not the paper's)
PAPER_BETA0S = beta0s_read(REGISTRY, config["configurations"])
BETA0S = study.study_beta0s(config)  # knee angles the figures colour, one colour each
STUDY = study.study_of(config)  # the config less the job size (what the report hashes)

PATHS = {
    # a sweep job's output: one store per configuration of its batch (jobs.sweep.chunk_store)
    "chunk": "results/sweeps/chunks/{batch}/{chunk}",
    "sweep": "results/sweeps/{name}.zarr",
    # a merged store is declared by its root metadata file: Snakemake then leaves no
    # .snakemake_timestamp inside the store, and still deletes it (so the store cannot be
    # read) when the job fails
    "sweep_root": "results/sweeps/{name}.zarr/zarr.json",
    "per_speed": "results/metrics/{name}_per_speed.csv",
    "per_k": "results/metrics/{name}_per_k.csv",
    "forces": "results/metrics/fig4_forces.csv",
    "returnmap": "results/returnmaps/{rm}.json",
    "reading": "results/readings/{group}/{reading}.json",
    "figure": "results/figures/{fig}.pdf",
    "returnmap_figure": "results/figures/returnmap-{rm}.pdf",
    "checks": "results/report/checks.json",
    "provenance": "results/report/provenance.json",
    "report": "results/report/replication.md",
    "report_html": "results/report/replication.html",
    "walltime": "results/report/walltime.md",
    "walltime_html": "results/report/walltime.html",
    "design_csv": "results/design/design.csv",
    "design_md": "results/design/design.md",
    "optimize_study": "results/optimize/study.json",
    "optimize_worker": "results/optimize/workers/{round}-{worker}.json",
    "optimize_trials": "results/optimize/trials.csv",
    "optimize_pareto": "results/optimize/pareto.csv",
    "optimize_references": "results/optimize/references.csv",
    "optimize_md": "results/optimize/optimize.md",
}
#: the paper's figures: Fig. 7 and 8 draw its return maps, which a study with no claims
#: may leave out
FIGURES = ["fig4", "fig5", "fig6"]
FIGURES += ["fig7"] if {"fig7a", "fig7b"} <= set(RETURNMAPS) else []
FIGURES += ["fig8"] if "fig8" in RETURNMAPS else []
#: the return maps Fig. 7 and Fig. 8 draw (theirs, and the registry's explorations of them);
#: every other map of the config gets a figure of its own (rule plot_returnmap)
DRAWN_MAPS = {"fig7a", "fig7b"} if "fig7" in FIGURES else set()
DRAWN_MAPS |= {"fig8"} if "fig8" in FIGURES else set()
DRAWN_MAPS |= {e for m in sorted(DRAWN_MAPS) for e in explorations_of(REGISTRY, m)}
OWN_MAPS = [m for m in RETURNMAPS if m not in DRAWN_MAPS]
RUN_READING_FILES = [
    PATHS["reading"].format(group=g, reading=r) for g, slugs in RUN_READINGS.items() for r in slugs
]

# The code each job runs (its script and the project modules that script imports,
# transitively): a rule lists it as input `code`, so that editing any of it reruns
# exactly the jobs that run it. The packages are the ones the jobs import (both are
# installed with the project).
CODE_ROOTS = {
    "springlegs": Path(springlegs.__file__).parent,
    "paper_checks": Path(paper_checks.__file__).parent,
    "_common": Path(workflow.basedir, "workflow", "scripts", "_common.py"),
}


SCRIPTS = Path(workflow.basedir, "workflow", "scripts")


def code_of(script):
    """The files a rule's script runs: the script and the project modules it imports."""
    return imported_files(SCRIPTS / script, CODE_ROOTS)  # sorted paths


def chunk_ids(batch):
    return [f"c{i:03d}" for i in range(len(SPEED_CHUNKS[batch]))]


def chunk_parts(wildcards):
    """What one sweep job computes: each configuration of its batch at its chunk of speeds."""
    v = SPEED_CHUNKS[wildcards.batch][int(wildcards.chunk[1:])]
    return [{"name": n, "sweep": SWEEP_PARAMS[n], "speeds": v} for n in BATCHES[wildcards.batch]]


def sweep_params(wildcards):
    return SWEEP_PARAMS[wildcards.name]


def chunks_of(wildcards):
    batch = BATCH_OF[wildcards.name]
    return expand(PATHS["chunk"], batch=batch, chunk=chunk_ids(batch))


def run_reading(wildcards):
    """One reading of the default run (its knobs only: another config edit reruns none)."""
    return RUN_READINGS[wildcards.group][wildcards.reading]


def all_of(key, **kw):
    return expand(PATHS[key], **kw)


def explorations(returnmap):
    """The return maps the claims registry names as explorations of map ``returnmap``: the
    panels its figure draws beside the paper's (none without a registry)."""
    return all_of("returnmap", rm=explorations_of(REGISTRY, returnmap))


def benchmark_files():
    """The benchmark files of this DAG's timed jobs (stale ones of other configs excluded)."""
    b = "results/benchmarks/rules"
    files = [f"{b}/sweep_chunk/{n}/{c}.tsv" for n in STUDY_BATCHES for c in chunk_ids(n)]
    files += [f"{b}/merge_sweep/{n}.tsv" for n in NAMES]
    files += [f"{b}/compute_metrics/{n}.tsv" for n in NAMES]
    files += [f"{b}/compute_returnmaps.tsv"] if RETURNMAPS else []
    files += [f"{b}/compute_reading/{g}/{r}.tsv" for g, rs in RUN_READINGS.items() for r in rs]
    return files


def registry(wildcards=None):
    """The claims registry, for the jobs that check or recompute claims; a study with no
    registry (claims_registry: null) asking for one of them stops in one line."""
    if REGISTRY_PATH is None:
        sys.exit(
            "config claims_registry is null (a study with no claims): it has no checks, "
            "replication report or readings study"
        )
    return REGISTRY_PATH


def checks_of_the_run(wildcards=None):
    """checks.json, where the study checks claims (the wall-time table comes after it)."""
    return [PATHS["checks"]] if REGISTRY_PATH else []


def final_targets():
    claims = [PATHS["checks"], PATHS["report"], PATHS["report_html"]]
    return [
        *all_of("sweep_root", name=NAMES),
        *all_of("per_speed", name=NAMES),
        *all_of("returnmap", rm=RETURNMAPS),
        *all_of("figure", fig=FIGURES),
        *all_of("returnmap_figure", rm=OWN_MAPS),
        *(claims if REGISTRY_PATH else []),
        PATHS["walltime"],
        PATHS["walltime_html"],
    ]


# The targets of the design map and the readings study (functions live here, the rules in
# design.smk and readings.smk: Snakemake's linter asks not to mix them in one file).


def readings_section(wildcards=None):
    """The config's `readings` with today's reading (the study's), checked only when a
    readings job is asked for: a study edit never fails on it."""
    try:
        return check_readings(config)
    except (KeyError, ValueError) as err:
        sys.exit(f"invalid configuration: {err}")  # one line, as every config error


def readings_section_unsplit(wildcards=None):
    """:func:`readings_section` less its job layout, for the jobs that do not split the
    factorial: re-splitting it (`readings.chunks`) never reruns the one-at-a-time set."""
    return without_layout(readings_section())


READING_PATHS = {
    "oat": "results/readings/one-at-a-time.json",
    "factorial": "results/readings/factorial/{share}.json",
    "matrix": "results/readings/matrix.csv",
    "summary": "results/readings/summary.json",
    "md": "results/readings/readings.md",
}


def design_targets(wildcards):
    """The design map's outputs; its k~ and v0 are checked against the study's grid and
    speeds only when the map is asked for (a study's edit of those never fails on it)."""
    try:
        study.check_design(config)
    except ValueError as err:
        sys.exit(f"invalid configuration: {err}")  # one line, as every config error
    return [PATHS["design_csv"], PATHS["design_md"], PATHS["figure"].format(fig="design")]


def readings_targets(wildcards):
    registry()
    if "readings" not in config:
        sys.exit("the config has no `readings` section (see config/config.yaml): nothing to study")
    readings_section()
    return [
        READING_PATHS["matrix"],
        READING_PATHS["summary"],
        READING_PATHS["md"],
        PATHS["figure"].format(fig="readings"),
        PATHS["figure"].format(fig="resolution"),
    ]


def optimize_search(wildcards=None):
    """The config's spring search checked and completed (``pipeline.optimize.settings``),
    only when a search job is asked for: a study edit never fails on it."""
    if "optimize" not in config:
        sys.exit("the config has no `optimize` section (see config/config.yaml): no search")
    from springlegs.pipeline import optimize as search

    try:
        return search.settings(config)
    except ValueError as err:
        sys.exit(f"invalid configuration: {err}")  # one line, as every config error


def optimize_study_of(wildcards=None):
    """What the search's study is: its name (a hash of what its trials depend on) and
    storage (so more trials, or another job layout of one worker, keep it)."""
    from springlegs.pipeline import optimize as search

    s = optimize_search()
    return {"study": search.study_name(config, s), "storage": s["storage"]}


def optimize_jobs():
    """The search's jobs (round, worker, slots): ``pipeline.config.search_jobs``."""
    return study.search_jobs(optimize_search())


def optimize_workers(wildcards=None):
    """The records of every job of the search."""
    return [PATHS["optimize_worker"].format(round=r, worker=w) for r, w, _ in optimize_jobs()]


def optimize_round_before(wildcards):
    """The records of the jobs of the round before a job's (none for round 0)."""
    r = int(wildcards.round) - 1
    return [
        PATHS["optimize_worker"].format(round=r, worker=w) for q, w, _ in optimize_jobs() if q == r
    ]


def optimize_job(wildcards):
    """What a search job runs with: the search, less its total, plus the job's slots (so
    more trials rerun only the jobs that gain slots)."""
    s = {k: v for k, v in optimize_search().items() if k != "trials"}
    jobs = {(r, w): slots for r, w, slots in optimize_jobs()}
    key = (int(wildcards.round), int(wildcards.worker))
    if key not in jobs:
        sys.exit(f"the spring search has no job of round {key[0]} and worker {key[1]}")
    return s | {"slots": jobs[key]}


def optimize_targets(wildcards):
    optimize_search()
    return [
        PATHS["optimize_trials"],
        PATHS["optimize_pareto"],
        PATHS["optimize_references"],
        PATHS["optimize_md"],
        PATHS["figure"].format(fig="optimize"),
    ]

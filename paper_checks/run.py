"""Entry points of the check rules: write checks.json, replication.md and walltime.md."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from springlegs.kernels import LIFTOFF_TOL
from springlegs.models import J_FULL_COMPRESSION, REFERENCE_COMPRESSION
from springlegs.pipeline.config import load_yaml
from springlegs.store import SWEEP_HASH_COVERS, config_hash

from .claims import rendered
from .providers import ResultsProvider
from .report import markdown_html, write_report
from .verdicts import evaluate

#: what the report's ``config_hash`` is a digest of
CONFIG_HASH_COVERS = (
    "sha256 (16 hex) of the sorted JSON of the whole study configuration (config.yaml or "
    "--configfile) less speeds_per_job and configurations_per_job, which change how the work "
    "is split, never a result, "
    "and design and readings, the design map's and the readings study's own targets, and "
    "figures.fig6_speeds, which only Fig. 6 draws: no claim of the report reads them; "
    "it differs from a store's sweep_hash, which covers only that store's sweep parameters"
)

PROVENANCE_KEYS = (
    "springlegs_version",
    "git_commit",
    "python_version",
    "numpy_version",
    "numba_version",
    "xarray_version",
    "zarr_version",
)


def reading_notes(config: dict) -> list[str]:
    """The readings of the paper this run used, each with the knob that sets it."""
    i = config["integrator"]
    return [
        f"Over-compression is a fall: dl/l0 > `max_compression` = {config['max_compression']}"
        " during stance ends the run (paper §2.2.2 read as a failure bound).",
        f"The J spring reaches l_max at {J_FULL_COMPRESSION:.0%} compression (eq. 14; "
        "`LegModel.j_full_compression`) and every leg is normalised at "
        f"{REFERENCE_COMPRESSION:.0%} compression (eq. 17-19; `LegModel.reference_compression`).",
        f"A cell is stable when it completes `max_steps` = {config['max_steps']} apex-to-apex "
        "steps; the apex-above-touchdown condition is checked at the start of each step.",
        "alpha1/alpha2 are counts of grid cells times the alpha0 spacing (docs/methods.md §4).",
        f"Stance integration: DOP853 with rtol = {i['rtol']:g}, atol = {i['atol']:g}, lift-off "
        f"refined to {LIFTOFF_TOL:g} l0 (`integrator`; `kernels.LIFTOFF_TOL`).",
        "Return-map fixed points are labelled stable both by |s| < 1 (correct) and by the "
        "paper's s < 1; the report's Q7-Q9 details give both.",
    ]


def check_claims(
    config: dict,
    registry_path,
    stores: dict,
    returnmaps: dict,
    forces,
    reading_paths: list,
    figures: list,
    expected: dict,
    speeds: list,
    out_checks,
    out_report,
    out_html=None,
    stale: list | None = None,
) -> dict:
    """Measure every claim from the given result files, then write checks.json,
    provenance.json and replication.md. Each store is first checked against the
    configuration (``expected``: name -> sweep parameters, ``speeds`` [m/s]). ``stale``:
    outputs of names the config no longer has (:mod:`paper_checks.stale`), listed."""
    registry = rendered(load_yaml(registry_path), config)
    readings = [json.loads(Path(p).read_text()) for p in reading_paths]
    provider = ResultsProvider(stores, returnmaps, forces, expected, speeds)
    checks = evaluate(registry, provider, readings)
    attrs = provider.ds[next(iter(provider.ds))].attrs
    prov = {k: attrs.get(k, "unknown") for k in PROVENANCE_KEYS}
    prov["config_hash"] = config_hash(config)
    prov["config_hash_covers"] = CONFIG_HASH_COVERS
    prov["sweep_hashes"] = {n: d.attrs.get("sweep_hash") for n, d in provider.ds.items()}
    prov["sweep_hash_covers"] = SWEEP_HASH_COVERS
    write_report(
        checks, prov, figures, out_checks, out_report, reading_notes(config), out_html, stale
    )
    return checks


def rule_of(bench_file: Path, root: Path | None = None) -> str:
    """The rule of a benchmark file ``ROOT/<rule>/[<wildcards>/]<job>.tsv``, or
    ``ROOT/<rule>.tsv`` for a rule that runs one job; ``root``: the folder of the benchmark
    files (default: the ``benchmarks/rules`` folder in the file's path)."""
    bench_file = Path(bench_file)
    if root is not None:
        parts = bench_file.relative_to(root).parts
    else:
        parts = bench_file.parts
        for i in range(1, len(parts) - 1):
            if parts[i - 1 : i + 1] == ("benchmarks", "rules"):
                parts = parts[i + 1 :]
                break
        else:
            return bench_file.parent.name
    return parts[0] if len(parts) > 1 else bench_file.stem


def walltime_report(bench_files, out, out_html=None) -> None:
    """Sum the Snakemake benchmark files per rule into a small table (not byte-stable)."""
    per_rule = {}
    for p in map(Path, bench_files):
        if not p.is_file():
            continue
        rule = rule_of(p)
        with open(p, newline="") as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if rows:
            n, t = per_rule.get(rule, (0, 0.0))
            per_rule[rule] = (n + 1, t + float(rows[0]["s"]))
    lines = [
        "# Wall time of the last run, per rule (Snakemake benchmark files)",
        "",
        "| rule | jobs | wall time summed over jobs [s] |",
        "|---|---|---|",
    ]
    lines += [f"| {r} | {n} | {t:.1f} |" for r, (n, t) in sorted(per_rule.items())]
    text = "\n".join(lines) + "\n"
    Path(out).write_text(text)
    if out_html is not None:
        Path(out_html).write_text(markdown_html(text, "Wall time per rule"))

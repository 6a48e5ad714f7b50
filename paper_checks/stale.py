"""Outputs under results/ that the config no longer names (a configuration, return map or
reading removed or renamed): listed in the report, removed by
``python -m paper_checks stale --remove``. No claim reads them; the workflow never
deletes an output it did not make in this run."""

from __future__ import annotations

import shutil
from pathlib import Path

from springlegs.pipeline.config import DESIGN_PREFIX, GROUPS, design_points, search_jobs

from .readings.design import group_readings


def stale_outputs(results, config: dict, with_design: bool = True) -> list[Path]:
    """The sweep stores, metrics, return maps (and their own figures) and default-run
    readings under ``results`` of names that ``config`` does not have, and the readings
    study's factorial shares and the spring search's job records of another layout than its
    ``readings.chunks`` and ``optimize`` trials, workers and round_size (when the config has
    them).
    ``with_design``: the design map's points are the config's too (False: they are left
    out of the listing, for a caller given the study without its ``design`` section, as
    the report is)."""
    results = Path(results)
    sweeps = set(config["configurations"])
    if with_design and "design" in config:
        sweeps |= {p["name"] for p in design_points(config)}
    readings = {g: {r["slug"] for r in group_readings(config, g)} for g in GROUPS}
    keep = {
        "sweeps": lambda p: p.name.removesuffix(".zarr") in sweeps,
        "metrics": lambda p: p.name == "fig4_forces.csv" or p.name.rsplit("_per_", 1)[0] in sweeps,
        "returnmaps": lambda p: p.stem in config["returnmaps"],
        # a return map's own figure (rule plot_returnmap); the other figures are the study's
        "figures": lambda p: (
            not p.name.startswith("returnmap-")
            or p.stem.removeprefix("returnmap-") in config["returnmaps"]
        ),
        **{
            f"readings/{g}": lambda p, slugs=slugs: p.stem in slugs for g, slugs in readings.items()
        },
        "variants": lambda p: False,  # what readings.noise / explain replaced
    }
    # the jobs of an earlier layout (keys absent from the report's view of the study)
    chunks = config.get("readings", {}).get("chunks")
    if chunks is not None:
        keep["readings/factorial"] = lambda p, s={f"f{i}" for i in range(chunks)}: p.stem in s
    if "workers" in config.get("optimize", {}):
        jobs = {f"{r}-{w}" for r, w, _ in search_jobs(config["optimize"])}
        keep["optimize/workers"] = lambda p, s=jobs: p.stem in s
    out = []
    for folder, kept in keep.items():
        d = results / folder
        if not d.is_dir():
            continue
        for p in sorted(d.iterdir()):
            if p.name == "chunks" or p.name.startswith("."):
                continue
            if not with_design and p.name.startswith(DESIGN_PREFIX):
                continue
            if not kept(p):
                out.append(p)
    return out


def remove(paths: list[Path]) -> None:
    for p in paths:
        if p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink()

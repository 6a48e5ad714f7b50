"""Recompute the quantitative claims with one knob moved (config ``variants``).

Only the speeds a claim can turn on are recomputed, as the readings study does
(:mod:`paper_checks.probing`): the claim's own speed, one k~ row at every speed for a speed
range, and a walk from the study's boundary (results/metrics) for the highest / lowest
stable speed.
"""

from __future__ import annotations

import json
from pathlib import Path

from springlegs import metrics
from springlegs.simulate import Grid

from .claims import QUANTITATIVE, measure
from .probing import probes
from .providers import ComputeProvider


def study_values(entry: dict, per_speed: dict) -> dict:
    """A highest / lowest speed claim's value per configuration under the study's own knobs,
    from the main run's metrics (``per_speed``: name -> CSV): where the walks start."""
    out = {}
    if entry["kind"] not in ("highest_speed", "lowest_speed"):
        return out
    for name in entry["published"]:
        stable = [r["v0"] for r in metrics.read_csv(per_speed[name]) if r["stable_cells"] > 0]
        if stable:
            out[name] = stable[-1] if entry["kind"] == "highest_speed" else stable[0]
    return out


def run_variant(
    name: str,
    variant: dict,
    params: dict,
    speeds: list[float],
    registry: dict,
    per_speed: dict,
    out,
    stores: dict | None = None,
):
    """Measure every quantitative claim under ``variant``; write JSON to ``out``.

    ``params``: name -> the configuration's sweep parameters; ``speeds``: the study's
    speeds [m/s]; ``per_speed``: name -> the main run's per-speed metrics CSV files;
    ``stores``: name -> the main run's sweep stores, from which a variant that only loosens
    the compression bound takes every cell that did not fall by over-compression
    (``ComputeProvider._reuses_base``; the same values as computing them).
    """
    grid = Grid(**next(iter(params.values()))["grid"])
    base = ComputeProvider(params, variant, grid.k_tilde, grid.alpha0, {}, base=stores)
    allowed = [float(v) for v in speeds]
    claims = {}
    for cid, e in registry.items():
        if e["kind"] not in QUANTITATIVE:
            continue
        speeds_needed = probes(e, base, study_values(e, per_speed), allowed)
        r = measure(base.with_speeds(speeds_needed), cid, e)
        r["probed_speeds"] = speeds_needed
        claims[cid] = r
    doc = {
        "variant": name,
        "kind": variant["kind"],
        "knobs": {k: v for k, v in variant.items() if k != "kind"},
        "claims": claims,
    }
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    return doc

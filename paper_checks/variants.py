"""Recompute the quantitative claims with one knob moved (config ``variants``).

Only the speeds a claim can turn on are recomputed: the claim's own speed, or
the base result's boundary speeds and their neighbours (from results/metrics).
"""

from __future__ import annotations

import json
from pathlib import Path

from springlegs import metrics
from springlegs.simulate import Grid

from .claims import QUANTITATIVE, measure
from .providers import ComputeProvider


def _near(values, allowed):
    out = set()
    for v in values:
        if v is None or v != v:
            continue
        out.update({v - 1.0, v, v + 1.0})
    return sorted(x for x in out if x in allowed)


def probe_speeds(entry: dict, per_speed: dict, per_k: dict, allowed: list[float]) -> dict:
    """Speeds per configuration that decide the claim, from the base metrics
    (``per_speed``/``per_k``: name -> the metrics CSV files of the main run)."""
    allowed = [float(v) for v in allowed]
    probes = {}
    for name in entry["published"]:
        if "v0" in entry:
            probes[name] = [float(entry["v0"])] if float(entry["v0"]) in allowed else []
            continue
        rows_v = metrics.read_csv(per_speed[name])
        stable_v = [r["v0"] for r in rows_v if r["stable_cells"] > 0]
        if entry["kind"] == "speed_range":
            rows = metrics.read_csv(per_k[name])
            try:
                j = metrics.grid_row([r["k_tilde"] for r in rows], entry["k_tilde"])
            except ValueError:  # no node at the claim's k~: the claim is not evaluated
                probes[name] = []
                continue
            probes[name] = _near([rows[j]["v_low"], rows[j]["v_high"]], allowed)
        elif entry["kind"] == "highest_speed":
            probes[name] = _near(stable_v[-1:], allowed)
        else:  # lowest_speed
            probes[name] = _near(stable_v[:1], allowed)
    return probes


def run_variant(
    name: str,
    variant: dict,
    params: dict,
    speeds: list[float],
    registry: dict,
    per_speed: dict,
    per_k: dict,
    out,
    stores: dict | None = None,
):
    """Measure every quantitative claim under ``variant``; write JSON to ``out``.

    ``params``: name -> the configuration's sweep parameters; ``speeds``: the study's
    speeds [m/s]; ``per_speed``/``per_k``: name -> the main run's metrics CSV files;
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
        probes = probe_speeds(e, per_speed, per_k, allowed)
        r = measure(base.with_speeds(probes), cid, e)
        r["probed_speeds"] = probes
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

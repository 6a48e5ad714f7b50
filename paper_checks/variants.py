"""Recompute the quantitative claims with one knob moved (config ``variants``).

Only the speeds a claim can turn on are recomputed: the claim's own speed, or
the base result's boundary speeds and their neighbours (from results/metrics).
"""

from __future__ import annotations

import json
from pathlib import Path

from springlegs import metrics
from springlegs.pipeline.config import speeds as config_speeds
from springlegs.pipeline.config import sweep_params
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


def probe_speeds(entry: dict, metrics_dir: Path, allowed: list[float]) -> dict:
    """Speeds per configuration that decide the claim, from the base metrics."""
    allowed = [float(v) for v in allowed]
    probes = {}
    for name in entry["published"]:
        if "v0" in entry:
            probes[name] = [float(entry["v0"])] if float(entry["v0"]) in allowed else []
            continue
        per_speed = metrics.read_csv(metrics_dir / f"{name}_per_speed.csv")
        stable_v = [r["v0"] for r in per_speed if r["stable_cells"] > 0]
        if entry["kind"] == "speed_range":
            rows = metrics.read_csv(metrics_dir / f"{name}_per_k.csv")
            j = min(range(len(rows)), key=lambda i: abs(rows[i]["k_tilde"] - entry["k_tilde"]))
            probes[name] = _near([rows[j]["v_low"], rows[j]["v_high"]], allowed)
        elif entry["kind"] == "highest_speed":
            probes[name] = _near(stable_v[-1:], allowed)
        else:  # lowest_speed
            probes[name] = _near(stable_v[:1], allowed)
    return probes


def run_variant(name: str, variant: dict, config: dict, registry: dict, metrics_dir, out):
    """Measure every quantitative claim under ``variant``; write JSON to ``out``."""
    grid = Grid(**config["grid"])
    params = {n: sweep_params(config, n) for n in config["configurations"]}
    base = ComputeProvider(params, variant, grid.k_tilde, grid.alpha0, {})
    allowed = config_speeds(config)
    claims = {}
    for cid, e in registry.items():
        if e["kind"] not in QUANTITATIVE:
            continue
        probes = probe_speeds(e, Path(metrics_dir), allowed)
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

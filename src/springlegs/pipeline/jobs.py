"""The work of each Snakemake rule, as plain functions of paths and parameters.

The scripts in ``workflow/scripts`` only unpack ``snakemake`` and call these, so
every stage can be run and tested without Snakemake.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .. import metrics
from ..models import leg
from ..returnmap import energy_of, fall_counts, return_map
from ..simulate import Grid, Integrator
from ..store import config_hash, merge_stores, provenance, read_store, sweep, write_store


def sweep_chunk(out: str, params: dict, speeds: list[float], threads: int = 1) -> None:
    """Sweep one chunk of speeds of one configuration into the zarr store ``out``."""
    ds = sweep(
        params["model"],
        params["beta0"],
        speeds,
        Grid(**params["grid"]),
        params["max_steps"],
        params["y0"],
        Integrator(**params["integrator"]),
        max_compression=params["max_compression"],
        threads=threads,
        progress=False,
        config_hash_=config_hash(params),
    )
    write_store(ds, out)


def merge_sweep(chunks: list[str], out: str) -> None:
    merge_stores(chunks, out)


def sweep_metrics(store: str, out_per_speed: str, out_per_k: str) -> None:
    """Per-speed and per-k_tilde metrics of one sweep store (spec §4) as CSV."""
    ds = read_store(store)
    metrics.write_csv(metrics.per_speed(ds), out_per_speed)
    metrics.write_csv(metrics.per_k_tilde(ds), out_per_k)


FIG4_BETA0 = (115.0, 140.0, 165.0)


def fig4_forces(out: str, beta0s=FIG4_BETA0, max_compression: float = 0.3, n: int = 301) -> None:
    """Normalised force F/F10% vs compression dl/l0 in [0, max] for every model and beta0."""
    x = np.linspace(0.0, max_compression, n)
    cols = {"compression": x}
    for b in beta0s:
        for model in ("slip", "constant", "jcurve"):
            m = leg(model, 1.0, b)
            cols[f"{model}-{b:g}"] = m.force(x) / m.force_10
    rows = [{k: float(v[i]) for k, v in cols.items()} for i in range(n)]
    metrics.write_csv(rows, out)


def _clean(a):
    return [None if (isinstance(v, float) and math.isnan(v)) else v for v in a]


def returnmap_job(name: str, spec: dict, n_points: int, span: float, out: str) -> None:
    """All curves of one return-map figure (each beta0 x alpha0 x speed) and fixed points."""
    curves = []
    energies = [("energy", spec["energy"])] if "energy" in spec else [("v0", v) for v in spec["v0"]]
    for b in spec["beta0"]:
        m = leg(
            spec["model"],
            spec["k_tilde"],
            b,
            **({"max_compression": spec["max_compression"]} if "max_compression" in spec else {}),
        )
        for a in spec["alpha0"]:
            for kind, val in energies:
                e = val if kind == "energy" else energy_of(m, val)
                rm = return_map(m, a, e, n=n_points, span=span)
                curves.append(
                    {
                        "beta0": float(b),
                        "alpha0": float(a),
                        "energy": float(e),
                        "v0": float(val) if kind == "v0" else math.sqrt(2 * (e / m.m - m.g)),
                        "k_tilde": float(spec["k_tilde"]),
                        "max_compression": m.max_compression,
                        "y": [float(y) for y in rm.y],
                        "y_next": _clean([float(y) for y in rm.y_next]),
                        "fall": [int(f) for f in rm.fall],
                        "fixed_points": [fp.as_dict() for fp in rm.fixed_points],
                        "falls": fall_counts(rm),
                    }
                )
    doc = {
        "name": name,
        "spec": spec,
        "curves": curves,
        **{"provenance": provenance(config_hash({"spec": spec, "n": n_points, "span": span}))},
    }
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(doc, indent=1) + "\n")

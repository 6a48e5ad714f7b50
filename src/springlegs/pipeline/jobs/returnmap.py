"""Stage 3 jobs: the apex return maps of Fig. 7 and 8 and their fixed points."""

from __future__ import annotations

import json
import math
from pathlib import Path

from ...models import MAX_COMPRESSION, leg
from ...returnmap import energy_of, extended_map, fall_counts
from ...simulate import Integrator
from ...store import config_hash, provenance

#: what a return map's ``returnmap_hash`` is a digest of
RETURNMAP_HASH_COVERS = (
    "sha256 (16 hex) of the sorted JSON of the map's spec (the config's "
    "returnmaps entry), returnmap_points (n) and returnmap_span (span), and the study's "
    "stance integrator (integrator) and compression bound (max_compression) when they are "
    "not the library's defaults"
)


def _clean(a):
    return [None if (isinstance(v, float) and math.isnan(v)) else v for v in a]


def returnmap_curves(
    spec: dict, n_points: int, span: float, integrator: Integrator | None = None, **leg_kw
) -> list[dict]:
    """Every curve of one return-map figure (each beta0 x alpha0 x speed; the leg's spring
    as data if the spec gives one, as a configuration's) with its fixed points, a curve
    without one continued up to E/(m g) (:func:`springlegs.returnmap.extended_map`).
    ``integrator`` and ``leg_kw`` (e.g. ``max_compression``, ``g``; the spec's own
    ``max_compression`` wins) are the readings study's knobs; by default the library's."""
    curves = []
    energies = [("energy", spec["energy"])] if "energy" in spec else [("v0", v) for v in spec["v0"]]
    kw = dict(leg_kw)
    if "max_compression" in spec:
        kw["max_compression"] = spec["max_compression"]
    integrator = integrator or Integrator()
    for b in spec.get("beta0") or [None]:  # SLIP has no knee angle
        m = leg(spec["model"], spec["k_tilde"], b, spring=spec.get("spring"), **kw)
        for a in spec["alpha0"]:
            for kind, val in energies:
                e = val if kind == "energy" else energy_of(m, val)
                y, y_next, fall, fps, first_end = extended_map(m, a, e, n_points, span, integrator)
                curves.append(
                    {
                        "beta0": None if b is None else float(b),
                        "alpha0": float(a),
                        "energy": float(e),
                        "v0": float(val) if kind == "v0" else math.sqrt(2 * (e / m.m - m.g)),
                        "k_tilde": float(spec["k_tilde"]),
                        "max_compression": m.max_compression,
                        "y": [float(v) for v in y],
                        "y_next": _clean([float(v) for v in y_next]),
                        "fall": [int(f) for f in fall],
                        "fixed_points": [fp.as_dict() for fp in fps],
                        "falls": fall_counts(fall),
                        "y_map_end": first_end,
                        "searched_to": float(y[-1]),
                    }
                )
    return curves


def returnmap_job(
    name: str,
    spec: dict,
    n_points: int,
    span: float,
    out: str,
    integrator: dict | None = None,
    max_compression: float = MAX_COMPRESSION,
) -> None:
    """All curves of one return-map figure and their fixed points, as JSON at ``out``;
    ``integrator`` (rtol, atol; None: the default) and ``max_compression`` (unless the
    spec sets its own): the study's."""
    integ = Integrator(**(integrator or {}))
    curves = returnmap_curves(spec, n_points, span, integ, max_compression=max_compression)
    covered = {"spec": spec, "n": n_points, "span": span}
    if integ != Integrator():
        covered["integrator"] = integ.as_dict()
    if float(max_compression) != MAX_COMPRESSION:
        covered["max_compression"] = float(max_compression)
    doc = {
        "name": name,
        "spec": spec,
        "curves": curves,
        "provenance": {
            **provenance(),
            "returnmap_hash": config_hash(covered),
            "returnmap_hash_covers": RETURNMAP_HASH_COVERS,
        },
    }
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(doc, indent=1) + "\n")

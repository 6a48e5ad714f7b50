"""Every claim under one reading, computing only what each claim needs, and the jobs of
the one-at-a-time set and of a factorial chunk."""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

from springlegs import metrics
from springlegs.simulate import Grid

from ..claims import QUANTITATIVE, difference, measure
from ..probing import probes, study_start
from ..providers import ComputeProvider
from ..values import plain
from ..verdicts import bound_of, censored, rounding_of, verdict
from .design import (
    KNOBS,
    as_provider_knobs,
    chunk,
    factorial,
    moving_knobs,
    one_at_a_time,
    reading_name,
    simulation_key,
)

#: the qualitative claims a reading decides from stable maps: comparisons over a speed
#: interval (Q2-Q5: full maps at every speed in it) and at one speed (Q6)
QUALITATIVE_KINDS = (
    "smallest_region",
    "largest_region",
    "lowest_k_min",
    "widest_alpha",
    "smaller_beta0_larger_region",
)


#: ... and from curves: the forces of Fig. 4 (Q1; closed form, g the only knob that reaches
#: them, and it cancels in F/F10%) and the return maps of Fig. 7 and 8 (Q7-Q9; the
#: integrator, the compression bound, unless the map sets its own, and g reach them)
CURVE_KINDS = ("force_ordering", "returnmap_fixed_points", "returnmap_alpha0_order")


class CurveProvider:
    """Fig. 4's forces and the return maps of the study, recomputed under a reading's knobs
    (``as_provider_knobs``): the provider interface of the curve claims (``forces``,
    ``returnmap``). ``study``: the config's returnmaps, returnmap_points, returnmap_span,
    max_compression. Maps are cached in ``cache`` per knobs (the grid and the stability
    criterion do not reach them)."""

    def __init__(self, study: dict, knobs: dict, cache: dict):
        self.study = study
        self.knobs = knobs
        self.cache = cache

    def _leg_kw(self) -> dict:
        return {"g": self.knobs["g"]}

    def forces(self):
        from springlegs.pipeline.jobs.metrics import fig4_force_table

        key = ("forces", self.knobs["g"])
        if key not in self.cache:
            beta0s = self.study["fig4_beta0"]
            cols = fig4_force_table(beta0s, self.study["max_compression"], **self._leg_kw())
            self.cache[key] = {k: [float(x) for x in v] for k, v in cols.items()}
        return self.cache[key]

    def returnmap(self, name):
        from springlegs.pipeline.jobs.returnmap import returnmap_curves
        from springlegs.simulate import Integrator

        integ = self.knobs["integrator"]
        mc = self.knobs.get("max_compression", self.study["max_compression"])
        key = (
            "returnmap",
            name,
            tuple(sorted(integ.items())),
            mc,
            self.knobs["g"],
        )
        if key not in self.cache:
            curves = returnmap_curves(
                self.study["returnmaps"][name],
                self.study["returnmap_points"],
                self.study["returnmap_span"],
                Integrator(**integ),
                max_compression=mc,
                **self._leg_kw(),
            )
            spec = self.study["returnmaps"][name]
            self.cache[key] = {"name": name, "spec": spec, "curves": curves}
        return self.cache[key]


def grid_free(kind: str, value, cell_area: float):
    """A claim value in grid-free units: stable cells as an area [deg x k_tilde]."""
    if value is None:
        return None
    if kind == "stable_cells":
        return float(value) * cell_area
    return value


@dataclass
class Context:
    """What every reading is measured against: the study's own results and claims.

    ``registry``: the claims measured; ``params``: configuration -> sweep parameters;
    ``speeds``: the study's speeds [m/s]; ``grid``: the study's (config ``grid``);
    ``per_speed``: configuration -> the study's per-speed metrics CSV (where the walks of a
    highest / lowest speed start, :func:`paper_checks.probing.study_start`);
    ``tolerances``: claim -> configuration -> tolerance, None for the rounding alone;
    ``stores``: configuration -> the study's store, whose cells a looser compression bound
    reuses (``ComputeProvider._reuses_base``); ``curves``: what :class:`CurveProvider`
    recomputes the curve claims from (None: no curve claims)."""

    registry: dict
    params: dict
    speeds: list
    grid: dict
    per_speed: dict
    tolerances: dict = field(default_factory=dict)
    stores: dict | None = None
    curves: dict | None = None

    @cached_property
    def start(self) -> dict:
        return study_start(self.registry, self.per_speed)


def measure_reading(
    ctx: Context, name: str, knobs: dict, provider_knobs: dict, n: int | None, cache: dict
) -> dict:
    """Every claim of ``ctx.registry`` under one reading: the quantitative ones, those of
    :data:`QUALITATIVE_KINDS` and, given ``ctx.curves``, those of :data:`CURVE_KINDS`.

    ``name``, ``knobs``: the reading as the config names it; ``provider_knobs``: the same
    as ComputeProvider knobs; ``n``: its grid (n x n over the study's ranges; None: the
    study's grid); ``cache``: shared between readings of one simulation. Returns
    ``{name, knobs, claims: {cid: {configuration: {...}}}, cells}``."""
    grid = Grid(**ctx.grid) if n is None else Grid(**{**ctx.grid, "n_k": n, "n_alpha": n})
    area0 = metrics_area(Grid(**ctx.grid))
    area = metrics_area(grid)
    refined = (grid.n_k, grid.n_alpha) != (ctx.grid["n_k"], ctx.grid["n_alpha"])
    base = ComputeProvider(
        ctx.params, provider_knobs, grid.k_tilde, grid.alpha0, {}, cache, ctx.stores
    )
    cells0 = base.cells[0]
    allowed = [float(v) for v in ctx.speeds]
    claims = {}
    for cid, e in ctx.registry.items():
        if e["kind"] in QUANTITATIVE:
            pr = probes(e, base, ctx.start[cid], allowed)
            # on the study's own grid a reading judges as the report does (a claim counted
            # on a grid is not evaluated on another than its published value's); a refined
            # grid compares in grid-free units, the published value converted on its own
            m = measure(base.with_speeds(pr), cid, e, grid_free=refined)
            pub_area = metrics_area(Grid(**e["grid"])) if "grid" in e else area0
            rec = {}
            for cfg, pub in e["published"].items():
                meas = None if m["measured"] is None else m["measured"][cfg]
                rounding = rounding_of(e, cfg)
                tol = (ctx.tolerances.get(cid) or {}).get(cfg, rounding)
                gf = grid_free(e["kind"], meas, area)
                pub_gf = grid_free(e["kind"], pub, pub_area)
                scale = pub_area if e["kind"] == "stable_cells" else 1.0
                det = m["details"].get(cfg, {})
                why = m.get("not_evaluated") or censored(
                    meas, pub, det, rounding, tol, e.get("units", "")
                )
                judged = not why
                rec[cfg] = {
                    "measured": meas,
                    "gridfree": gf,
                    "published_gridfree": pub_gf,
                    "verdict": verdict(gf, pub_gf, rounding * scale, tol * scale)
                    if judged
                    else "not evaluated",
                    "distance": difference(gf, pub_gf) if judged else None,
                    "probed_speeds": pr[cfg],
                }
                if why:
                    rec[cfg]["why"] = why
                bound = bound_of(meas, det)
                if bound:  # a value the sweep bounds on one side only (none: no key)
                    rec[cfg]["bound"] = bound
            claims[cid] = rec
        elif e["kind"] in QUALITATIVE_KINDS:
            if "v0" in e:  # only speeds the study sweeps, as for the quantitative claims
                vs = [float(e["v0"])] if float(e["v0"]) in allowed else []
            else:
                lo, hi = e["speeds"]
                vs = [v for v in allowed if lo <= v <= hi]
            needed = {n_: vs for n_ in e["configurations"]}
            m = measure(base.with_speeds(needed), cid, e)
            claims[cid] = _yes_no(m, e)
        elif e["kind"] in CURVE_KINDS and ctx.curves is not None:
            m = measure(CurveProvider(ctx.curves, provider_knobs, cache), cid, e)
            claims[cid] = _yes_no(m, e)
    return {"name": name, "knobs": knobs, "claims": claims, "cells": base.cells[0] - cells0}


def _yes_no(m: dict, e: dict) -> dict:
    """A qualitative claim's record under a reading (its value is yes / no)."""
    ok = m["measured"] == e["published"]
    rec = {
        "measured": m["measured"],
        "gridfree": m["measured"],
        "published_gridfree": e["published"],
        "verdict": "not evaluated"
        if "not_evaluated" in m
        else ("reproduced" if ok else "not reproduced"),
        "distance": 0.0 if ok else 1.0,
    }
    if "not_evaluated" in m:
        rec.update(distance=None, why=m["not_evaluated"])
    return {"all": rec}


def metrics_area(grid: Grid) -> float:
    """Area of one grid cell [deg x k_tilde] (the grid spacings of ``metrics.spacing``)."""
    return metrics.spacing(grid.alpha0) * metrics.spacing(grid.k_tilde)


def run_readings(section, readings, ctx: Context, out, progress=None) -> dict:
    """Measure ``readings`` of the readings study (sorted by simulation, so each shares its
    maps); the JSON document, also written to ``out`` unless it is None."""
    docs = []
    by_sim = {}
    for r in readings:
        by_sim.setdefault(simulation_key(r), []).append(r)
    for i, (_sim, rs) in enumerate(sorted(by_sim.items())):
        cache = {}
        for r in rs:
            name = reading_name(r, section["today"])
            knobs = {k: r[k] for k in KNOBS}
            docs.append(
                measure_reading(
                    ctx, name, knobs, as_provider_knobs(section, r), int(r["grid"]), cache
                )
            )
        if progress:
            progress(i + 1, len(by_sim), rs[0])
    doc = {"readings": docs}
    if out is not None:
        _write(doc, out)
    return doc


def run_group_reading(group: str, r: dict, ctx: Context, out) -> dict:
    """One reading ``r`` of ``readings.<group>`` (one record of ``design.group_readings``)
    for check_claims: the quantitative claims on the study's grid, with the rounding as the
    tolerance (the tolerances are what the noise readings decide). Writes
    ``{group, readings: [doc]}``."""
    quantitative = {c: e for c, e in ctx.registry.items() if e["kind"] in QUANTITATIVE}
    ctx = replace(ctx, registry=quantitative, tolerances={}, curves=None)
    doc = {
        "group": group,
        "readings": [measure_reading(ctx, r["name"], r["knobs"], r["provider"], None, {})],
    }
    _write(doc, out)
    return doc


def _write(doc: dict, out) -> None:
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(doc, indent=1, sort_keys=True, default=plain) + "\n")


def _progress(what):
    def report(i, n, r):
        sys.stderr.write(f"{what}: simulation {i}/{n} done ({simulation_key(r)})\n")
        sys.stderr.flush()

    return report


def curve_inputs(config: dict) -> dict:
    """What the curve claims (Q1, Q7-Q9) are recomputed from, of a study ``config``: its
    return maps and their resolution, its fall bound and Fig. 4's knee angles (the
    ``curves`` of :class:`Context`)."""
    keep = ("returnmaps", "returnmap_points", "returnmap_span", "max_compression")
    return {k: config[k] for k in keep} | {"fig4_beta0": config["figures"]["fig4_beta0"]}


def study_context(registry, checks_path, params, speeds, grid, per_speed, stores, curves):
    """The :class:`Context` of the readings study's jobs: today's tolerances from
    checks.json."""
    checks = json.loads(Path(checks_path).read_text())
    tol = {cid: c.get("tolerance") for cid, c in checks.items()}
    return Context(registry, params, speeds, grid, per_speed, tol, stores, curves)


def run_one_at_a_time(section, ctx: Context, out):
    """The one-at-a-time readings, and the knobs that move a claim (for the factorial)."""
    doc = run_readings(section, one_at_a_time(section), ctx, None, _progress("one-at-a-time"))
    doc["moving_knobs"] = moving_knobs(doc)
    _write(doc, out)
    return doc


def run_factorial_chunk(section, ctx: Context, oat_path, i, n, out):
    """Share ``i`` of ``n`` of the factorial readings (knobs from the one-at-a-time set)."""
    knobs = json.loads(Path(oat_path).read_text())["moving_knobs"]
    mine = chunk(factorial(section, knobs), i, n)
    return run_readings(section, mine, ctx, out, _progress(f"factorial share {i + 1}/{n}"))

"""Every claim under one reading, computing only what each claim needs, and the jobs of
the one-at-a-time set and of a factorial chunk."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from springlegs import metrics
from springlegs.simulate import Grid

from ..claims import QUANTITATIVE, difference, measure
from ..probing import probes
from ..providers import ComputeProvider
from ..report import censored, rounding_of, verdict
from ..values import plain
from .design import (
    KNOBS,
    chunk,
    factorial,
    moving_knobs,
    one_at_a_time,
    reading_name,
    simulation_key,
    variant_of,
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
    (``variant_of``): the provider interface of the curve claims (``forces``,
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
            self.cache[key] = {"name": name, "curves": curves}
        return self.cache[key]


def grid_free(kind: str, value, cell_area: float):
    """A claim value in grid-free units: stable cells as an area [deg x k_tilde]."""
    if value is None:
        return None
    if kind == "stable_cells":
        return float(value) * cell_area
    return value


def measure_reading(
    section: dict,
    reading: dict,
    registry: dict,
    checks: dict,
    params: dict,
    speeds: list[float],
    study_grid: dict,
    cache: dict,
    study: dict | None = None,
) -> dict:
    """Every claim of the registry under one reading: the quantitative ones, those of
    :data:`QUALITATIVE_KINDS` and, given ``study`` (:class:`CurveProvider`), those of
    :data:`CURVE_KINDS`.

    ``checks``: today's checks.json claims (tolerances, the walks' start); ``params``:
    configuration -> sweep parameters; ``cache``: shared between readings of one
    simulation. Returns ``{name, knobs, claims: {cid: {configuration: {...}}}, cells}``."""
    n = int(reading["grid"])
    grid = Grid(**{**study_grid, "n_k": n, "n_alpha": n})
    g0 = Grid(**study_grid)
    area0 = metrics_area(g0)
    area = metrics_area(grid)
    knobs = variant_of(section, reading)
    base = ComputeProvider(params, knobs, grid.k_tilde, grid.alpha0, {}, cache)
    cells0 = base.cells[0]
    allowed = [float(v) for v in speeds]
    claims = {}
    for cid, e in registry.items():
        if e["kind"] in QUANTITATIVE:
            c = checks[cid]
            pr = probes(e, base, c.get("measured") or {}, allowed)
            m = measure(base.with_speeds(pr), cid, e)
            rec = {}
            for name, pub in e["published"].items():
                meas = None if m["measured"] is None else m["measured"][name]
                rounding = rounding_of(e, name)
                tol = c["tolerance"][name] if c.get("tolerance") else rounding
                gf = grid_free(e["kind"], meas, area)
                pub_gf = grid_free(e["kind"], pub, area0)
                scale = area0 if e["kind"] == "stable_cells" else 1.0
                det = m["details"].get(name, {})
                judged = "not_evaluated" not in m and not censored(
                    meas, pub, det, tol, e.get("units", "")
                )
                rec[name] = {
                    "measured": meas,
                    "gridfree": gf,
                    "published_gridfree": pub_gf,
                    "verdict": verdict(gf, pub_gf, rounding * scale, tol * scale)
                    if judged
                    else "not evaluated",
                    "distance": difference(gf, pub_gf) if judged else None,
                }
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
        elif e["kind"] in CURVE_KINDS and study is not None:
            m = measure(CurveProvider(study, knobs, cache), cid, e)
            claims[cid] = _yes_no(m, e)
    return {
        "name": reading_name(reading, section["today"]),
        "knobs": {k: reading[k] for k in KNOBS},
        "claims": claims,
        "cells": base.cells[0] - cells0,
    }


def _yes_no(m: dict, e: dict) -> dict:
    """A qualitative claim's record under a reading (its value is yes / no)."""
    ok = m["measured"] == e["published"]
    return {
        "all": {
            "measured": m["measured"],
            "gridfree": m["measured"],
            "published_gridfree": e["published"],
            "verdict": "not evaluated"
            if "not_evaluated" in m
            else ("reproduced" if ok else "not reproduced"),
            "distance": 0.0 if ok else 1.0,
        }
    }


def metrics_area(grid: Grid) -> float:
    """Area of one grid cell [deg x k_tilde] (the grid spacings of ``metrics.spacing``)."""
    return metrics.spacing(grid.alpha0) * metrics.spacing(grid.k_tilde)


def run_readings(
    section, readings, registry, checks, params, speeds, study_grid, out, progress=None, study=None
) -> dict:
    """Measure ``readings`` (sorted by simulation, so each shares its maps); the JSON
    document, also written to ``out`` unless it is None."""
    docs = []
    by_sim = {}
    for r in readings:
        by_sim.setdefault(simulation_key(r), []).append(r)
    for i, (_sim, rs) in enumerate(sorted(by_sim.items())):
        cache = {}
        for r in rs:
            docs.append(
                measure_reading(
                    section, r, registry, checks, params, speeds, study_grid, cache, study
                )
            )
        if progress:
            progress(i + 1, len(by_sim), rs[0])
    doc = {"readings": docs}
    if out is not None:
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


def _run_job(what, section, readings, registry, checks_path, params, speeds, grid, out, study):
    """A readings job: today's checks.json, then :func:`run_readings` with progress lines."""
    checks = json.loads(Path(checks_path).read_text())
    args = (section, readings, registry, checks, params, speeds, grid, out)
    return run_readings(*args, _progress(what), study)


def run_one_at_a_time(section, registry, checks_path, params, speeds, study_grid, out, study=None):
    """The one-at-a-time readings, and the knobs that move a claim (for the factorial)."""
    oat = one_at_a_time(section)
    doc = _run_job(
        "one-at-a-time",
        section,
        oat,
        registry,
        checks_path,
        params,
        speeds,
        study_grid,
        None,
        study,
    )
    doc["moving_knobs"] = moving_knobs(doc)
    _write(doc, out)
    return doc


def run_factorial_chunk(
    section, registry, checks_path, oat_path, i, n, params, speeds, study_grid, out, study=None
):
    """Share ``i`` of ``n`` of the factorial readings (knobs from the one-at-a-time set)."""
    knobs = json.loads(Path(oat_path).read_text())["moving_knobs"]
    mine = chunk(factorial(section, knobs), i, n)
    what = f"factorial share {i + 1}/{n}"
    return _run_job(
        what, section, mine, registry, checks_path, params, speeds, study_grid, out, study
    )

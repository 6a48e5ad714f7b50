"""The readings study: every claim recomputed under other plausible readings of the methods.

A *reading* is one value per knob (config ``readings``): the over-compression bound, the
stability criterion, the stance integrator, g and the grid resolution. The design is the
one-at-a-time set around today's reading (the study's own, which stays the default) plus a
full factorial of the knobs that move any claim in the one-at-a-time set (less those in
``factorial_exclude``: the grid is the resolution study, varied one at a time).

Each reading recomputes only what its claims need (``ComputeProvider``): the claim's own
speed for the per-speed claims, one k_tilde row at every speed for the speed ranges, and
for the highest / lowest stable speed a walk from today's value to the reading's
boundary (full maps at the speeds walked). Verdicts use the tolerances of checks.json
(rounding + the noise variants' sensitivity); claims counted in grid cells are compared
in grid-free units (stable region as an area in deg x k_tilde), so that readings on
other grids are comparable.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
import sys
from pathlib import Path

import numpy as np

from springlegs import metrics
from springlegs.models import GRAVITY
from springlegs.simulate import Grid

from .claims import QUANTITATIVE, difference, measure
from .probing import probes
from .providers import STABILITY_RULES, ComputeProvider
from .report import VERDICT_ORDER, censored, rounding_of, verdict

#: the knobs, in the order the matrix shows them
KNOBS = ("max_compression", "stability", "integrator", "g", "grid")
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


class ReadingsError(ValueError):
    """A ``readings`` config section that is malformed or disagrees with the study."""


def _label(v) -> str:
    if v is None:
        return "none"
    return f"{v:g}" if isinstance(v, float) else str(v)


def check_readings(config: dict) -> dict:
    """The ``readings`` section with today's reading, the study's own, derived from the
    study (so the default study keeps it, whatever the config says): its compression bound,
    "survive" as the stability rule, its integrator (named ``study`` unless the section
    names it) and g, and its grid (which must be square). Today's values join the knobs'
    values when missing. Returns a new section; ReadingsError names a bad key."""
    r = copy.deepcopy(config["readings"])
    for name, st in r["stability"].items():
        if st["rule"] not in STABILITY_RULES:
            raise ReadingsError(f"config key readings.stability.{name}.rule: unknown")
        if st["rule"] != "survive" and "tol" not in st:
            raise ReadingsError(
                f"config key readings.stability.{name}: rule {st['rule']} needs tol"
            )
    for k in r["factorial_exclude"]:
        if k not in KNOBS:
            raise ReadingsError(f"config key readings.factorial_exclude: unknown knob {k!r}")
    g = config["grid"]
    if g["n_k"] != g["n_alpha"]:
        raise ReadingsError(
            f"config key grid: the readings study refines square grids; the study's is "
            f"{g['n_k']} x {g['n_alpha']}"
        )
    mc = float(config["max_compression"])
    if mc not in [v for v in r["max_compression"] if v != "none"]:
        r["max_compression"] = sorted([v for v in r["max_compression"] if v != "none"] + [mc]) + (
            ["none"] if "none" in r["max_compression"] else []
        )
    survive = [n for n, st in r["stability"].items() if st["rule"] == "survive"]
    if not survive:
        r["stability"] = {"survive": {"rule": "survive"}, **r["stability"]}
        survive = ["survive"]
    study_i = {"method": "dop853", **config["integrator"]}
    same = [n for n, v in r["integrator"].items() if v == study_i]
    if not same:
        if "study" in r["integrator"]:
            raise ReadingsError(
                "config key readings.integrator.study: the name of the study's own "
                f"integrator ({study_i}), which it is not"
            )
        r["integrator"] = {"study": study_i, **r["integrator"]}
        same = ["study"]
    if GRAVITY not in [float(v) for v in r["g"]]:
        r["g"] = [GRAVITY] + list(r["g"])
    if g["n_k"] not in r["grid"]:
        r["grid"] = sorted([g["n_k"]] + list(r["grid"]))
    r["today"] = {
        "max_compression": mc,
        "stability": survive[0],
        "integrator": same[0],
        "g": GRAVITY,
        "grid": g["n_k"],
    }
    return r


def knob_values(section: dict, knob: str) -> list:
    """A knob's values as the readings name them (names for stability and integrator)."""
    return list(section[knob])


def _key(reading: dict) -> tuple:
    return tuple(_label(reading[k]) for k in KNOBS)


def reading_name(reading: dict, today: dict) -> str:
    """A reading's name: the knobs it moves from today's, ``today`` when none."""
    moved = [f"{k}={_label(reading[k])}" for k in KNOBS if reading[k] != today[k]]
    return ", ".join(moved) if moved else "today"


def one_at_a_time(section: dict) -> list[dict]:
    """Today's reading, then each other value of each knob with the rest at today's."""
    today = dict(section["today"])
    out = [today]
    for k in KNOBS:
        for v in knob_values(section, k):
            if v != today[k]:
                out.append({**today, k: v})
    return out


def sensitivity(readings: list[dict]) -> dict:
    """Claim -> the knobs whose one-at-a-time readings change its grid-free value from
    today's (in :data:`KNOBS` order). ``readings``: today's and one-at-a-time readings
    (others are ignored)."""
    today = next(r for r in readings if r["name"] == "today")
    out = {cid: [] for cid in today["claims"]}
    for r in readings:
        moved = [k for k in KNOBS if r["knobs"][k] != today["knobs"][k]]
        if r.get("design", "one-at-a-time") != "one-at-a-time" or len(moved) != 1:
            continue
        for cid, c in today["claims"].items():
            if moved[0] not in out[cid] and _values_key(r["claims"][cid]) != _values_key(c):
                out[cid].append(moved[0])
    return {cid: [k for k in KNOBS if k in ks] for cid, ks in out.items()}


def moving_knobs(oat_doc: dict) -> list[str]:
    """Knobs whose one-at-a-time readings change some claim's value (grid-free units)."""
    moved = {k for ks in sensitivity(oat_doc["readings"]).values() for k in ks}
    return [k for k in KNOBS if k in moved]


def factorial(section: dict, knobs: list[str]) -> list[dict]:
    """Every combination of the given knobs' values (less ``factorial_exclude``), the rest
    at today's value; readings of the one-at-a-time set are left out (computed there)."""
    today = dict(section["today"])
    ks = [k for k in knobs if k not in section["factorial_exclude"]]
    oat = {_key(r) for r in one_at_a_time(section)}
    out = []
    for combo in itertools.product(*(knob_values(section, k) for k in ks)):
        r = {**today, **dict(zip(ks, combo, strict=True))}
        if _key(r) not in oat:
            out.append(r)
    return out


def simulation_key(reading: dict) -> tuple:
    """What a reading recomputes (all but the stability criterion, which the kernels'
    outputs decide for every criterion at once)."""
    return tuple(_label(reading[k]) for k in KNOBS if k != "stability")


def chunk(readings: list[dict], i: int, n: int) -> list[dict]:
    """The ``i``-th of ``n`` shares of ``readings``, whole simulations per share (readings
    that differ only in their stability criterion stay together)."""
    sims = sorted({simulation_key(r) for r in readings})
    mine = {s for j, s in enumerate(sims) if j % n == i}
    return [r for r in readings if simulation_key(r) in mine]


def variant_of(section: dict, reading: dict) -> dict:
    """A reading as ComputeProvider knobs. Today's compression bound is left to each
    configuration (one may set its own), so that today's reading is the study's."""
    mc = reading["max_compression"]
    out = {
        "integrator": dict(section["integrator"][reading["integrator"]]),
        "g": float(reading["g"]),
        "stability": dict(section["stability"][reading["stability"]]),
    }
    if mc != section["today"]["max_compression"]:
        out["max_compression"] = None if mc == "none" else float(mc)
    return out


# ------------------------------------------------------------------------ measuring
def grid_free(kind: str, value, cell_area: float):
    """A claim value in grid-free units: stable cells as an area [deg x k_tilde]."""
    if value is None:
        return None
    if kind == "stable_cells":
        return float(value) * cell_area
    return value


def _worst(verdicts) -> str:
    return max(verdicts, key=VERDICT_ORDER.index)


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
    Path(out).write_text(json.dumps(doc, indent=1, sort_keys=True, default=_json) + "\n")


def _json(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(type(o))


# ------------------------------------------------------------------------ the matrix
#: matrix.csv columns (the knobs after ``design``)
MATRIX_COLUMNS = (
    ("reading", "design")
    + KNOBS
    + ("claim", "configuration", "measured", "gridfree", "published_gridfree", "verdict")
)
#: units of a claim kind's grid-free value
GRIDFREE_UNITS = {
    "speed_range": "m/s",
    "highest_speed": "m/s",
    "lowest_speed": "m/s",
    "alpha_widths": "deg",
    "stable_cells": "deg x k~ (area)",
    "minimum_k_tilde": "1",
}


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "/".join(_cell(x) for x in v)
    if isinstance(v, float):
        return f"{v:.10g}"
    return str(v)


def claim_verdict(c: dict) -> str:
    """A claim's verdict under one reading: the worst of its configurations'."""
    return _worst(x["verdict"] for x in c.values())


def _reproduced(v: str) -> bool:
    return v in ("reproduced", "reproduced within tolerance")


def combine(oat: dict, factorial_docs: list[dict]) -> list[dict]:
    """The design's readings in order (one-at-a-time, then factorial), each tagged."""
    out = [{**r, "design": "one-at-a-time"} for r in oat["readings"]]
    for d in factorial_docs:
        out += [{**r, "design": "factorial"} for r in d["readings"]]
    return out


def summarize(readings: list[dict], registry: dict) -> dict:
    """Per claim: under how many readings it holds, the knobs it is sensitive to (one at a
    time), and for a deviation the readings that reproduce it or the closest value; and
    whether one reading reproduces every quantitative claim."""
    today = next(r for r in readings if r["name"] == "today")
    sens = sensitivity(readings)
    cids = [c for c in registry if c in today["claims"]]  # the registry's order
    quantitative = [c for c in cids if registry[c]["kind"] in QUANTITATIVE]
    claims = {}
    for cid in cids:
        verdicts = [(r, claim_verdict(r["claims"][cid])) for r in readings]
        rec = {
            "today": claim_verdict(today["claims"][cid]),
            "reproduced": sum(_reproduced(v) for _, v in verdicts),
            "of": len(verdicts),
            "sensitive_to": sens[cid],
        }
        if not _reproduced(rec["today"]):
            by = [r["name"] for r, v in verdicts if _reproduced(v)]
            rec["reproduced_by"] = by
            if not by and len({_values_key(r["claims"][cid]) for r in readings}) == 1:
                rec["closest"] = _closest("every reading alike", today["claims"][cid])
            elif not by:
                best = min(
                    readings,
                    key=lambda r: (
                        sum(
                            x["distance"] if x["distance"] is not None else math.inf
                            for x in r["claims"][cid].values()
                        ),
                        r["name"],
                    ),
                )
                rec["closest"] = _closest(best["name"], best["claims"][cid])
        claims[cid] = rec

    def score(r):
        return sum(_reproduced(claim_verdict(r["claims"][c])) for c in quantitative)

    def moved(r):
        return sum(r["knobs"][k] != today["knobs"][k] for k in KNOBS)

    # most claims reproduced; of those, the fewest knobs moved from today's
    ranked = sorted(readings, key=lambda r: (-score(r), moved(r), r["name"]))
    best = ranked[0]
    return {
        "readings": len(readings),
        "one_at_a_time": sum(r["design"] == "one-at-a-time" for r in readings),
        "factorial": sum(r["design"] == "factorial" for r in readings),
        "claims": claims,
        "quantitative": quantitative,
        "all_quantitative": {
            "any_reading": score(best) == len(quantitative),
            "closest": best["name"],
            "reproduced": score(best),
            "of": len(quantitative),
            "missing": [
                c for c in quantitative if not _reproduced(claim_verdict(best["claims"][c]))
            ],
        },
    }


def _closest(reading: str, c: dict) -> dict:
    """The summary's closest reading of a deviation and its values against the published."""
    return {
        "reading": reading,
        "values": {
            n: {"measured": x["gridfree"], "published": x["published_gridfree"]}
            for n, x in c.items()
        },
    }


def _values_key(c: dict) -> str:
    """A claim's grid-free values under one reading, as a comparable text."""
    return json.dumps({n: x["gridfree"] for n, x in c.items()}, sort_keys=True, default=_json)


def matrix_rows(readings: list[dict], registry: dict) -> list[dict]:
    """One row per reading, claim and configuration (:data:`MATRIX_COLUMNS`), claims in
    the registry's order."""
    rows = []
    for r in readings:
        for cid in (c for c in registry if c in r["claims"]):
            for name, x in r["claims"][cid].items():
                rows.append(
                    {
                        "reading": r["name"],
                        "design": r["design"],
                        **{k: _label(r["knobs"][k]) for k in KNOBS},
                        "claim": cid,
                        "configuration": name,
                        "measured": _cell(x["measured"]),
                        "gridfree": _cell(x["gridfree"]),
                        "published_gridfree": _cell(x["published_gridfree"]),
                        "verdict": x["verdict"],
                    }
                )
    return rows


def resolution(readings: list[dict], registry: dict) -> dict:
    """Each quantitative claim's grid-free value against the grid (the grid's readings
    one at a time, today's included): claim -> configuration -> {n: value}."""
    today = next(r for r in readings if r["name"] == "today")
    by_n = {int(today["knobs"]["grid"]): today}
    for r in readings:
        if r["design"] != "one-at-a-time":
            continue
        moved = [k for k in KNOBS if r["knobs"][k] != today["knobs"][k]]
        if moved == ["grid"]:
            by_n[int(r["knobs"]["grid"])] = r
    out = {}
    for cid in registry:
        c = today["claims"].get(cid)
        if c is None or registry[cid]["kind"] not in QUANTITATIVE:
            continue
        out[cid] = {
            name: {
                "values": {str(n): by_n[n]["claims"][cid][name]["gridfree"] for n in sorted(by_n)},
                "published": x["published_gridfree"],
                "units": GRIDFREE_UNITS[registry[cid]["kind"]],
            }
            for name, x in c.items()
        }
    return out


def _fmt(v) -> str:
    if v is None:
        return "none"
    if isinstance(v, (list, tuple)):
        return "–".join(_fmt(x) for x in v) if len(v) == 2 else "/".join(_fmt(x) for x in v)
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def report_md(summary: dict, res: dict, section: dict, registry: dict, knobs_moving) -> str:
    """The report section: per claim "reproduced under N of M readings", its knobs, and a
    computed finding for every deviation; the resolution table."""
    s = summary
    aq = s["all_quantitative"]
    L = [
        "# How robust is each claim? The readings study",
        "",
        f"{s['readings']} readings of the methods: {s['one_at_a_time']} one at a time around "
        "today's reading (the study's, which stays the default) and "
        + (
            f"{s['factorial']} more in the full factorial of the knobs that moved a claim one "
            f"at a time ({', '.join(knobs_moving) or 'none'}"
            + (
                f"; {', '.join(section['factorial_exclude'])} varied one at a time only"
                if section["factorial_exclude"]
                else ""
            )
            if section["chunks"] > 0
            else "no factorial (config readings.chunks = 0; the knobs that moved a claim one "
            f"at a time: {', '.join(knobs_moving) or 'none'}"
        )
        + "). Tolerances are today's (rounding + noise variants); claims counted in grid "
        "cells are compared as areas (deg x k~).",
        "",
        "Knobs and values (today's in bold):",
        "",
    ]
    for k in KNOBS:
        vals = [
            f"**{_label(v)}**" if v == section["today"][k] else _label(v)
            for v in knob_values(section, k)
        ]
        L.append(f"- `{k}`: {', '.join(vals)}")
    L += [
        "",
        "| claim | today | reproduced under | sensitive to | finding |",
        "|---|---|---|---|---|",
    ]
    for cid, c in s["claims"].items():
        if _reproduced(c["today"]):
            f = ""
        elif c.get("reproduced_by"):
            by = c["reproduced_by"]
            shown = "; ".join(by[:3]) + (f"; and {len(by) - 3} more" if len(by) > 3 else "")
            f = f"reproduced under {len(by)} reading(s): {shown}"
        else:
            cl = c["closest"]
            vals = "; ".join(
                f"{n} {_fmt(v['measured'])} (published {_fmt(v['published'])})"
                for n, v in cl["values"].items()
            )
            if cl["reading"] == "every reading alike":
                f = f"no reading reproduces it: every reading gives {vals}"
            else:
                f = f"no reading reproduces it; closest: {cl['reading']}: {vals}"
        L.append(
            f"| {cid} | {c['today']} | {c['reproduced']} of {c['of']} | "
            f"{', '.join(c['sensitive_to']) or 'nothing'} | {f} |"
        )
    L += [
        "",
        (
            f"One reading reproduces all {aq['of']} quantitative claims: {aq['closest']}."
            if aq["any_reading"]
            else f"No single reading reproduces all {aq['of']} quantitative claims. The "
            f"closest, {aq['closest']}, reproduces {aq['reproduced']} of them "
            f"(not: {', '.join(aq['missing'])})."
        ),
        "",
        "## Resolution",
        "",
        "Each quantitative claim at today's reading on finer grids (grid-free units):",
        "",
    ]
    ns = sorted({n for c in res.values() for x in c.values() for n in x["values"]}, key=int)
    L.append(
        "| claim | configuration | units | " + " | ".join(f"{n}²" for n in ns) + " | published |"
    )
    L.append("|---|---|---|" + "---|" * (len(ns) + 1))
    for cid, c in res.items():
        for name, x in c.items():
            vals = " | ".join(_fmt(x["values"].get(n)) for n in ns)
            L.append(f"| {cid} | {name} | {x['units']} | {vals} | {_fmt(x['published'])} |")
    L.append("")
    return "\n".join(L)


def write_matrix(oat_path, factorial_paths, registry, section, out_csv, out_summary, out_md):
    """matrix.csv, summary.json and the report section from the readings' JSON files."""
    import csv

    oat = json.loads(Path(oat_path).read_text())
    fac = [json.loads(Path(p).read_text()) for p in factorial_paths]
    readings = combine(oat, fac)
    summary = summarize(readings, registry)
    summary["moving_knobs"] = oat.get("moving_knobs", moving_knobs(oat))
    summary["resolution"] = resolution(readings, registry)
    Path(out_csv).parent.mkdir(parents=True, exist_ok=True)
    with open(out_csv, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=MATRIX_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(matrix_rows(readings, registry))
    Path(out_summary).write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    Path(out_md).write_text(
        report_md(summary, summary["resolution"], section, registry, summary["moving_knobs"])
    )
    return summary


# ------------------------------------------------------------------------ the jobs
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

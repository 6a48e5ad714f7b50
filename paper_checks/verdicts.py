"""The verdicts: each claim measured, judged against its published value, and a finding for
each deviation (one path from a reading to a verdict, for the report and the readings)."""

from __future__ import annotations

import math

import numpy as np

from .claims import QUANTITATIVE, difference, measure, spans, unswept
from .values import fmt, fmt_measured, fmt_printed

VERDICT_ORDER = ["reproduced", "reproduced within tolerance", "not reproduced", "not evaluated"]


def evaluate(registry: dict, provider, reading_docs: list[dict]):
    """Measure every claim from ``provider`` (e.g. a :class:`ResultsProvider`) and give each
    a verdict. ``reading_docs``: the files of the readings of ``readings.noise`` (each
    quantitative claim's tolerance: its rounding + the largest change they make) and
    ``readings.explain`` (tried by a finding), ``{group, readings: [reading]}`` as
    ``paper_checks.readings.run_group_reading`` writes them. Returns the checks dict."""
    noise = [r for d in reading_docs if d["group"] == "noise" for r in d["readings"]]
    readings = [r for d in reading_docs if d["group"] == "explain" for r in d["readings"]]
    checks = {}
    for cid, e in registry.items():
        m = measure(provider, cid, e)
        rec = {
            "claim": e["claim"],
            "where": e["where"],
            "kind": e["kind"],
            "published": e["published"],
            "measured": m["measured"],
            "units": e.get("units", ""),
            "rounding": e["rounding"],
            "reason": e["reason"],
            "details": m["details"],
        }
        if "not_evaluated" in m:
            rec.update(tolerance=None, verdict="not evaluated", why=m["not_evaluated"])
            checks[cid] = rec
            continue
        if e["kind"] in QUANTITATIVE:
            tol, verdicts, sens, bounds = {}, {}, {}, {}
            for name, pub in e["published"].items():
                meas = m["measured"][name]
                bound = bound_of(meas, m["details"].get(name, {}))
                if bound:
                    bounds[name] = bound
                s = 0.0
                for d in noise:
                    vm = d["claims"].get(cid, {}).get(name, {})
                    if vm.get("measured") is not None:
                        s = max(s, difference(vm["measured"], meas))
                sens[name] = s
                rounding = rounding_of(e, name)
                tol[name] = rounding + s
                verdicts[name] = verdict(meas, pub, rounding, tol[name])
                det = m["details"].get(name, {})
                why = censored(meas, pub, det, rounding, tol[name], rec["units"])
                if why:
                    verdicts[name] = "not evaluated"
                    rec.setdefault("censored", {})[name] = why
            if bounds:  # a value only bounded by the sweep (none: no key)
                rec["bounds"] = bounds
            rec["tolerance"] = tol
            rec["noise_sensitivity"] = sens
            rec["verdict_per_configuration"] = verdicts
            rec["verdict"] = max(verdicts.values(), key=VERDICT_ORDER.index)
            if rec.get("censored"):
                rec["why"] = "; ".join(f"{n}: {w}" for n, w in rec["censored"].items())
            rec["readings"] = {}
            for d in readings:
                got = d["claims"].get(cid, {})
                rec["readings"][d["name"]] = {
                    "knobs": d["knobs"],
                    "measured": {n: x["measured"] for n, x in got.items()},
                }
                if any("bound" in x for x in got.values()):
                    rec["readings"][d["name"]]["bounds"] = {
                        n: x["bound"] for n, x in got.items() if "bound" in x
                    }
            rec["noise_readings"] = [d["name"] for d in noise]
        else:
            rec["tolerance"] = None
            rec["verdict"] = "reproduced" if m["measured"] == e["published"] else "not reproduced"
        rec["finding"] = finding(rec)
        checks[cid] = rec
    return checks


#: the slowest whole speed a sweep can hold [m/s]: nothing runs at v0 = 0, so a lowest stable
#: speed of 1 m/s has no whole speed below it
SLOWEST_WHOLE_SPEED = 1.0


def bound_of(measured, det: dict) -> str | None:
    """What a measured speed is when the sweep bounds it on one side only: a highest stable
    speed at the sweep's top is "at least" that (the leg may run faster), a lowest at its
    bottom above :data:`SLOWEST_WHOLE_SPEED` "at most" that (it may run slower), the values
    :func:`_beyond_sweep` leaves possible. None for a value bounded on both sides, a range
    or none."""
    if measured is None or isinstance(measured, list):
        return None
    if det.get("top_of_sweep"):
        return "at least"
    if det.get("bottom_of_sweep") and measured > SLOWEST_WHOLE_SPEED:
        return "at most"
    return None


def _beyond_sweep(measured: float, published, tol: float, det: dict) -> list[float]:
    """The whole speeds [m/s] past a highest stable speed at the sweep's top (a lowest at its
    bottom) that could be the leg's: above the top without end, listed only as far as the
    published value and its tolerance (every speed further is as far from it), or below the
    bottom down to :data:`SLOWEST_WHOLE_SPEED`."""
    if det.get("top_of_sweep"):
        last = max(measured, math.floor(published + tol) if published is not None else measured)
        return unswept([], measured + 1, last + 1)
    if det.get("bottom_of_sweep"):
        return unswept([], SLOWEST_WHOLE_SPEED, measured - 1)
    return []


def censored(measured, published, det: dict, rounding: float, tol: float, units: str):
    """Why a speed value the sweep censors or leaves open cannot be judged, or None.

    A value is judged only if every value the sweep leaves possible gives the same verdict.
    A highest stable speed at the top of the sweep is only a lower bound (the leg may run
    faster: every whole speed above is possible), a lowest at its bottom an upper bound (down
    to 1 m/s). So it decides against a published value on the bound's near side, and no
    other: the paper's 92 m/s (C4) and 5 m/s (C5) are the highest and lowest speeds of
    stable running it found (§2.4), which a sweep that stops there cannot confirm. No stable
    speed at all cannot be told from a published speed outside the sweep. Whole speeds the
    sweep skips where an end may lie instead (the details' ``unswept_below`` /
    ``unswept_above``) leave the value open in the same way."""
    u = f" {units}" if units else ""
    below, above = det.get("unswept_below", []), det.get("unswept_above", [])
    # a range's value is a list; with none, its details name the speeds open below and above
    ranged = isinstance(published, list) or isinstance(measured, list) or (below and above)
    if measured is None and published is not None and not ranged and "speeds_swept" in det:
        a, b = det["speeds_swept"]
        if published < a - tol or published > b + tol:
            return (
                f"no stable speed at {a:g}–{b:g}{u}, and the published {published:g}{u} lies "
                "outside the sweep (censored)"
            )
    beyond = [] if ranged or measured is None else _beyond_sweep(measured, published, tol, det)
    if not below and not above and not beyond:
        return None
    if not ranged:
        values = [measured, *below, *above, *beyond]
        what = "highest stable speed" if above or det.get("top_of_sweep") else "lowest stable speed"
    elif measured is None:
        values = [None, *([x, y] for x in below for y in above if x <= y)]
        what = "range"
    else:
        values = [[x, y] for x in [measured[0], *below] for y in [measured[1], *above]]
        what = "range's ends"
    if len({verdict(v, published, rounding, tol) for v in values}) == 1:
        return None
    if beyond:
        top = bool(det.get("top_of_sweep"))
        edge, bound = ("top", "at least") if top else ("bottom", "at most")
        where = (
            ("lies beyond the sweep" if top else "lies below the sweep")
            if abs(published - measured) > tol
            else f"holds only if the leg is unstable {'above' if top else 'below'} it, "
            "which the sweep does not reach"
        )
        return (
            f"stable at the sweep's {edge}, {measured:g}{u}: the {what} is {bound} that, and "
            f"the published {published:g}{u} {where} (censored)"
        )

    def shown(v):
        return "none" if v is None else fmt_printed(v, units) + u

    swept = "none is stable as swept" if measured is None else f"{shown(measured)} as swept"
    return (
        f"not swept: {spans(sorted({*below, *above}), u)}, where the {what} may lie "
        f"({swept}); the published {shown(published)} is reproduced by some of them "
        "and not by others"
    )


def rounding_of(c, name) -> float:
    """The printed rounding of a claim (registry entry or check) for one configuration."""
    r = c["rounding"]
    return float(r[name] if isinstance(r, dict) else r)


def verdict(measured, published, rounding: float, tol: float) -> str:
    """A quantitative claim's verdict for one configuration: within the printed rounding,
    within the tolerance (rounding + the noise readings' sensitivity), or not."""
    d = difference(measured, published)
    if d <= rounding + 1e-9:
        return "reproduced"
    if d <= tol + 1e-9:
        return "reproduced within tolerance"
    return "not reproduced"


def _off_by(c, name) -> str:
    """How far the measured value of one configuration is from the published one."""
    d = difference(c["measured"][name], c["published"][name])
    det = c["details"].get(name, {}) if isinstance(c["details"], dict) else {}
    if c["measured"][name] is None or c["published"][name] is None or math.isinf(d):
        return f"measured {fmt(c['measured'][name])}, published {fmt(c['published'][name])}"
    if "grid_cells" in det:
        n = det["grid_cells"]
        return f"off by {d:g} of {n} cells ({d / n:.2%})"
    if "d_alpha" in det:
        cols = d / det["d_alpha"]
        return f"off by {d:.2f} deg ({cols:.0f} grid column{'s' if round(cols) != 1 else ''})"
    units = "" if c["units"] == "1" else c["units"]  # "1": dimensionless (k~)
    # a bound judged is one whose every possible value is off: by this much or more
    least = " at least" if c.get("bounds", {}).get(name) else ""
    return f"off by{least} {d:g} {units}".rstrip()


def _misses(measured, published, rounding: float) -> tuple[int, float]:
    """(published numbers not matched within ``rounding``, total |difference|) of one
    configuration's value; a missing value misses everything."""
    p = np.atleast_1d(np.asarray(published, dtype=float))
    if measured is None:
        return p.size, math.inf
    d = np.abs(np.atleast_1d(np.asarray(measured, dtype=float)) - p)
    if d.shape != p.shape:
        return p.size, math.inf
    return int(np.sum(~(d <= rounding + 1e-9))), float(np.nansum(d))


def finding(c) -> str | None:
    """One line, computed from the measurements and the readings, for a claim that is not
    reproduced: how far off it is, and which reading tried (if any) reproduces it."""
    if c["verdict"] != "not reproduced":
        return None
    if c["kind"] not in QUANTITATIVE:
        det = c["details"]
        failing = [k for k, v in det.items() if v is False]
        if "curves without a fixed point" in det:
            upto = ", ".join(f"{y:.4g}" for y in det["searched for one up to y [m]"].values())
            failing = [
                f"{k} (none at {det['curves without a fixed point']}; searched up to y = {upto} m)"
                if k == "all curves have a fixed point"
                else k
                for k in failing
            ]
        if det.get("n_counterexamples"):  # a comparison of configurations over speeds
            at = ", ".join(f"{x['v0']:g}" for x in det["counterexamples"])
            more = "" if det["n_counterexamples"] <= len(det["counterexamples"]) else ", ..."
            failing.append(
                f"{det['compared'][0]} against {', '.join(det['compared'][1:])} at "
                f"{det['n_counterexamples']} speed(s): v0 = {at}{more} m/s"
            )
        line = (
            "does not hold; false: " + "; ".join(failing) if failing else "does not hold as a whole"
        )
        explored = [v for k, v in c["details"].items() if k.startswith("exploration ")]
        if explored:
            n = sum(v is not None for v in explored)
            line += (
                f". In the explorations (never the verdict) {n} of "
                f"{len(explored)} curves have a fixed point"
            )
            for k, v in c["details"].items():
                if k.startswith("the claim under exploration "):
                    line += f"; {k[len('the claim under ') :]}: the claim {v}"
        return line
    parts = []
    for name, v in c["verdict_per_configuration"].items():
        if v != "not reproduced":
            continue
        pub, rounding = c["published"][name], rounding_of(c, name)
        tried = {
            r: difference((x["measured"] or {}).get(name), pub)
            for r, x in c.get("readings", {}).items()
        }
        # a reading's bound (a speed at its sweep's edge) leaves other values possible: it
        # may be the closest, never the reading that reproduces the claim
        bound = {r: x.get("bounds", {}).get(name) for r, x in c.get("readings", {}).items()}
        fixes = sorted(r for r, d in tried.items() if d <= rounding + 1e-9 and not bound[r])
        if fixes:
            why = "explained by reading " + ", ".join(f"`{r}`" for r in fixes)
        elif tried:
            # closest: the smallest largest difference; among equals, the reading matching
            # more of the published numbers within their rounding, then the smallest total
            # difference, then the name
            got_of = {r: (x["measured"] or {}).get(name) for r, x in c["readings"].items()}
            best = min(tried, key=lambda r: (tried[r], *_misses(got_of[r], pub, rounding), r))
            why = (
                f"no reading tried reproduces it (closest: `{best}`, "
                f"{fmt_measured(got_of[best], c['units'], bound[best])})"
            )
        else:
            why = "no other reading was tried"
        parts.append(f"{name}: {_off_by(c, name)}; {why}")
    return "; ".join(parts)

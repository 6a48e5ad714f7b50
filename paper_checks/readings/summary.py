"""The readings' results together: the claims x readings matrix, the per-claim summary
(reproduced under how many readings, the knobs each is sensitive to, the closest reading
of a deviation) and the resolution study."""

from __future__ import annotations

import math

from ..claims import QUANTITATIVE
from ..values import cell
from ..verdicts import VERDICT_ORDER
from .design import KNOBS, _key, _label, _values_key, sensitivity

#: matrix.csv columns (the knobs after ``design``)
MATRIX_COLUMNS = (
    ("reading", "design")
    + KNOBS
    + ("claim", "configuration", "measured", "bound", "gridfree", "published_gridfree")
    + ("verdict",)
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


def _worst(verdicts) -> str:
    return max(verdicts, key=VERDICT_ORDER.index)


def claim_verdict(c: dict) -> str:
    """A claim's verdict under one reading: the worst of its configurations'."""
    return _worst(x["verdict"] for x in c.values())


def _reproduced(v: str) -> bool:
    return v in ("reproduced", "reproduced within tolerance")


def combine(oat: dict, factorial_docs: list[dict], factorial: list[dict]) -> list[dict]:
    """The design's readings in order, each tagged: the one-at-a-time set's, then the
    factorial's in the order of ``factorial`` (``design.factorial``), whatever shares its
    documents came in (``readings.chunks`` is a job layout, not part of the results)."""
    out = [{**r, "design": "one-at-a-time"} for r in oat["readings"]]
    order = {_key(r): i for i, r in enumerate(factorial)}
    got = [r for d in factorial_docs for r in d["readings"]]
    keys = [_key(r["knobs"]) for r in got]
    if sorted(keys) != sorted(order):
        stray = [r["name"] for r, k in zip(got, keys, strict=True) if k not in order]
        twice = sorted({r["name"] for r, k in zip(got, keys, strict=True) if keys.count(k) > 1})
        raise ValueError(
            f"the factorial shares hold {len(got)} readings, the design {len(order)}"
            + (f"; not in the design: {', '.join(stray)}" if stray else "")
            + (f"; held twice: {', '.join(twice)}" if twice else "")
        )
    got.sort(key=lambda r: order[_key(r["knobs"])])
    return out + [{**r, "design": "factorial"} for r in got]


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
            judged = [r for r, v in verdicts if v != "not evaluated"]
            if not by and not judged:
                rec["not_evaluated"] = why_not_evaluated(today["claims"][cid])
            elif (
                not by
                and len(judged) == len(readings)
                and len({_values_key(r["claims"][cid]) for r in readings}) == 1
            ):
                rec["closest"] = _closest("every reading alike", today["claims"][cid])
            elif not by:
                best = min(
                    judged,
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
                c for c in quantitative if claim_verdict(best["claims"][c]) == "not reproduced"
            ],
            "not_evaluated": [
                c for c in quantitative if claim_verdict(best["claims"][c]) == "not evaluated"
            ],
        },
    }


def why_not_evaluated(c: dict) -> str:
    """Why a claim is not evaluated under one reading: the reason once if every
    configuration has the same, else each configuration's."""
    whys = {n: x["why"] for n, x in c.items() if "why" in x}
    if len(set(whys.values())) == 1 and len(whys) == len(c):
        return next(iter(whys.values()))
    return "; ".join(f"{n}: {w}" for n, w in whys.items())


def _closest(reading: str, c: dict) -> dict:
    """The summary's closest reading of a deviation and its values against the published."""
    return {
        "reading": reading,
        "values": {
            n: {"measured": x["gridfree"], "published": x["published_gridfree"]}
            | ({"bound": x["bound"]} if "bound" in x else {})
            for n, x in c.items()
        },
    }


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
                        "measured": cell(x["measured"]),
                        "bound": x.get("bound", ""),
                        "gridfree": cell(x["gridfree"]),
                        "published_gridfree": cell(x["published_gridfree"]),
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
        out[cid] = {}
        for name, x in c.items():
            at = {str(n): by_n[n]["claims"][cid][name] for n in sorted(by_n)}
            out[cid][name] = {
                "values": {n: y["gridfree"] for n, y in at.items()},
                "published": x["published_gridfree"],
                "units": GRIDFREE_UNITS[registry[cid]["kind"]],
            }
            bounds = {n: y["bound"] for n, y in at.items() if "bound" in y}
            if bounds:  # the grids on which the value is only a bound (none: no key)
                out[cid][name]["bounds"] = bounds
            unjudged = [n for n, y in at.items() if y["verdict"] == "not evaluated"]
            if unjudged:  # the grids on which the value is not judged (none: no key)
                out[cid][name]["not_judged"] = unjudged
    return out

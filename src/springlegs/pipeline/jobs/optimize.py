"""The spring search's tables and findings (rule optimize_tables): every trial, the Pareto
designs as configurations, the paper's legs evaluated by the same objectives, and the
report section computed from them."""

from __future__ import annotations

import json
import statistics
from pathlib import Path

import numpy as np

from ... import equations, metrics
from ...objectives import UNITS
from .. import optimize as opt


def spring_points_text(points) -> str:
    """Points as ``--spring-points`` takes them ("x,y x,y ..."; exact float repr)."""
    return " ".join(f"{float(x)!r},{float(y)!r}" for x, y in points)


def _interior_y(c: dict) -> dict:
    """A design's interior force values as table columns y1 .. yn."""
    return {f"y{i + 1}": p[1] for i, p in enumerate(c["spring"]["points"][1:-1])}


def _trial_row(r: dict, s: dict) -> dict:
    row = {k: ("" if r[k] is None else r[k]) for k in opt.TRIAL_COLUMNS}
    row |= {k: float(v) for k, v in r["params"].items()}
    row |= _interior_y(opt.design_of(r["params"], s)) | r["values"]
    return row | {"bounds": " ".join(r["bounds"])}


def bounds(row: dict) -> tuple[str, ...]:
    """The objectives whose value is a lower bound in a row of the tables (column
    ``bounds``: names separated by spaces; the sweep censors those values)."""
    return tuple(str(row.get("bounds") or "").split())


def gain_kind(o: str, design: dict, ref: dict) -> str:
    """What a design's gain in objective ``o`` over its reference leg is: "exact", "at
    least" (the design's value is a lower bound), "at most" (the reference's is) or "open"
    (both are)."""
    d, r = o in bounds(design), o in bounds(ref)
    return {(False, False): "exact", (True, False): "at least", (False, True): "at most"}.get(
        (d, r), "open"
    )


def gain_text(o: str, gain: float, design: dict, ref: dict) -> str:
    """A design's gain in objective ``o`` over its reference leg: "+5", "≥ +7", "≤ -3" or
    "open" (:func:`gain_kind`)."""
    kind = gain_kind(o, design, ref)
    sign = {"at least": "≥ ", "at most": "≤ "}.get(kind, "")
    return "open" if kind == "open" else f"{sign}{gain:+g}"


def references(config: dict, s: dict, beta0s, threads=None) -> list[dict]:
    """The study's own legs (its configurations: the paper's J, constant and linear
    springs), and the family's reference leg (the J leg; SLIP) at each knee angle of
    ``beta0s``, by the search's objectives: rows of name, role, model, beta0 and the
    objective values."""
    legs = [(name, "configuration", c) for name, c in config["configurations"].items()]
    ref = opt.REFERENCE_MODEL[s["family"]]
    if s["family"] == "knee":
        legs += [(f"{ref}-{b:g}", "same beta0", {"model": ref, "beta0": b}) for b in beta0s]
    else:
        legs += [(ref, "same beta0", {"model": ref})]
    out = []
    for name, role, c in legs:
        values, bounded = opt.evaluate(config, s, c, threads)
        out.append(
            {"name": name, "role": role, "model": c["model"], "beta0": c.get("beta0", "")}
            | values
            | {"bounds": " ".join(bounded)}
        )
    return out


def write_tables(config: dict, out: dict, threads=None) -> dict:
    """trials.csv, pareto.csv, references.csv and the findings (markdown) of the search;
    ``out`` maps those four to paths. A search with fewer complete trials than asked for
    (a worker still to run) is an error."""
    s = opt.settings(config)
    rows = opt.complete_trials(config, s)
    if len(rows) != s["trials"]:
        raise RuntimeError(
            f"the search {opt.study_name(config, s)} has {len(rows)} of {s['trials']} trials "
            "complete: run its workers (snakemake optimize) first"
        )
    objs = s["objectives"]
    trials = [_trial_row(r, s) for r in rows]
    metrics.write_csv(trials, out["trials"])
    front = opt.pareto_front(rows, objs)
    same = sorted({opt.design_of(r["params"], s).get("beta0") for r in front} - {None})
    refs = references(config, s, same, threads)
    metrics.write_csv(refs, out["references"])
    ref_at = {r["beta0"]: r for r in refs if r["role"] == "same beta0"}
    pareto = []
    for r in sorted(front, key=lambda r: [-r["values"][o] for o in objs] + [r["trial"]]):
        c = opt.design_of(r["params"], s)
        ref = ref_at[c.get("beta0", "")]
        pareto.append(
            {"trial": r["trial"], "model": c["model"], "beta0": c.get("beta0", "")}
            | r["values"]
            | {f"gain_{o}": r["values"][o] - ref[o] for o in objs}
            | {"bounds": " ".join(r["bounds"]), "reference_bounds": ref["bounds"]}
            | _interior_y(c)
            | {
                "spring_points": spring_points_text(c["spring"]["points"]),
                "configuration": json.dumps(c),
            }
        )
    metrics.write_csv(pareto, out["pareto"])
    Path(out["md"]).write_text(findings(config, s, trials, pareto, refs))
    return {"trials": trials, "pareto": pareto, "references": refs}


def _num(o: str, row: dict) -> str:
    """An objective's value in a row of the tables; "≥" where the sweep censors it (a
    highest speed at its top: the leg may be stable faster)."""
    return f"{'≥ ' if o in bounds(row) else ''}{row[o]:g}"


def _v(o: str, row: dict) -> str:
    """:func:`_num` with the objective's unit."""
    return f"{_num(o, row)} {UNITS[o]}"


#: the Pareto designs the findings' table lists (pareto.csv has every one)
TABLE_ROWS = 20

#: the coordinates of an objective, as the findings name them
_AT = {
    "speed_range": "speed range in the row k~ = {k_tilde:g}",
    "stable_cells": "stable cells at v0 = {v0:g} m/s",
}


def findings(config: dict, s: dict, trials, pareto, refs) -> str:
    """The report's search section (markdown), every statement computed from the tables."""
    objs = s["objectives"]
    xs = s["interior_x"]
    knee = s["family"] == "knee"
    sw = s["speeds"]
    own = bool(config["optimize"].get("speeds"))
    ref = opt.REFERENCE_MODEL[s["family"]]
    at = [_AT[o].format(**s) for o in objs if o in _AT]
    lines = [
        "## The spring search",
        "",
        f"Study `{opt.study_name(config, s)}`: {len(trials)} trials of the {s['family']} "
        f"family ({opt.FAMILIES[s['family']]} with a pchip spring through (0, 0), points at "
        f"x = {', '.join(f'{x:g}' for x in xs)} and (1, 1)"
        + (f", beta0 {s['beta0']['low']:g}–{s['beta0']['high']:g} deg" if knee else "")
        + f"), seed {s['seed']}, "
        + (
            f"{s['workers']} workers in rounds of {s['round_size']} trials"
            if s["workers"] > 1
            else "one worker"
        )
        + ". Objectives, each maximised: "
        + ", ".join(objs)
        + (f" ({', '.join(at)})" if at else "")
        + ", on the study's grid and "
        + ("the search's own speeds" if own else "speeds")
        + f" ({min(sw):g}–{max(sw):g} m/s{', config key optimize.speeds' if own else ''}). "
        "`results/optimize/trials.csv`, `pareto.csv`, `references.csv`, "
        "`results/figures/optimize.pdf`.",
        "",
        f"**The Pareto front** holds {len(pareto)} design(s):",
        "",
        "| trial | "
        + ("beta0 [deg] | " if knee else "")
        + " | ".join(f"{o} [{UNITS[o]}]" for o in objs)
        + " | "
        + " | ".join(f"gain {o} over {ref}" + (" at its beta0" if knee else "") for o in objs)
        + " |",
        "|" + "---|" * (1 + knee + 2 * len(objs)),
    ]
    ref_at = {r["beta0"]: r for r in refs if r["role"] == "same beta0"}
    for p in pareto[:TABLE_ROWS]:
        r = ref_at[p["beta0"]]
        lines.append(
            f"| {p['trial']} | "
            + (f"{p['beta0']:g} | " if knee else "")
            + " | ".join(_num(o, p) for o in objs)
            + " | "
            + " | ".join(gain_text(o, p["gain_" + o], p, r) for o in objs)
            + " |"
        )
    if len(pareto) > TABLE_ROWS:
        lines += ["", f"(The first {TABLE_ROWS}: all {len(pareto)} are in `pareto.csv`.)"]
    if any(bounds(p) for p in pareto):
        n_top = sum("highest_speed" in bounds(p) for p in pareto)
        by_value = opt.pareto_front([{"values": p, "bounds": ()} for p in pareto], objs)
        lines += [
            "",
            "A value marked ≥ is a lower bound: the sweep censors it (a highest speed at its top, "
            f"{max(sw):g} m/s; a speed range whose row is stable at its top or bottom), and the "
            "design may do better (widen config key optimize.speeds to see how much). No "
            "design surely dominates such a value, so the front holds every design that none "
            "surely dominates; a gain is ≥ (≤) when the design's (the reference's) value is a "
            "bound, and open when both are."
            + (
                f" {n_top} of the {len(pareto)} designs are stable at the sweep's top."
                if n_top
                else ""
            )
            + (
                f" Read as values (each bound as the value the sweep saw), the front would be "
                f"{len(by_value)} design(s): trial(s) "
                + ", ".join(str(p["values"]["trial"]) for p in by_value)
                + "."
                if len(by_value) < len(pareto)
                else ""
            ),
        ]
    lines += [
        "",
        "**The study's configurations against the front** (in the paper's study, its legs; "
        "evaluated by the same objectives):",
        "",
    ]
    for r in refs:
        if r["role"] != "configuration":
            continue
        beat = [t for t in trials if opt.dominates(t, r, objs, bounds(r))]
        vals = ", ".join(_v(o, r) for o in objs)
        if beat:
            best = max(beat, key=lambda t: sum(t[o] - r[o] for o in objs))
            lines.append(
                f"- {r['name']} ({vals}) is dominated by {len(beat)} of {len(trials)} trials, "
                f"e.g. trial {best['trial']} (" + ", ".join(_v(o, best) for o in objs) + ")."
            )
            continue
        line = f"- {r['name']} ({vals}) is on the front: no trial surely dominates it"
        by_value = sum(opt.dominates(t, r, objs) for t in trials)
        if by_value:
            b = bounds(r)
            line += (
                f"; {by_value} trial(s) would by the values, but its "
                + " and ".join(b)
                + (" are lower bounds" if len(b) > 1 else " is a lower bound")
            )
        lines.append(line + ".")
    lines += [
        "",
        f"**Gain over the {ref} leg" + (" at the same beta0" if knee else "") + "**, over the "
        "Pareto designs:",
        "",
    ]
    for o in objs:
        kind = [gain_kind(o, p, ref_at[p["beta0"]]) for p in pareto]
        g = [p["gain_" + o] for p, k in zip(pareto, kind, strict=True) if k == "exact"]
        sure = sum(  # a gain above 0, exact or at least that
            p["gain_" + o] > 0 and k in ("exact", "at least")
            for p, k in zip(pareto, kind, strict=True)
        )
        text = (
            f"- {o}: median {statistics.median(g):+g} {UNITS[o]}, best {max(g):+g}, "
            f"worst {min(g):+g}"
            if g
            else f"- {o}:"
        )
        text += f" ({len(g)} exact); " if g and len(g) < len(pareto) else ("; " if g else " ")
        text += f"{sure} of {len(pareto)} surely gain"
        n = {k: kind.count(k) for k in ("at least", "at most", "open")}
        more = [
            f"{n['at least']} at least (the design's value a bound)" if n["at least"] else "",
            f"{n['at most']} at most (the {ref} leg's a bound)" if n["at most"] else "",
            f"{n['open']} open (both bounds)" if n["open"] else "",
        ]
        more = [m for m in more if m]
        lines.append(text + (f"; {', '.join(more)}" if more else "") + ".")
    lines += ["", "**What the best designs have in common:**", ""]
    lines.append(_in_common("the Pareto designs", pareto, s))
    for o in objs:
        best, share = best_trials(trials, o)
        tied = f" (the best {share} and every trial tied with them)" if len(best) > share else ""
        lines.append(_in_common(f"the {len(best)} best trials by {o}{tied}", best, s))
    lines.append(
        "- (A linear spring has y = x; Table 1's J curve has y = "
        + ", ".join(f"{equations.j_curve(x):.3g}" for x in xs)
        + f" at x = {', '.join(f'{x:g}' for x in xs)}.)"
    )
    return "\n".join(lines) + "\n"


def best_trials(trials, o: str) -> tuple[list, int]:
    """The best tenth of ``trials`` by objective ``o`` (at least three), and every trial
    tied with the last of them (so the same value is never in and out; at the sweep's
    top, where the values are bounds, the order among them is unknown): the rows, in
    order (ties by trial number), and the tenth's size."""
    share = max(3, len(trials) // 10)
    ranked = sorted(trials, key=lambda t: (-t[o], t["trial"]))
    last = ranked[min(share, len(ranked)) - 1][o]
    return [t for t in ranked if t[o] >= last], share


def _in_common(what: str, rows, s: dict) -> str:
    """One finding line: the knee angles of ``rows`` (trials.csv or pareto.csv rows), the
    median force at each interior x, and how many are soft then stiff (every interior
    point on or below the linear spring, as the J curve is)."""
    xs = s["interior_x"]
    ys = np.array([[r[f"y{i + 1}"] for i in range(len(xs))] for r in rows], dtype=float)
    text = f"- {what}: "
    if s["family"] == "knee":
        b = [r["beta0"] for r in rows]
        text += f"beta0 {min(b):g}–{max(b):g} deg (median {statistics.median(b):g}); "
    med = np.median(ys, axis=0)
    soft = int(np.all(ys <= np.array(xs), axis=1).sum())
    return (
        text
        + "median y "
        + ", ".join(f"{m:.3g}" for m in med)
        + f"; {soft} of {len(rows)} on or below the linear spring at every x (soft then stiff, "
        "as the J curve)."
    )

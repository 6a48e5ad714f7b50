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
    return row | _interior_y(opt.design_of(r["params"], s)) | r["values"]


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
        values = opt.evaluate(config, s, c, threads)
        out.append(
            {"name": name, "role": role, "model": c["model"], "beta0": c.get("beta0", "")} | values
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
            | _interior_y(c)
            | {
                "spring_points": spring_points_text(c["spring"]["points"]),
                "configuration": json.dumps(c),
            }
        )
    metrics.write_csv(pareto, out["pareto"])
    Path(out["md"]).write_text(findings(config, s, trials, pareto, refs))
    return {"trials": trials, "pareto": pareto, "references": refs}


def _num(o: str, v, top: float) -> str:
    """An objective's value; a highest speed at the sweep's top is censored ("≥ top": the
    leg may be stable faster)."""
    return f"{'≥ ' if o == 'highest_speed' and v >= top else ''}{v:g}"


def _v(o: str, v, top: float) -> str:
    """:func:`_num` with the objective's unit."""
    return f"{_num(o, v, top)} {UNITS[o]}"


def findings(config: dict, s: dict, trials, pareto, refs) -> str:
    """The report's search section (markdown), every statement computed from the tables."""
    objs = s["objectives"]
    xs = s["interior_x"]
    top = max(opt.speeds(config))
    lines = [
        "## The spring search",
        "",
        f"Study `{opt.study_name(config, s)}`: {len(trials)} trials of the {s['family']} "
        f"family ({opt.FAMILIES[s['family']]} with a pchip spring through (0, 0), points at "
        f"x = {', '.join(f'{x:g}' for x in xs)} and (1, 1)"
        + (
            f", beta0 {s['beta0']['low']:g}–{s['beta0']['high']:g} deg"
            if s["family"] == "knee"
            else ""
        )
        + f"), seed {s['seed']}, {s['workers']} worker(s). Objectives, each maximised: "
        + ", ".join(objs)
        + f" (speed range in the row k~ = {s['k_tilde']:g}, stable cells at v0 = "
        f"{s['v0']:g} m/s), on the study's grid and speeds. `results/optimize/trials.csv`, "
        "`pareto.csv`, `references.csv`, `results/figures/optimize.pdf`.",
        "",
        f"**The Pareto front** holds {len(pareto)} design(s):",
        "",
        "| trial | beta0 [deg] | "
        + " | ".join(f"{o} [{UNITS[o]}]" for o in objs)
        + " | "
        + " | ".join(f"gain {o} over the reference at its beta0" for o in objs)
        + " |",
        "|" + "---|" * (2 + 2 * len(objs)),
    ]
    for p in pareto:
        lines.append(
            f"| {p['trial']} | {p['beta0'] if p['beta0'] == '' else format(p['beta0'], 'g')} | "
            + " | ".join(_num(o, p[o], top) for o in objs)
            + " | "
            + " | ".join(f"{p['gain_' + o]:+g}" for o in objs)
            + " |"
        )
    if "highest_speed" in objs and any(p["highest_speed"] >= top for p in pareto):
        lines += [
            "",
            f"A highest speed of ≥ {top:g} m/s is the sweep's top: the design may run stable "
            "faster (widen config key speeds to see how much).",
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
        beat = [t for t in trials if opt.dominates(t, r, objs)]
        vals = ", ".join(_v(o, r[o], top) for o in objs)
        if beat:
            best = max(beat, key=lambda t: sum(t[o] - r[o] for o in objs))
            lines.append(
                f"- {r['name']} ({vals}) is dominated by {len(beat)} of {len(trials)} trials, "
                f"e.g. trial {best['trial']} ("
                + ", ".join(_v(o, best[o], top) for o in objs)
                + ")."
            )
        else:
            lines.append(f"- {r['name']} ({vals}) is on the front: no trial dominates it.")
    ref = opt.REFERENCE_MODEL[s["family"]]
    lines += ["", f"**Gain over the {ref} leg at the same beta0**, over the Pareto designs:", ""]
    for o in objs:
        g = [p["gain_" + o] for p in pareto]
        lines.append(
            f"- {o}: median {statistics.median(g):+g} {UNITS[o]}, best {max(g):+g}, "
            f"worst {min(g):+g}; {sum(v > 0 for v in g)} of {len(g)} gain."
        )
    lines += ["", "**What the best designs have in common:**", ""]
    lines.append(_in_common("the Pareto designs", pareto, s))
    share = max(3, len(trials) // 10)  # the best tenth by each objective, at least three
    for o in objs:
        best = sorted(trials, key=lambda t: (-t[o], t["trial"]))[:share]
        lines.append(_in_common(f"the {len(best)} best trials by {o}", best, s))
    lines.append(
        "- (A linear spring has y = x; Table 1's J curve has y = "
        + ", ".join(f"{equations.j_curve(x):.3g}" for x in xs)
        + f" at x = {', '.join(f'{x:g}' for x in xs)}.)"
    )
    return "\n".join(lines) + "\n"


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

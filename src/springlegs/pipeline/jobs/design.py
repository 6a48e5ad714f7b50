"""The design map: each knee spring's metrics against the knee angle beta0.

From the metrics CSVs of the map's sweeps (one per knee spring and beta0) only: per point
the highest and lowest stable speed [m/s], the stable speed range at one k_tilde row,
and at one speed the stable cells, alpha1/alpha2 [deg] and the minimum k_tilde.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ... import metrics

#: the design table's columns, in order
COLUMNS = (
    "leg",
    "beta0",
    "configuration",
    "v_lowest",
    "v_highest",
    "v_swept_min",
    "v_swept_max",
    "k_tilde",
    "range_low",
    "range_high",
    "v0",
    "stable_cells",
    "alpha1_deg",
    "alpha2_deg",
    "k_min",
)


def _nan_none(v):
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else v


def design_row(point: dict, per_speed: str, per_k: str, k_tilde: float, v0: float) -> dict:
    """One row of the design table from a point's metrics CSVs (``metrics.per_speed`` and
    ``metrics.per_k_tilde``); NaN where there is no stable cell."""
    rows = metrics.read_csv(per_speed)
    stable = [r["v0"] for r in rows if r["stable_cells"] > 0]
    at = [r for r in rows if r["v0"] == float(v0)]
    if not at:
        raise ValueError(f"{per_speed}: no sweep at v0 = {v0:g} m/s (config key design.v0)")
    ks = metrics.read_csv(per_k)
    try:
        kr = ks[metrics.grid_row([r["k_tilde"] for r in ks], k_tilde)]
    except ValueError as ex:
        raise ValueError(f"{per_k}: {ex} (config key design.k_tilde)") from None
    r = at[0]
    return {
        "leg": point["leg"],
        "beta0": point["beta0"],
        "configuration": point["name"],
        "v_lowest": min(stable) if stable else math.nan,
        "v_highest": max(stable) if stable else math.nan,
        "v_swept_min": min(r["v0"] for r in rows),
        "v_swept_max": max(r["v0"] for r in rows),
        "k_tilde": kr["k_tilde"],
        "range_low": kr["v_low"],
        "range_high": kr["v_high"],
        "v0": float(v0),
        "stable_cells": r["stable_cells"],
        "alpha1_deg": r["alpha1_deg"],
        "alpha2_deg": r["alpha2_deg"],
        "k_min": r["k_min"],
    }


def design_table(points, per_speed, per_k, k_tilde, v0, out_csv) -> list[dict]:
    """The design table (``points``: :func:`pipeline.config.design_points` order, with the
    metrics CSVs of each) written to ``out_csv``; returns its rows."""
    rows = [
        design_row(p, s, k, k_tilde, v0) for p, s, k in zip(points, per_speed, per_k, strict=True)
    ]
    Path(out_csv).parent.mkdir(parents=True, exist_ok=True)
    metrics.write_csv([{c: r[c] for c in COLUMNS} for r in rows], out_csv)
    return rows


def _by_leg(rows):
    out = {}
    for r in rows:
        out.setdefault(r["leg"], []).append(r)
    return {k: sorted(v, key=lambda r: r["beta0"]) for k, v in out.items()}


def _monotone(rows, key, lo, hi, top=None):
    """Consecutive knee angles in [lo, hi], compared by ``key`` (NaN: lowest): how many
    steps to a larger beta0 lose, keep and gain, how many are open, and the first that does
    not lose (its two rows). ``top``: the row key of a bound the value is censored at
    (``v_swept_max`` for the highest stable speed, "≥ top"): a step with both values there
    is open, since either leg may be the faster; one with a single value there is decided
    (≥ top against less)."""
    sel = [r for r in rows if lo <= r["beta0"] <= hi]
    lose = keep = open_ = 0
    first = None
    for a, b in zip(sel[:-1], sel[1:], strict=True):
        va, vb = (np.nan_to_num(float(x), nan=-math.inf) for x in (a[key], b[key]))
        if top is not None and va == a[top] and vb == b[top]:
            open_ += 1
        elif va > vb:
            lose += 1
        else:
            keep += va == vb
            if first is None:
                first = (a, b)
    n = max(0, len(sel) - 1)
    return lose, keep, n - lose - keep - open_, open_, first


def _fmt(v) -> str:
    v = _nan_none(v)
    return "none" if v is None else f"{v:g}"


#: the design table's speeds [m/s] that end a range below (the rest end it above)
LOWER_ENDS = ("v_lowest", "range_low")


def edge_bound(row: dict, key: str) -> str | None:
    """``metrics.swept_bound`` of the speed ``key`` of a design row: "≤" for a lower end
    (``LOWER_ENDS``) at the sweep's bottom, "≥" for an upper end (``v_highest``,
    ``range_high``) at its top. A highest speed at the bottom (stable there alone) or a
    lowest at the top is a value: the sweep sees past it."""
    return metrics.swept_bound(row[key], row["v_swept_min"], row["v_swept_max"], key in LOWER_ENDS)


def _speed(row: dict, key: str) -> str:
    """A speed of the design table [m/s], "≤ 1" or "≥ 92" where ``edge_bound`` says so."""
    sign = {"at most": "≤ ", "at least": "≥ ", None: ""}[edge_bound(row, key)]
    return f"{sign}{_fmt(row[key])}"


def _swept(rows) -> str:
    return f"{rows[0]['v_swept_min']:g}–{rows[0]['v_swept_max']:g} m/s"


def _coarse(speeds) -> str | None:
    """The swept speeds [m/s] as a phrase when they skip a whole speed between their ends
    (a speed then moves by a step, or not at all), else None."""
    v = sorted(float(x) for x in speeds)
    if {float(x) for x in range(math.ceil(v[0]), math.floor(v[-1]) + 1)} <= set(v):
        return None
    steps = {round(b - a, 9) for a, b in zip(v[:-1], v[1:], strict=True)}
    if len(steps) == 1:
        return f"{v[0]:g}–{v[-1]:g} m/s in steps of {steps.pop():g}"
    return f"{len(v)} speeds from {v[0]:g} to {v[-1]:g} m/s"


def design_section(rows, paper_beta0s, v0: float, k_tilde: float, speeds) -> str:
    """The report's design section (markdown): what the map shows, computed from ``rows``;
    what it says about Q6 between the paper's knee angles ``paper_beta0s`` [deg], where
    the study has two (a study with no claims has none). ``speeds``: the swept speeds
    [m/s]."""
    paper = sorted(paper_beta0s)
    sampled = (
        " The paper sampled beta0 = " + ", ".join(f"{b:g}" for b in paper) + " deg."
        if paper
        else ""
    )
    lines = [
        "## Design map over beta0",
        "",
        f"Each knee spring swept at beta0 = {rows[0]['beta0']:g}–{rows[-1]['beta0']:g} deg "
        "on the study's speeds and grid (`results/design/design.csv`, "
        f"`results/figures/design.pdf`).{sampled}",
        "",
        f"Table: per spring, the knee angle of the highest stable speed and, where another, "
        f"the one of the most stable cells at {v0:g} m/s. A speed at the bottom or the top "
        f"of the swept speeds ({_swept(rows)}) is censored, marked ≤ or ≥: the leg may run "
        "slower or faster than the sweep could show.",
        "",
        "| spring | beta0 [deg] | lowest stable speed [m/s] | highest stable speed [m/s] | "
        f"stable cells at {v0:g} m/s | speed range at k~ = {k_tilde:g} [m/s] |",
        "|---|---|---|---|---|---|",
    ]

    for leg, rs in _by_leg(rows).items():
        best = max(rs, key=lambda r: np.nan_to_num(r["v_highest"], nan=-1))
        most = max(rs, key=lambda r: r["stable_cells"])
        for r in (best, most) if best is not most else (best,):
            rng = (
                "none"
                if _nan_none(r["range_low"]) is None
                else f"{_speed(r, 'range_low')} to {_speed(r, 'range_high')}"
            )
            lines.append(
                f"| {leg} | {r['beta0']:g} | {_speed(r, 'v_lowest')} | {_speed(r, 'v_highest')} "
                f"| {r['stable_cells']} | {rng} |"
            )
    if len(paper) < 2:
        return "\n".join(lines) + "\n"
    lo, hi = paper[0], paper[-1]
    lines += [
        "",
        f"Q6 (a smaller beta0 gives a larger stable region) between {lo:g} and {hi:g} deg:",
    ]
    for leg, rs in _by_leg(rows).items():
        inside = [r["beta0"] for r in rs if lo <= r["beta0"] <= hi]
        if len(inside) < 2:
            at = f" ({', '.join(f'{b:g}' for b in inside)} deg)" if inside else ""
            lines.append(
                f"- {leg}: {len(inside)} of the map's knee angles "
                f"{'lies' if len(inside) == 1 else 'lie'} in this interval{at}: "
                "no step of beta0 to compare."
            )
            continue
        for key, what, top in (
            ("stable_cells", f"stable cells at {v0:g} m/s", None),
            ("v_highest", "highest stable speed", "v_swept_max"),
        ):
            lose, keep, gain, open_, first = _monotone(rs, key, lo, hi, top)
            text = (
                f"- {leg}, {what}: of {lose + keep + gain + open_} steps of beta0, "
                f"{lose} lose, {keep} keep, {gain} gain"
            )
            if open_:
                text += (
                    f", {open_} open (both knee angles stable at the sweep's top, "
                    f"{rs[0][top]:g} m/s: either may run faster)"
                )
            if first is not None:
                a, b = (_speed(r, key) if top else _fmt(r[key]) for r in first)
                text += (
                    f" (the first that does not lose: {first[0]['beta0']:g} to "
                    f"{first[1]['beta0']:g} deg, {a} to {b})"
                )
            lines.append(text + ".")
    coarse = _coarse(speeds)
    if coarse:
        lines.append(
            f"- Speeds: swept at {coarse}, not at every whole speed between: a highest "
            "stable speed that keeps may move within a step, and one that moves by less than "
            "a step does not show."
        )
    for key, where, what in (
        ("v_highest", "v_swept_max", "highest stable speed is the top"),
        ("v_lowest", "v_swept_min", "lowest stable speed is the bottom"),
    ):
        censored = [r for r in rows if r[key] == r[where]]
        if censored:
            lines.append(
                f"- Censored: the {what} of the swept speeds ({censored[0][where]:g} m/s) for "
                + ", ".join(f"{r['leg']} at {r['beta0']:g} deg" for r in censored)
                + "; there the map is flat because the sweep ends, not the leg."
            )
    straight = [r for r in rows if r["beta0"] > hi]
    if straight:
        lines += ["", f"Near-straight knees (beta0 above {hi:g} deg):"]
        for leg, rs in _by_leg(straight).items():
            lines.append(
                f"- {leg}: "
                + "; ".join(
                    f"{r['beta0']:g} deg: top speed {_speed(r, 'v_highest')} m/s, "
                    f"{r['stable_cells']} cells at {v0:g} m/s"
                    for r in rs
                )
                + "."
            )
    return "\n".join(lines) + "\n"


def write_design(points, per_speed, per_k, k_tilde, v0, paper_beta0s, out_csv, out_md) -> None:
    """The design table and its report section."""
    rows = design_table(points, per_speed, per_k, k_tilde, v0, out_csv)
    speeds = [r["v0"] for r in metrics.read_csv(per_speed[0])]
    Path(out_md).write_text(design_section(rows, paper_beta0s, v0, k_tilde, speeds))

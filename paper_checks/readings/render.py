"""The readings study's files: matrix.csv, summary.json and the report section."""

from __future__ import annotations

import json
from pathlib import Path

from ..values import fmt, fmt_measured
from .design import KNOBS, _label, factorial, knob_values
from .summary import MATRIX_COLUMNS, _reproduced, combine, matrix_rows, resolution, summarize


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
        + "). Tolerances are today's (rounding + noise readings); claims counted in grid "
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
        u = registry[cid].get("units", "")
        if _reproduced(c["today"]):
            f = ""
        elif "not_evaluated" in c:
            f = f"not evaluated under any reading: {c['not_evaluated']}"
        elif c.get("reproduced_by"):
            by = c["reproduced_by"]
            shown = "; ".join(by[:3]) + (f"; and {len(by) - 3} more" if len(by) > 3 else "")
            f = f"reproduced under {len(by)} reading(s): {shown}"
        else:
            cl = c["closest"]
            vals = "; ".join(
                f"{n} {fmt_measured(v['measured'], u, v.get('bound'))} "
                f"(published {fmt(v['published'], u)})"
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
            f"closest, {aq['closest']}, reproduces {aq['reproduced']} of them ("
            + "; ".join(
                f"{what}: {', '.join(cs)}"
                for what, cs in (
                    ("not reproduced", aq["missing"]),
                    ("not evaluated", aq.get("not_evaluated", [])),
                )
                if cs
            )
            + ")."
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
    open_ = False
    for cid, c in res.items():
        for name, x in c.items():
            cells = []
            for n in ns:
                v = x["values"].get(n)
                shown = fmt_measured(v, x["units"], x.get("bounds", {}).get(n))
                if n not in x.get("not_judged", []):
                    cells.append(shown)
                else:
                    cells.append("not evaluated" if v is None else f"{shown} †")
                    open_ = open_ or v is not None
            pub = fmt(x["published"], x["units"])
            L.append(f"| {cid} | {name} | {x['units']} | {' | '.join(cells)} | {pub} |")
    if open_:
        L += [
            "",
            "† not judged: the study's speeds leave the value open or censor it (each claim's "
            "reason in the replication report)",
        ]
    L.append("")
    return "\n".join(L)


def write_matrix(oat_path, factorial_paths, registry, section, out_csv, out_summary, out_md):
    """matrix.csv, summary.json and the report section from the readings' JSON files."""
    import csv

    oat = json.loads(Path(oat_path).read_text())
    fac = [json.loads(Path(p).read_text()) for p in factorial_paths]
    knobs = oat["moving_knobs"]  # the one-at-a-time job's (measure.run_one_at_a_time)
    readings = combine(oat, fac, factorial(section, knobs) if fac else [])
    summary = summarize(readings, registry)
    summary["moving_knobs"] = knobs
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

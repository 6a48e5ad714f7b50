"""The replication report (Markdown and HTML), its checks.json, and the drift checks against
the baseline; the verdicts themselves are :mod:`paper_checks.verdicts`'."""

from __future__ import annotations

import html
import json
import math
import re
from pathlib import Path

from .claims import spans
from .values import fmt, fmt_measured, fmt_printed
from .verdicts import VERDICT_ORDER, rounding_of

FIGURE_9 = (
    "Figure 9 (virtual-leg force of the KOLT quadruped's leg) is not reproducible: it "
    "needs seven leg parameters of Schmiedeler and Waldron's design [32] that this "
    "paper does not give, and none are invented here."
)


def _detail(key, value, units: str) -> str:
    """One detail of a measured value as the report prints it (skipped speeds as runs)."""
    if key in ("unswept_below", "unswept_above"):
        return f"{key} {spans(value, f' {units}' if units else '')}"
    return f"{key} {fmt(value)}"


def _claim_row(cid, c) -> str:
    u = c["units"]
    if isinstance(c["published"], dict):
        pub = "; ".join(f"{n}: {fmt_printed(v, u)}" for n, v in c["published"].items())
        meas = (
            "—"
            if c["measured"] is None
            else "; ".join(
                f"{n}: {fmt_measured(v, u, c.get('bounds', {}).get(n))}"
                for n, v in c["measured"].items()
            )
        )
        tol = (
            "—"
            if c["tolerance"] is None
            else "; ".join(f"±{fmt(t)}" for t in c["tolerance"].values())
        )
    else:
        pub, meas, tol = fmt_printed(c["published"]), fmt(c["measured"]), "—"
    unit = f" [{u}]" if u and u != "1" else ""
    return f"| {cid} | {c['claim']}{unit} | {pub} | {meas} | {tol} | {c['verdict']} |"


def _section(cid, c) -> list[str]:
    """The section of one claim: where, published, measured, tolerance and why, verdict."""
    u = c["units"]
    unit = f" [{u}]" if u and u != "1" else ""
    out = [f"### {cid}: {c['claim']}", "", f"- Where in the paper: {c['where']}"]
    if isinstance(c["published"], dict):
        out.append(
            "- Published"
            + unit
            + ": "
            + "; ".join(f"{n}: {fmt_printed(v, u)}" for n, v in c["published"].items())
        )
    else:
        out.append(f"- Published: {fmt_printed(c['published'])}")
    if c["verdict"] == "not evaluated" and "censored" not in c:
        return out + [f"- Verdict: not evaluated ({c['why']})", ""]
    if isinstance(c["published"], dict):
        for n in c["published"]:
            det = c["details"].get(n, {})
            extra = f" ({', '.join(_detail(k, v, u) for k, v in det.items())})" if det else ""
            shown = fmt_measured(c["measured"][n], u, c.get("bounds", {}).get(n))
            out.append(f"- Measured, {n}: {shown}{extra}")
        for n in c["published"]:
            out.append(
                f"- Tolerance, {n}: ±{fmt(c['tolerance'][n])} = printed rounding "
                f"{fmt(rounding_of(c, n))} + noise sensitivity "
                f"{fmt(c['noise_sensitivity'][n])} (from "
                f"{', '.join(f'`{v}`' for v in c['noise_readings']) or 'no noise reading'}); "
                f"{c['verdict_per_configuration'][n]}"
            )
        for n, why in c.get("censored", {}).items():
            out.append(f"- Not judged, {n}: {why}")
        out.append(f"- Why this tolerance: {c['reason']}")
        if c.get("readings"):
            out.append("- Other readings tried (never used for the tolerance):")
            for v, r in c["readings"].items():
                knobs = ", ".join(f"{k} = {json.dumps(x)}" for k, x in r["knobs"].items())
                mv, bounds = r["measured"], r.get("bounds", {})
                mtxt = (
                    "—"
                    if mv is None
                    else "; ".join(
                        f"{n}: {fmt_measured(x, u, bounds.get(n))}" for n, x in mv.items()
                    )
                )
                out.append(f"  - `{v}` ({knobs}): {mtxt}")
    else:
        out.append(f"- Measured: {fmt(c['measured'])}")
        out.append(f"- Why: {c['reason']} (a yes/no statement: no tolerance)")
        for k, v in c["details"].items():
            out.append(f"  - {k}: {json.dumps(v) if isinstance(v, (dict, list)) else fmt(v)}")
    out.append(f"- Verdict: **{c['verdict']}**")
    if c.get("finding"):
        out.append(f"- Finding: {c['finding']}")
    out.append("")
    return out


def write_report(
    checks: dict,
    provenance: dict,
    figures: list[str],
    out_json,
    out_md,
    notes: list[str],
    out_html=None,
    stale: list | None = None,
) -> None:
    """Write checks.json, replication.md and (if asked) its HTML twin. No wall-clock time
    in any of them: reruns are byte-identical."""
    out_json, out_md = Path(out_json), Path(out_md)
    out_json.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        cid: {k: c[k] for k in ("claim", "published", "measured", "tolerance", "verdict")}
        | {
            k: c[k]
            for k in c
            if k not in ("claim", "published", "measured", "tolerance", "verdict")
        }
        for cid, c in checks.items()
    }
    out_json.write_text(json.dumps(doc, indent=1, default=_json_default) + "\n")
    provenance_path(out_json).write_text(json.dumps(provenance, indent=1) + "\n")
    counts = {v: sum(c["verdict"] == v for c in checks.values()) for v in VERDICT_ORDER}
    lines = [
        "# Replication report",
        "",
        'Paper: *Influence of "J"-Curve Spring Stiffness on Running Speeds of Segmented '
        "Legs during High-Speed Locomotion*. How its methods are read: `docs/methods.md`; "
        "published values: `paper_checks/claims.yaml`. Every measured value below is "
        "computed from the results of this run.",
        "",
        "**Summary:** " + ", ".join(f"{n} {v}" for v, n in counts.items() if n) + ".",
        "",
        "| id | claim | published | measured | tolerance | verdict |",
        "|---|---|---|---|---|---|",
    ]
    lines += [_claim_row(cid, c) for cid, c in checks.items()]
    lines += [
        "",
        "Tolerance = the printed rounding of the published number + the largest change "
        "of the measured value when a knob moves within numerical noise (config "
        "`readings.noise`).",
        "",
        "## Deviations",
        "",
    ]
    devs = [(cid, c) for cid, c in checks.items() if c["verdict"] == "not reproduced"]
    lines += [f"- **{cid}** ({c['where']}): {c['finding']}" for cid, c in devs] or ["- none"]
    skipped = [cid for cid, c in checks.items() if c["verdict"] == "not evaluated"]
    if skipped:
        lines += ["", f"Not evaluated in this run: {', '.join(skipped)} (see their sections)."]
    lines += ["", "## Every claim", ""]
    for cid, c in checks.items():
        lines += _section(cid, c)
    lines += ["## Notes on the readings", ""] + [f"- {n}" for n in notes] + [""]
    if stale:
        lines += ["## Outputs not of this study", ""]
        lines += [
            "Left by an earlier config (a configuration, return map or reading it no longer "
            "names); no claim above reads them. `python -m paper_checks stale --remove` "
            "deletes them.",
            "",
        ]
        lines += [f"- `{p}`" for p in stale] + [""]
    lines += ["## Not reproducible", "", FIGURE_9, "", "## Figures", ""]
    lines += [f"- [{Path(f).name}](../figures/{Path(f).name})" for f in figures] + [""]
    lines += ["## Environment", ""]
    lines += [_provenance_line(k, v) for k, v in provenance.items()]
    lines += [
        "- wall time: see `walltime.md` beside this file (kept out of this file so that "
        "reruns are byte-identical)",
        "",
    ]
    text = "\n".join(lines)
    out_md.write_text(text)
    if out_html is not None:
        Path(out_html).write_text(markdown_html(text, "Replication report"))


def _inline(text: str) -> str:
    t = html.escape(text, quote=False)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", t)
    t = re.sub(r"(?<![\w*])\*([^*]+)\*(?![\w*])", r"<em>\1</em>", t)
    return re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', t)


def markdown_html(md: str, title: str) -> str:
    """The report's Markdown (headings, paragraphs, lists, one table) as a standalone
    HTML page; the subset the report uses, so no Markdown package is needed."""
    body, table, items = [], [], []

    def flush():
        if table:
            head, *rows = table
            body.append("<table>")
            body.append("<tr>" + "".join(f"<th>{_inline(x)}</th>" for x in head) + "</tr>")
            for r in rows:
                body.append("<tr>" + "".join(f"<td>{_inline(x)}</td>" for x in r) + "</tr>")
            body.append("</table>")
            table.clear()
        if items:
            body.append("<ul>" + "".join(f"<li>{x}</li>" for x in items) + "</ul>")
            items.clear()

    for line in md.splitlines():
        if line.startswith("|"):
            cells = [x.strip() for x in line.strip().strip("|").split("|")]
            if not all(set(x) <= {"-"} for x in cells):
                table.append(cells)
            continue
        if line.lstrip().startswith("- "):
            nested = line.startswith("  ")
            items.append(("&nbsp;&nbsp;&nbsp;&nbsp;" if nested else "") + _inline(line.strip()[2:]))
            continue
        flush()
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            body.append(f"<h{level}>{_inline(line[level:].strip())}</h{level}>")
        elif line.strip():
            body.append(f"<p>{_inline(line)}</p>")
    flush()
    style = (
        "body{font-family:sans-serif;max-width:70em;margin:1em auto;line-height:1.4}"
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;"
        "vertical-align:top}code{background:#f4f4f4}"
    )
    return (
        f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
        f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def _provenance_line(key, value) -> str:
    if key.endswith("_covers"):
        return f"  ({key.removesuffix('_covers')}: {value})"
    if isinstance(value, dict):
        return f"- {key}: " + ", ".join(f"{n} `{h}`" for n, h in value.items())
    return f"- {key}: `{value}`"


def _json_default(o):
    if isinstance(o, float) and math.isnan(o):
        return None
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(type(o))


def provenance_path(checks_json) -> Path:
    """provenance.json beside checks.json (versions, commit, config hash)."""
    return Path(checks_json).with_name("provenance.json")


def load_checks(checks_json) -> tuple[dict, dict]:
    """(claims, provenance) of a written report."""
    return (
        json.loads(Path(checks_json).read_text()),
        json.loads(provenance_path(checks_json).read_text()),
    )


def verify(checks_json, baseline_json) -> list[str]:
    """Compare measured values with the pinned baseline of the same config; list the drifts."""
    claims, prov = load_checks(checks_json)
    base = json.loads(Path(baseline_json).read_text())
    if prov["config_hash"] != base["config_hash"]:
        return []
    drifts = []
    for cid, m in base["measured"].items():
        got = claims.get(cid, {}).get("measured")
        if json.dumps(got, sort_keys=True) != json.dumps(m, sort_keys=True):
            drifts.append(f"{cid}: baseline {json.dumps(m)} -> measured {json.dumps(got)}")
    return drifts


def same_config(checks_json, baseline_json) -> bool:
    """The report was made with the config the baseline pins (same config hash)."""
    _, prov = load_checks(checks_json)
    return prov["config_hash"] == json.loads(Path(baseline_json).read_text())["config_hash"]


def make_baseline(checks_json, baseline_json) -> None:
    claims, prov = load_checks(checks_json)
    doc = {
        "config_hash": prov["config_hash"],
        "measured": {cid: c["measured"] for cid, c in claims.items()},
    }
    Path(baseline_json).write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")


README_BEGIN = "<!-- results-table:begin (python -m paper_checks readme) -->"
README_END = "<!-- results-table:end -->"


def readme_table(checks_json, readme, write: bool) -> bool:
    """Put the current verdict table between the README markers (or check that it is there)."""
    claims, prov = load_checks(checks_json)
    rows = ["| id | claim | published | measured | verdict |", "|---|---|---|---|---|"]
    for cid, c in claims.items():
        full = _claim_row(cid, {**c, "units": c.get("units", "")})
        cells = full.split(" | ")
        rows.append(" | ".join(cells[:4] + cells[5:]))
    table = "\n".join(
        [README_BEGIN, f"(config hash `{prov['config_hash']}`)", "", *rows, README_END]
    )
    text = Path(readme).read_text()
    a, b = text.find(README_BEGIN), text.find(README_END)
    if a < 0 or b < 0:
        raise ValueError(f"{readme}: the results-table markers are missing")
    new = text[:a] + table + text[b + len(README_END) :]
    if write:
        Path(readme).write_text(new)
        return True
    return new == text

"""Checks of every claim against results/, and the replication report."""

from __future__ import annotations

import json
import math
from pathlib import Path

from .claims import QUANTITATIVE, difference, measure

VERDICT_ORDER = ["reproduced", "reproduced within tolerance", "not reproduced", "not evaluated"]

FIGURE_9 = (
    "Figure 9 (virtual-leg force of the KOLT quadruped's leg) is not reproducible: it "
    "needs seven leg parameters of Schmiedeler and Waldron's design [32] that this "
    "paper does not give, and none are invented here."
)


def _fmt(v, units="") -> str:
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (list, tuple)):
        if units == "m/s" and len(v) == 2:
            return f"{_fmt(v[0])}–{_fmt(v[1])}"
        return ", ".join(_fmt(x) for x in v)
    if isinstance(v, float):
        if v.is_integer():
            return str(int(v))
        return f"{v:.2f}" if abs(v) >= 0.01 else f"{v:.3g}"
    return str(v)


def evaluate(registry: dict, provider, variant_docs: list[dict]):
    """Measure every claim from ``provider`` (e.g. a :class:`ResultsProvider`) and give each
    a verdict. Returns the checks dict."""
    noise = [d for d in variant_docs if d["kind"] == "noise"]
    readings = [d for d in variant_docs if d["kind"] == "reading"]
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
            "details": m["details"],
        }
        if "not_evaluated" in m:
            rec.update(tolerance=None, verdict="not evaluated", why=m["not_evaluated"])
            checks[cid] = rec
            continue
        if e["kind"] in QUANTITATIVE:
            tol, verdicts, sens = {}, {}, {}
            for name, pub in e["published"].items():
                meas = m["measured"][name]
                s = 0.0
                for d in noise:
                    vm = d["claims"].get(cid, {})
                    if vm.get("measured") is not None:
                        s = max(s, difference(vm["measured"].get(name), meas))
                sens[name] = s
                rounding = float(
                    e["rounding"][name] if isinstance(e["rounding"], dict) else e["rounding"]
                )
                tol[name] = rounding + s
                diff = difference(meas, pub)
                if diff <= rounding + 1e-9:
                    verdicts[name] = "reproduced"
                elif diff <= tol[name] + 1e-9:
                    verdicts[name] = "reproduced within tolerance"
                else:
                    verdicts[name] = "not reproduced"
            rec["tolerance"] = tol
            rec["noise_sensitivity"] = sens
            rec["verdict_per_configuration"] = verdicts
            rec["verdict"] = max(verdicts.values(), key=VERDICT_ORDER.index)
            rec["readings"] = {
                d["variant"]: {
                    "knobs": d["knobs"],
                    "measured": d["claims"].get(cid, {}).get("measured"),
                }
                for d in readings
            }
            rec["noise_variants"] = [d["variant"] for d in noise]
        else:
            rec["tolerance"] = None
            rec["verdict"] = "reproduced" if m["measured"] == e["published"] else "not reproduced"
        checks[cid] = rec
    return checks


def _claim_row(cid, c) -> str:
    u = c["units"]
    if isinstance(c["published"], dict):
        pub = "; ".join(f"{n}: {_fmt(v, u)}" for n, v in c["published"].items())
        meas = (
            "—"
            if c["measured"] is None
            else "; ".join(f"{n}: {_fmt(v, u)}" for n, v in c["measured"].items())
        )
        tol = (
            "—"
            if c["tolerance"] is None
            else "; ".join(f"±{_fmt(t)}" for t in c["tolerance"].values())
        )
    else:
        pub, meas, tol = _fmt(c["published"]), _fmt(c["measured"]), "—"
    unit = f" [{u}]" if u and u != "1" else ""
    return f"| {cid} | {c['claim']}{unit} | {pub} | {meas} | {tol} | {c['verdict']} |"


def _deviation(cid, c) -> list[str]:
    out = [f"### {cid}: {c['claim']} ({c['where']})", ""]
    u = c["units"]
    if c["verdict"] == "not evaluated":
        return out + [f"Not evaluated: {c['why']}.", ""]
    if isinstance(c["published"], dict):
        for n, pub in c["published"].items():
            meas = c["measured"][n]
            det = c["details"].get(n, {})
            extra = f" ({', '.join(f'{k} {_fmt(v)}' for k, v in det.items())})" if det else ""
            out.append(
                f"- {n}: published {_fmt(pub, u)}, measured {_fmt(meas, u)}{extra}; "
                f"{c['verdict_per_configuration'][n]} (tolerance ±{_fmt(c['tolerance'][n])}"
                f", of which noise sensitivity {_fmt(c['noise_sensitivity'][n])} from "
                f"{', '.join(c['noise_variants']) or 'no variant'})."
            )
        if c.get("readings"):
            out.append("- Other readings tried (not used for the tolerance):")
            for v, r in c["readings"].items():
                knobs = ", ".join(f"{k} = {json.dumps(x)}" for k, x in r["knobs"].items())
                mv = r["measured"]
                mtxt = "—" if mv is None else "; ".join(f"{n}: {_fmt(x, u)}" for n, x in mv.items())
                out.append(f"  - `{v}` ({knobs}): {mtxt}")
    else:
        for k, v in c["details"].items():
            out.append(f"- {k}: {json.dumps(v) if isinstance(v, (dict, list)) else _fmt(v)}")
    out.append("")
    return out


def write_report(
    checks: dict, provenance: dict, figures: list[str], out_json, out_md, notes: list[str]
) -> None:
    """Write checks.json and replication.md (no wall-clock time: byte-identical reruns)."""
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
        "Legs during High-Speed Locomotion*. Claims and readings: "
        "`REPLICATION_SPEC.md` §6; published values: `paper_checks/claims.yaml`. Every "
        "measured value below is computed from `results/`.",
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
        "`variants` of kind `noise`).",
        "",
        "## Deviations, details and what was tried",
        "",
    ]
    for cid, c in checks.items():
        noted = isinstance(c["details"], dict) and any(
            isinstance(d, dict) and "note" in d for d in c["details"].values()
        )
        if c["verdict"] != "reproduced" or c["kind"] not in QUANTITATIVE or noted:
            lines += _deviation(cid, c)
    lines += ["## Notes on the readings", ""] + [f"- {n}" for n in notes] + [""]
    lines += ["## Not reproducible", "", FIGURE_9, "", "## Figures", ""]
    lines += [f"- [{Path(f).name}](../figures/{Path(f).name})" for f in figures] + [""]
    lines += ["## Environment", ""]
    lines += [_provenance_line(k, v) for k, v in provenance.items()]
    lines += [
        "- wall time: see `walltime.md` beside this file (kept out of this file so that "
        "reruns are byte-identical)",
        "",
    ]
    out_md.write_text("\n".join(lines))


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

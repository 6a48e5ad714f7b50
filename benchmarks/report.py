"""Summarise a pytest-benchmark JSON: throughputs, the speed-up over scipy, scaling plot.

python benchmarks/report.py [results/benchmarks/bench.json] [--write-md BENCHMARKS.md]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    doc = json.loads(Path(path).read_text())
    rows = {}
    for b in doc["benchmarks"]:
        t = b["stats"]["min"]  # the least disturbed round
        rows[b["name"]] = {"seconds": t, **b.get("extra_info", {})}
    return doc, rows


def summarise(rows):
    out = []
    ref = rows["test_scipy_reference_sample"]
    ref_tp = ref["stance_phases"] / ref["seconds"]
    for name, r in rows.items():
        # the workflow's whole-process runs count jobs, not stance phases
        tp = r["stance_phases"] / r["seconds"] if "stance_phases" in r else None
        out.append(
            {
                "benchmark": name,
                "seconds": r["seconds"],
                "stance_phases": r.get(
                    "stance_phases", f"({r['jobs']} jobs)" if "jobs" in r else ""
                ),
                "stances_per_s": tp,
                "speedup_vs_scipy": None if tp is None else tp / ref_tp,
                "peak_rss_mb": r.get("peak_rss_mb"),
            }
        )
    return out


def scaling_plot(rows, out):
    ns = sorted(int(k.split("[")[1][:-1]) for k in rows if k.startswith("test_grid_scaling["))
    cells = [n * n for n in ns]
    secs = [rows[f"test_grid_scaling[{n}]"]["seconds"] for n in ns]
    fig, ax = plt.subplots(figsize=(4, 3.2))
    ax.loglog(cells, secs, "o-", label="measured (jcurve 115, 29 m/s)")
    ax.loglog(
        cells, [secs[0] * c / cells[0] for c in cells], "--", color="0.5", label="linear in cells"
    )
    ax.set_xlabel("grid cells (k~ x alpha0)")
    ax.set_ylabel("wall time [s]")
    ax.set_title("cost of one steps-to-fall grid")
    ax.legend()
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, metadata={"CreationDate": None, "ModDate": None})


def markdown(doc, summary):
    m = doc["machine_info"]
    lines = [
        f"Machine: {m.get('cpu', {}).get('brand_raw', platform.processor())}, "
        f"{os.cpu_count()} cores, Python {m.get('python_version')}; "
        f"run {doc.get('datetime', '')[:19]}.",
        "",
        "| benchmark | wall time [s] | stance phases | stances/s | × scipy reference | "
        "peak RSS [MB] |",
        "|---|---|---|---|---|---|",
    ]
    for r in summary:
        rss = "" if r["peak_rss_mb"] is None else f"{r['peak_rss_mb']:.0f}"
        tp = "" if r["stances_per_s"] is None else f"{r['stances_per_s']:.3g}"
        x = "" if r["speedup_vs_scipy"] is None else f"{r['speedup_vs_scipy']:.0f}"
        lines.append(
            f"| {r['benchmark']} | {r['seconds']:.4g} | {r['stance_phases']} | {tp} | {x} | {rss} |"
        )
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json", nargs="?", default="results/benchmarks/bench.json")
    ap.add_argument("--plot", default="results/figures/scaling.pdf")
    ap.add_argument("--write-md", default=None, help="also write the table into this file")
    a = ap.parse_args()
    doc, rows = load(a.json)
    summary = summarise(rows)
    table = markdown(doc, summary)
    Path(a.json).with_name("summary.md").write_text(table)
    scaling_plot(rows, a.plot)
    print(table)
    if a.write_md:
        text = Path(a.write_md).read_text()
        begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
        i, j = text.index(begin), text.index(end)
        Path(a.write_md).write_text(text[: i + len(begin)] + "\n" + table + text[j:])


if __name__ == "__main__":
    main()

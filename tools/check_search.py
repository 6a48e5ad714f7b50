"""Check a finished spring search's outputs (`snakemake optimize`), as .ci/run does:

    python tools/check_search.py WORKDIR CONFIG

Exactly the trials asked for, each once, each run by its round's worker; every trial's
draw a different design; the Pareto table the front of the trials; the study's legs
evaluated; the findings and the figure written. Exits 1 with what is wrong.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from springlegs import metrics
from springlegs.pipeline import config as study
from springlegs.pipeline import optimize as opt
from springlegs.pipeline.jobs.optimize import bounds


def problems(workdir: Path, config: dict) -> list[str]:
    s = opt.settings(config)
    res = workdir / "results"
    trials = metrics.read_csv(res / "optimize" / "trials.csv")
    out = []
    slots = [t["trial"] for t in trials]
    if slots != list(range(s["trials"])):
        out.append(f"trials.csv: trials {slots}, not 0..{s['trials'] - 1} once each, in order")
    job = {k: (r, w) for r, w, ks in study.search_jobs(s) for k in ks}
    ran = [t["trial"] for t in trials if (t["round"], t["worker"]) != job.get(t["trial"])]
    if ran:
        out.append(f"trials.csv: trials {ran[:5]} not run by their round's worker")
    params = [k for k in trials[0] if k == "beta0" or k.startswith("dy")]
    if len({tuple(t[k] for k in params) for t in trials}) != len(trials):
        out.append("trials.csv: two trials drew the same design")
    objs = s["objectives"]
    rows = [{"values": t, "bounds": bounds(t)} for t in trials]
    front = {r["values"]["trial"] for r in opt.pareto_front(rows, objs)}
    pareto = metrics.read_csv(res / "optimize" / "pareto.csv")
    if {p["trial"] for p in pareto} != front:
        out.append(
            f"pareto.csv: trials {sorted(p['trial'] for p in pareto)}, front {sorted(front)}"
        )
    for p in pareto:
        t = next((t for t in trials if t["trial"] == p["trial"]), None)
        if t is None:
            out.append(f"pareto.csv: trial {p['trial']} is not in trials.csv")
            continue
        if any(p[o] != t[o] for o in objs) or json.loads(p["configuration"]) != opt.design_of(
            {k: t[k] for k in params}, s
        ):
            out.append(f"pareto.csv: trial {p['trial']} is not its trials.csv row")
    refs = {r["name"] for r in metrics.read_csv(res / "optimize" / "references.csv")}
    want = set(config["configurations"])
    if not want <= refs:
        out.append(f"references.csv: misses {sorted(want - refs)}")
    md = (res / "optimize" / "optimize.md").read_text()
    if f"holds {len(pareto)} design(s)" not in md:
        out.append("optimize.md: does not give the front's size")
    if not (res / "figures" / "optimize.pdf").stat().st_size:
        out.append("optimize.pdf is empty")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("workdir", type=Path, help="the run's directory (it holds results/)")
    ap.add_argument("config", help="the config the search ran with")
    a = ap.parse_args(argv)
    workdir, config = a.workdir, study.load_yaml(a.config)
    bad = problems(workdir, config)
    for b in bad:
        print(b)
    if not bad:
        n = config["optimize"]["trials"]
        print(f"the search in {workdir}: {n} trials, each once; Pareto table, references ok")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

"""Per-rule SLURM resources measured from Snakemake's benchmark files.

    python tools/slurm_resources.py [results/benchmarks/rules]

Prints the `set-resources` block of profiles/slurm/config.yaml: for each timed rule the
largest wall time and resident memory of its jobs in the last run, with headroom (runtime:
3x the longest job, at least 2 min; memory: 2x the largest, at least 500 MB), so that a
cluster run of a study like the measured one does not hit its limits.

Measure a run made with the cluster profile's job layout (its ``config:`` line, e.g.
``--config speeds_per_job=100 configurations_per_job=5``): a sweep job's time and memory are
those of the configurations and speeds it computes.
"""

import argparse
import csv
import math
import sys
from pathlib import Path

from paper_checks.run import rule_of


def measured(root: Path) -> dict:
    """rule -> (longest wall time [s], largest max_rss [MB], jobs)."""
    out = {}
    for f in sorted(root.rglob("*.tsv")):
        rule = rule_of(f, root)
        with open(f, newline="") as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if not rows:
            continue
        s, rss = float(rows[0]["s"]), float(rows[0]["max_rss"] or 0)
        t, m, n = out.get(rule, (0.0, 0.0, 0))
        out[rule] = (max(t, s), max(m, rss), n + 1)
    return out


def resources(t: float, rss: float) -> dict:
    return {
        "runtime": max(2, math.ceil(3 * t / 60)),
        "mem_mb": max(500, math.ceil(2 * rss / 100) * 100),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "root",
        nargs="?",
        type=Path,
        default=Path("results/benchmarks/rules"),
        help="the benchmark files' folder (default results/benchmarks/rules)",
    )
    root = ap.parse_args(argv).root
    m = measured(root)
    if not m:
        print(f"no benchmark files under {root}: run `snakemake -j2` first", file=sys.stderr)
        return 1
    print("set-resources:")
    for rule, (t, rss, n) in sorted(m.items()):
        r = resources(t, rss)
        print(
            f"  {rule}: {{runtime: {r['runtime']}, mem_mb: {r['mem_mb']}}}"
            f"  # {n} job{'' if n == 1 else 's'}: longest {t:.1f} s, largest {rss:.0f} MB"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

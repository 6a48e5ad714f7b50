"""``python -m paper_checks {verify,update-baseline,readme,readme-check,stale}``: drift
checks of the measured values, the README's table and outputs no longer in the config.

The report itself is written by the Snakemake rule ``check_claims``.
"""

import argparse
import sys
from pathlib import Path

from .report import make_baseline, readme_table, same_config, verify

BASELINE = "paper_checks/baseline.json"


#: the options: each says which commands read it, and its default
OPTIONS = {
    "--results": {"default": "results", "help": "stale: the results directory (default results)"},
    "--configfile": {
        "default": "config/config.yaml",
        "help": "stale: the study's config (default config/config.yaml)",
    },
    "--remove": {"action": "store_true", "help": "stale: delete what it lists"},
    "--checks": {
        "default": "results/report/checks.json",
        "help": "verify, update-baseline, readme, readme-check: the report's measured values "
        "(default results/report/checks.json)",
    },
    "--baseline": {
        "default": BASELINE,
        "help": f"verify, update-baseline: the pinned measured values (default {BASELINE})",
    },
    "--strict": {
        "action": "store_true",
        "help": "verify: fail when the report's config hash is not the baseline's "
        "(nothing compared)",
    },
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="paper_checks", description="Run from the repository's root; paths are relative."
    )
    ap.add_argument(
        "command",
        choices=["verify", "update-baseline", "readme", "readme-check", "stale"],
        help="verify: fail on drift against the baseline; update-baseline: pin the "
        "current measured values; readme: copy the claims table into README.md;"
        " readme-check: fail if README.md's table is not the current one; stale: list the "
        "outputs under --results of names the --configfile no longer has",
    )
    for flag, kw in OPTIONS.items():
        ap.add_argument(flag, **kw)
    a = ap.parse_args(argv)
    if a.command == "stale":
        from springlegs.pipeline.config import load_yaml

        from .stale import remove, stale_outputs

        found = stale_outputs(a.results, load_yaml(a.configfile))
        for p in found:
            print(f"{'removed' if a.remove else 'stale'} {p}")
        if a.remove:
            remove(found)
        elif not found:
            print(f"paper_checks: every output under {a.results} is of {a.configfile}")
        return 0
    if not Path(a.checks).is_file():
        print(
            f"paper_checks: {a.checks} does not exist: run the study first (`snakemake -j2`)",
            file=sys.stderr,
        )
        return 2
    if a.command == "update-baseline":
        make_baseline(a.checks, a.baseline)
        print(f"wrote {a.baseline}")
        return 0
    if a.command in ("readme", "readme-check"):
        ok = readme_table(a.checks, "README.md", write=a.command == "readme")
        if not ok:
            print(
                "paper_checks: README.md's result table differs from the report; run "
                "`python -m paper_checks readme` and commit it",
                file=sys.stderr,
            )
        return 0 if ok else 1
    if not same_config(a.checks, a.baseline):
        print(
            f"paper_checks: the report's config hash is not {a.baseline}'s: nothing compared"
            + ("; after an intended config change run `update-baseline`" if a.strict else ""),
            file=sys.stderr,
        )
        return 1 if a.strict else 0
    drifts = verify(a.checks, a.baseline)
    for d in drifts:
        print(f"DRIFT {d}", file=sys.stderr)
    if drifts:
        print(
            f"paper_checks: {len(drifts)} measured value(s) changed against {a.baseline}; "
            "if intended, run `python -m paper_checks update-baseline` and commit it",
            file=sys.stderr,
        )
        return 1
    print("paper_checks: measured values match the baseline")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env bash
# Mutation testing of the claim checks and the metrics (issue 24 §2), with mutmut 3:
#
#   tools/mutation.sh            # ~6 min on 2 cores; prints the score, the survivors and
#                                # the mutants no test reaches, per function, and writes
#                                # each survivor's diff to results/mutation/survivors.diff
#
# mutmut mutates paper_checks/claims.py, paper_checks/verdicts.py and
# src/springlegs/metrics.py in a copy of the tree (mutants/) and reruns the tests that reach
# each mutant: tests/test_claims.py, tests/test_claim_details.py, tests/test_verdicts.py,
# tests/test_metrics.py and tests/test_config.py without the tests that run Snakemake in a
# subprocess (a subprocess never sees a mutant). Its own environment: the lock's packages,
# mutmut, and no installed springlegs (the mutants' copy is the one imported).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git ls-files -co --exclude-standard | grep -v '^results/' | while read -r f; do
  [ -e "$f" ] && mkdir -p "$work/tree/$(dirname "$f")" && cp -p "$f" "$work/tree/$f"
done
.venv/bin/uv venv -q -p "$(.venv/bin/python -c 'import sys; print(sys.executable)')" "$work/venv"
VIRTUAL_ENV="$work/venv" .venv/bin/uv pip install -q -r requirements.lock mutmut
cd "$work/tree"
export NUMBA_CACHE_DIR="$work/numba-cache"
"$work/venv/bin/mutmut" run --max-children "$(nproc)" >/dev/null 2>&1 || true
"$work/venv/bin/mutmut" results --all true > "$work/results.txt" 2>/dev/null || true
# each survivor's diff, for docs/mutation.md's table (results/ is generated, never committed)
out="$repo/results/mutation"
mkdir -p "$out"
: > "$out/survivors.diff"
grep ': survived$' "$work/results.txt" | sed 's/: survived$//; s/^ *//' | while read -r m; do
  "$work/venv/bin/mutmut" show "$m" >> "$out/survivors.diff" 2>/dev/null || true
  echo >> "$out/survivors.diff"
done
python3 - "$work/results.txt" <<'PY'
import collections, sys
status = collections.Counter()
survivors = collections.Counter()
untested = collections.Counter()
for line in open(sys.argv[1]):
    name, _, st = line.strip().rpartition(": ")
    if not name:
        continue
    status[st] += 1
    if st == "survived":
        survivors[name.split("__mutmut_")[0]] += 1
    elif st == "no tests":
        untested[name.split("__mutmut_")[0]] += 1
n = sum(status.values())
print(f"mutants: {n}; " + ", ".join(f"{k} {v}" for k, v in status.most_common()))
print(f"killed: {status['killed'] / max(n, 1):.1%}")
print("survivors per function:")
for f, k in survivors.most_common():
    print(f"  {k:4d}  {f}")
print("no test reaches them, per function:")
for f, k in untested.most_common():
    print(f"  {k:4d}  {f}")
PY

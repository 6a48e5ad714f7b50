#!/usr/bin/env bash
# Every version pyproject allows (issue 26 §3): install the project without the lock into a
# new environment, with the newest releases pyproject allows (`highest`) or the oldest
# (`lowest-direct`: each direct dependency at its lower bound), run the default test suite
# and the smoke study there, and compare the smoke study's results with the lock's. An
# environment whose every package and Python are the lock's runs neither: both are the lock's.
#
#   tools/other_versions.sh highest|lowest-direct REFERENCE_RESULTS [--python PATH] [--smoke-only]
#
# --python PATH: the environment's interpreter (default: the lock's, .venv's);
#   `tools/pythons.py` lists those of this machine that requires-python admits.
# --smoke-only: the smoke study alone, not the test suite (a quick check by hand).
#
# REFERENCE_RESULTS: the smoke study's results/ (`all readings`) made with the lock (.venv),
# as .ci/run's local run before the SLURM one has them. Figures are only
# checked to exist: two matplotlib versions write the same figure with other bytes.
set -euo pipefail
cd "$(dirname "$0")/.."
resolution=$1 reference=$2
shift 2
python=$(.venv/bin/python -c 'import sys; print(sys.executable)') smoke_only=
while [ $# -gt 0 ]; do
  case $1 in
    --python) python=$2; shift 2 ;;
    --smoke-only) smoke_only=$1; shift ;;
    *) echo "other_versions.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
base=$(mktemp -d)
trap 'rm -rf "$base"' EXIT
# readable by others: tests/test_install.py runs the installed CLI as another user, who
# imports this environment's packages
chmod 755 "$base"
env="$base/venv"
install_start=$(date +%s)
.venv/bin/uv venv -q --seed -p "$python" "$env"
# bytecode compiled at install, as pip does: uv leaves it to each first import, which
# writes nothing under PYTHONDONTWRITEBYTECODE, and then every process of the suite and
# every job compile the packages' sources again (3.4 s a process)
VIRTUAL_ENV="$env" .venv/bin/uv pip install -q --compile-bytecode --resolution "$resolution" -e '.[test]'
env_python=$("$env/bin/python" -c 'import platform; print(platform.python_version())')
echo "-- $resolution: installed in $(( $(date +%s) - install_start )) s: Python $env_python, $(VIRTUAL_ENV="$env" .venv/bin/uv pip list 2>/dev/null |
  grep -iE '^(numpy|scipy|numba|xarray|zarr|matplotlib|snakemake|jsonschema|pyyaml|tqdm) ' |
  awk '{printf "%s %s, ", $1, $2}')"
# the environment's own kernel cache (another numba compiles other machine code)
export NUMBA_CACHE_DIR="$base/numba-cache"
# an environment whose every package and Python are the lock's is the lock's test run, done
# by the README's test command: said, not run twice
VIRTUAL_ENV="$env" .venv/bin/uv pip freeze --exclude-editable 2>/dev/null > "$base/freeze"
beside=$(.venv/bin/python - requirements.lock "$base/freeze" "$env_python" <<'PY'
import platform, re, sys
def pins(path):
    out = {}
    for line in open(path):
        name, sep, version = line.strip().partition("==")
        if sep:
            out[re.sub(r"[-_.]+", "-", name).lower()] = version
    return out
lock, env = pins(sys.argv[1]), pins(sys.argv[2])
for seed in ("pip", "setuptools", "wheel"):  # uv venv --seed's
    env.pop(seed, None)
other = [f"{n} {lock.get(n, '-')} -> {env.get(n, '-')}"
         for n in sorted(set(lock) | set(env)) if lock.get(n) != env.get(n)]
if sys.argv[3] != platform.python_version():  # the lock's is the one running here
    other.insert(0, f"Python {platform.python_version()} -> {sys.argv[3]}")
print(" ".join(other))
PY
)
if [ "$smoke_only" = "--smoke-only" ]; then
  echo "-- $resolution: the smoke study only (--smoke-only); beside the lock: $beside"
elif [ -z "$beside" ]; then
  # the same packages and the same code: the suite and the smoke study would be the lock's
  # runs again (REFERENCE_RESULTS is that smoke study)
  echo "-- $resolution: every package and Python are the lock's: its test suite and smoke study are the lock's runs"
  exit 0
else
  echo "-- $resolution: beside the lock: $beside"
  "$env/bin/python" -m pytest -q -p no:cacheprovider -n auto --dist loadgroup
fi
wd="$base/smoke"
mkdir "$wd"
smoke_start=$(date +%s)
# the study and its readings, as the reference run has them
"$env/bin/snakemake" -s Snakefile -d "$wd" --configfile config/smoke.yaml -j2 -q -- all readings
.venv/bin/python tools/compare_results.py "$reference" "$wd/results" --figures-exist
cmp "$reference/report/checks.json" "$wd/results/report/checks.json"
echo "-- $resolution: the smoke study in $(( $(date +%s) - smoke_start )) s"
if [ "$smoke_only" = "--smoke-only" ]; then
  echo "-- $resolution: the smoke study's results are the lock's (the test suite not run)"
else
  echo "-- $resolution: the default tests pass and the smoke study's results are the lock's"
fi

"""The CLI and the rule scripts end without the interpreter's final garbage collection
(``_jit.end_without_final_collection``; BENCHMARKS "What is left of the 1.6x": 0.2-0.3 s
of every process)."""

import gc
import subprocess
import sys

from workflow import ROOT

_PROBE = """
import atexit, gc, sys
atexit.register(lambda: print("frozen at exit:", gc.get_freeze_count() > 0))
from springlegs.cli import main
main(sys.argv[1:])
"""


def test_the_cli_ends_without_the_final_collection():
    # atexit runs its hooks last registered first: the probe's runs after the CLI's
    out = subprocess.run(
        [sys.executable, "-c", _PROBE, "force", "--model", "slip", "--k-tilde", "20",
         "--compression", "0.1"],
        capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    assert "frozen at exit: True" in out


_JOB = """
import atexit, gc, sys
from types import SimpleNamespace
atexit.register(lambda: print("frozen at exit:", gc.get_freeze_count() > 0))
sys.path.insert(0, sys.argv[1])
from _common import start
start(SimpleNamespace(log=[], threads=1), kernels=True)
"""


def test_a_rule_script_ends_without_the_final_collection():
    out = subprocess.run(
        [sys.executable, "-c", _JOB, str(ROOT / "workflow" / "scripts")],
        capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    assert "frozen at exit: True" in out
    assert gc.get_freeze_count() == 0  # importing springlegs freezes nothing

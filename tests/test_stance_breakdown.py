"""tools/stance_breakdown.py counts what a stance does (BENCHMARKS "Where a stance's time
goes"): its counts must add up as the DOP853 stance is built."""

import json
import subprocess
import sys

import pytest

from workflow import ROOT


def test_a_dop853_step_is_twelve_force_evaluations_and_every_stance_one_touchdown():
    out = json.loads(
        subprocess.run(
            [sys.executable, str(ROOT / "tools" / "stance_breakdown.py"), "counts", "--every",
             "16", "--json"],
            check=True, capture_output=True, text=True, cwd=ROOT,
        ).stdout
    )  # fmt: skip
    # FSAL: the first stage of a step is the last point's derivative, so 12 new ones
    assert out["evals.step per stance"] == pytest.approx(12 * out["steps tried per stance"])
    assert out["evals.touchdown per stance"] == 1  # the touchdown point's derivative
    # a polished lift-off is one real step to the root (12) and Taylor corrections (1 each)
    assert out["evals.lift-off per stance"] >= 12 * out["lift-offs polished per stance"]
    assert 0 < out["steps rejected per stance"] < out["steps tried per stance"]
    assert sum(out["falls"].values()) == out["cells"] == 16

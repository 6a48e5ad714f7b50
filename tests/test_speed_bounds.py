"""tools/speed_bounds.py measures what is left of issue 28's speed-up (BENCHMARKS "What is
left of the 1.6x"): its lane step must be the scalar DOP853 step bit for bit, or its
timings compare two different computations."""

import subprocess
import sys

from workflow import ROOT, tool


def test_the_lane_step_is_the_scalar_dop853_step_bit_for_bit():
    out = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "speed_bounds.py"), "lanes", "--widths", "4", "8"],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    rows = [r for r in out.stdout.splitlines() if r.startswith(("| 4 |", "| 8 |"))]
    assert len(rows) == 2 and all(r.endswith("| True |") for r in rows), out.stdout


def test_the_lane_step_source_is_generated_from_the_scalar_step():
    src = tool("speed_bounds").lane_step_source()
    # 12 new stages (FSAL), each two square roots and one division of the force
    assert src.count("math.sqrt(r2)") == 12 and src.count("inv = 1.0 / (ll * c)") == 12
    step = (ROOT / "src/springlegs/_dop853_step.py").read_text()
    first = step[step.index("def dop853_step(") : step.index("def dop853_step_piece(")]
    # every tableau coefficient of the scalar step is in the lane step, as often
    for c in ("0.05260015195876773", "-43.48988418106996", "0.01312004499419488"):
        assert src.count(c) == first.count(c) > 0


def test_a_lane_step_equal_only_in_exact_arithmetic_is_caught(monkeypatch, capsys):
    speed_bounds = tool("speed_bounds")
    src = speed_bounds.lane_step_source()
    assert "/ 25.0)" in src
    monkeypatch.setattr(speed_bounds, "lane_step_source", lambda: src.replace("/ 25.0)", "* 0.04)"))
    assert speed_bounds._lanes([4]) is False
    assert "| False |" in capsys.readouterr().out


def test_the_two_thread_shares_are_the_parallel_calls_cells():
    """`threads` times the parallel kernel's two static shares alone: they must cover the
    cells the parallel call computes, each once, or it times another computation."""
    out = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "speed_bounds.py"), "threads", "--every", "44",
         "--runs", "1"],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "the two shares give the parallel call's cells: True" in out.stdout


def test_a_share_that_misses_a_cell_is_caught(capsys):
    speed_bounds = tool("speed_bounds")
    assert speed_bounds._threads(1, 44, lambda n: ((0, n // 2), (n // 2, n - 1))) is False
    assert "the two shares give the parallel call's cells: False" in capsys.readouterr().out

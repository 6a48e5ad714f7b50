"""tools/compare_tolerances.py: the cells of a whole study that differ between two
integrator tolerances or two step counts (docs/methods.md §6, BENCHMARKS.md)."""

import numpy as np
import pytest
import yaml

from springlegs.pipeline import config as cfg
from springlegs.simulate import sweep_cells
from workflow import ROOT, tool


@pytest.fixture(scope="module")
def slow_slip(tmp_path_factory):
    """The smoke study's SLIP alone on the paper's 64 x 64 grid at 4-7 m/s, where some
    cells survive 50 steps and fall before 100 (a slow drift of the apex): its file, the
    config, and how many such cells the 100-step run alone has."""
    c = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    c["configurations"] = {"slip": {"model": "slip"}}
    c["speeds"] = {"start": 4, "stop": 7, "step": 1}
    c["grid"].update(n_k=64, n_alpha=64)
    c["integrator"] = {"rtol": 1e-11, "atol": 1e-12}
    path = tmp_path_factory.mktemp("cmp") / "slip.yaml"
    path.write_text(yaml.safe_dump(c))
    return path, c, _later_falls(c, 100)


def _later_falls(c, longer: int) -> int:
    """Cells that survive the config's steps and fall before ``longer``, counted from the
    longer run alone."""
    ((_name, params, v),) = cfg.study_work(cfg.validate(c))
    steps, _fall = sweep_cells(dict(params, max_steps=longer), v)
    return int(((steps >= params["max_steps"]) & (steps < longer)).sum())


def test_a_longer_horizon_counts_the_cells_that_fall_later(slow_slip, capsys):
    path, _c, n = slow_slip
    ct = tool("compare_tolerances")
    assert n > 0
    assert ct.main(["--config", str(path), "--rtol", "1e-11", "--against", "1e-11",
                      "--max-steps", "100"]) == 1  # fmt: skip
    out = capsys.readouterr().out
    assert f"max_steps 50 against 100: {n} of 16384 cells differ" in out, out
    assert "within the shorter horizon 0," in out and f"  slip: {n} ({n} fall later" in out, out
    # the same horizon: no cell differs
    assert ct.main(["--config", str(path), "--rtol", "1e-11", "--against", "1e-11"]) == 0
    assert "0 of 16384 cells differ" in capsys.readouterr().out


def test_the_count_is_the_same_whichever_run_is_the_longer(slow_slip):
    _path, c, n = slow_slip
    ct = tool("compare_tolerances")
    longer = dict(c, max_steps=100)
    one = ct.study(cfg.validate(longer), 1e-11)
    two = ct.study(cfg.validate(c), 1e-11)
    within, later, d = ct.differences(one["slip"], two["slip"])
    assert not within.any() and int(later.sum()) == n and np.array_equal(d, later)
    # and the reverse order
    within, later, _ = ct.differences(two["slip"], one["slip"])
    assert not within.any() and int(later.sum()) == n

"""Metrics of spec §4 on small hand-made grids whose answers are known."""

import math

import numpy as np
import pytest
import xarray as xr

from springlegs import metrics


def _ds(stable, v0, k, a, max_steps=50):
    steps = np.where(stable, max_steps, 3).astype(np.int16)
    return xr.Dataset(
        {"steps": (("v0", "k_tilde", "alpha0"), steps)},
        coords={"v0": v0, "k_tilde": k, "alpha0": a},
        attrs={"max_steps": max_steps},
    )


def test_alpha_widths_count_cells_not_extent():
    st = np.zeros((4, 6), bool)
    st[1, [0, 1]] = True  # row 1: 2 cells
    st[2, [4]] = True  # row 2: 1 cell, a separate column
    a1c, a2c, a1, a2 = metrics.alpha_widths(st, 0.5)
    assert (a1c, a2c) == (3, 2)  # columns 0, 1, 4; widest row has 2
    assert (a1, a2) == (1.5, 1.0)


def test_alpha_widths_empty():
    assert metrics.alpha_widths(np.zeros((3, 3), bool), 1.0) == (0, 0, 0.0, 0.0)


def test_minimum_k_tilde():
    st = np.zeros((4, 3), bool)
    st[2, 1] = st[3, 0] = True
    assert metrics.minimum_k_tilde(st, np.array([0.0, 1.0, 2.5, 4.0])) == (2, 2.5)
    i, v = metrics.minimum_k_tilde(np.zeros((4, 3), bool), np.arange(4.0))
    assert i == -1 and math.isnan(v)


def test_speed_range_and_contiguity():
    v = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    row = np.zeros((5, 3), bool)
    row[[1, 2, 4], 0] = True
    assert metrics.speed_range(row, v) == (2.0, 5.0, False, 3)
    row[3, 2] = True
    assert metrics.speed_range(row, v) == (2.0, 5.0, True, 4)
    lo, hi, c, n = metrics.speed_range(np.zeros((5, 3), bool), v)
    assert math.isnan(lo) and math.isnan(hi) and n == 0


def test_per_speed_and_per_k_on_a_dataset(tmp_path):
    st = np.zeros((3, 4, 5), bool)
    st[0, 3, 1:4] = True  # v=5: 3 cells in row 3
    st[1, 2, 2] = True  # v=6: one cell in row 2
    st[1, 3, 0] = True
    ds = _ds(st, [5.0, 6.0, 7.0], [0.0, 1.0, 2.0, 3.0], [30.0, 45.0, 60.0, 75.0, 90.0])
    rows = metrics.per_speed(ds)
    assert [r["stable_cells"] for r in rows] == [3, 2, 0]
    assert rows[0]["alpha1_deg"] == 3 * 15.0 and rows[0]["alpha2_deg"] == 3 * 15.0
    assert rows[1]["alpha1_cells"] == 2 and rows[1]["alpha2_cells"] == 1
    assert rows[1]["k_min"] == 2.0 and rows[2]["k_min_index"] == -1
    per_k = metrics.per_k_tilde(ds)
    assert (per_k[3]["v_low"], per_k[3]["v_high"], per_k[3]["n_speeds"]) == (5.0, 6.0, 2)
    assert per_k[2]["v_low"] == per_k[2]["v_high"] == 6.0
    assert math.isnan(per_k[0]["v_low"])
    p = metrics.write_csv(rows, tmp_path / "m.csv")
    back = metrics.read_csv(p)
    assert back[1]["k_min"] == 2.0 and math.isnan(back[2]["k_min"])
    assert back[0]["stable_cells"] == 3


@pytest.mark.parametrize(
    "n, row", [(64, 52), (127, 104), (253, 208), (128, None), (256, None), (48, None)]
)
def test_grid_row_is_the_node_at_a_claims_k_tilde_or_an_error(n, row):
    """C1-C3's k~ = 41.2698 is node 52 of the paper's 64-point grid, and of each grid of
    63 r + 1 points (which keeps every node); on 128 or 256 points it falls between nodes
    (41.18, 41.34 nearest), and is then refused, never snapped."""
    k = np.linspace(0, 50, n)
    if row is None:
        with pytest.raises(ValueError, match="k_tilde = 41.2698 is no node of the grid"):
            metrics.grid_row(k, 41.2698)
    else:
        assert metrics.grid_row(k, 41.2698) == row
        assert metrics.grid_row(k, k[row]) == row


@pytest.mark.parametrize(
    ("v", "lower", "want"),
    [
        (1.0, True, "at most"),  # a lowest stable speed at the sweep's bottom: maybe slower
        (41.0, False, "at least"),  # a highest at its top: maybe faster
        (1.0, False, None),  # a highest at the bottom: stable there alone, 2 m/s was swept
        (41.0, True, None),  # a lowest at the top: 40 m/s was swept
        (7.0, True, None),
        (7.0, False, None),
        (math.nan, False, None),  # never stable
        (None, True, None),
    ],
)
def test_a_speed_is_a_bound_only_at_the_sweeps_edge_that_it_ends(v, lower, want):
    """The design table's "≤"/"≥" and the design figure's triangles (metrics.swept_bound)."""
    assert metrics.swept_bound(v, 1.0, 41.0, lower) == want

"""Derived metrics of steps-to-fall sweeps (spec §4, Fig. 5).

All functions take a sweep Dataset (``steps`` with dims v0, k_tilde, alpha0)
or plain boolean arrays; a cell is *stable* when it ran ``max_steps`` steps.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # annotations only: importing xarray costs a job's start time
    import xarray as xr


def stable_mask(ds: xr.Dataset) -> xr.DataArray:
    """Boolean (v0, k_tilde, alpha0): the cell reached max_steps."""
    return ds.steps == int(ds.attrs["max_steps"])


def spacing(values) -> float:
    """Spacing of equidistant grid values (e.g. alpha0 [deg]): (last - first) / (n - 1).

    The one definition of the grid spacing (the alpha0 widths are cells times it): a
    store's and a recomputation's spacing both come from here.
    """
    v = np.asarray(values, dtype=float)
    return float((v[-1] - v[0]) / (v.size - 1))


def d_alpha(ds: xr.Dataset) -> float:
    """Grid spacing of alpha0 [deg] of a sweep."""
    return spacing(ds.alpha0.values)


def grid_row(values, k_tilde: float) -> int:
    """Index of the equidistant grid's node at ``k_tilde`` (e.g. a claim's k~ of Fig. 5).

    A coordinate written to a few decimals (41.2698 for the node 52*50/63 of the paper's
    64-point grid) names a node within 0.1 % of the grid spacing. Any other value raises
    ValueError: a claim is measured where the paper measured it, never at the nearest row.
    """
    v = np.asarray(values, dtype=float)
    j = int(np.argmin(np.abs(v - float(k_tilde))))
    if not abs(v[j] - float(k_tilde)) <= 1e-3 * spacing(v):
        raise ValueError(
            f"k_tilde = {k_tilde:g} is no node of the grid (nearest {v[j]:.6g}, node {j} of "
            f"{v.size}, spacing {spacing(v):.6g})"
        )
    return j


def alpha_widths(stable: np.ndarray, dalpha: float) -> tuple[int, int, float, float]:
    """alpha1, alpha2 of one (k_tilde x alpha0) map (spec §4).

    alpha1: number of alpha0 columns holding any stable cell, times dalpha;
    alpha2: the most stable cells in one k_tilde row, times dalpha.
    Returns (alpha1_cells, alpha2_cells, alpha1 [deg], alpha2 [deg]).
    """
    stable = np.asarray(stable, dtype=bool)
    a1 = int(stable.any(axis=0).sum())
    a2 = int(stable.sum(axis=1).max()) if stable.size else 0
    return a1, a2, a1 * dalpha, a2 * dalpha


def minimum_k_tilde(stable: np.ndarray, k_tilde: np.ndarray) -> tuple[int, float]:
    """Smallest k_tilde with any stable cell: (row index, value); (-1, nan) if none."""
    rows = np.flatnonzero(np.asarray(stable, dtype=bool).any(axis=1))
    if rows.size == 0:
        return -1, math.nan
    return int(rows[0]), float(k_tilde[rows[0]])


def speed_range(stable_row: np.ndarray, v0: np.ndarray) -> tuple[float, float, bool, int]:
    """Speed range of one k_tilde row over speeds (Fig. 5a).

    ``stable_row`` is boolean (v0, alpha0). Returns (lowest, highest, contiguous,
    number of speeds with a stable cell); (nan, nan, True, 0) when none.
    """
    has = np.asarray(stable_row, dtype=bool).any(axis=1)
    idx = np.flatnonzero(has)
    if idx.size == 0:
        return math.nan, math.nan, True, 0
    contiguous = bool(has[idx[0] : idx[-1] + 1].all())
    return float(v0[idx[0]]), float(v0[idx[-1]]), contiguous, int(idx.size)


def swept_bound(v, swept_min: float, swept_max: float, lower: bool) -> str | None:
    """Whether a speed [m/s] derived from a sweep of ``swept_min``..``swept_max`` m/s is a
    bound: "at most" for a lower end (``lower``: a lowest stable speed, a range's low end)
    at the sweep's bottom, since the leg may be stable slower; "at least" for an upper end
    at its top; else None (a value the sweep sees past, or NaN/None)."""
    if v is None or math.isnan(v):
        return None
    if lower:
        return "at most" if v == swept_min else None
    return "at least" if v == swept_max else None


def per_speed(ds: xr.Dataset) -> list[dict]:
    """One row per v0: stable cells, alpha1/alpha2 (cells and deg), minimum k_tilde."""
    st = stable_mask(ds).values
    da = d_alpha(ds)
    k = ds.k_tilde.values
    rows = []
    for i, v in enumerate(ds.v0.values):
        a1c, a2c, a1, a2 = alpha_widths(st[i], da)
        ki, kv = minimum_k_tilde(st[i], k)
        rows.append(
            {
                "v0": float(v),
                "stable_cells": int(st[i].sum()),
                "alpha1_cells": a1c,
                "alpha2_cells": a2c,
                "alpha1_deg": a1,
                "alpha2_deg": a2,
                "k_min_index": ki,
                "k_min": kv,
            }
        )
    return rows


def per_k_tilde(ds: xr.Dataset) -> list[dict]:
    """One row per k_tilde: the speed range with stable cells (Fig. 5a)."""
    st = stable_mask(ds).values
    v = ds.v0.values
    rows = []
    for j, kt in enumerate(ds.k_tilde.values):
        lo, hi, contiguous, n = speed_range(st[:, j, :], v)
        rows.append(
            {
                "k_index": j,
                "k_tilde": float(kt),
                "v_low": lo,
                "v_high": hi,
                "contiguous": contiguous,
                "n_speeds": n,
            }
        )
    return rows


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return "nan" if math.isnan(x) else repr(x)
    return str(x)


def write_csv(rows: list[dict], path: str | Path) -> Path:
    """Write rows as CSV with exact float repr (deterministic bytes)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(list(rows[0]))
        for r in rows:
            w.writerow([_fmt(r[c]) for c in rows[0]])
    return path


def read_csv(path: str | Path) -> list[dict]:
    """Read a metrics CSV back with numbers and booleans typed (other text stays text)."""

    def conv(s):
        if s in ("true", "false"):
            return s == "true"
        for typ in (int, float):
            try:
                return typ(s)
            except ValueError:
                pass
        return s

    with open(path, newline="") as fh:
        return [{k: conv(v) for k, v in r.items()} for r in csv.DictReader(fh)]

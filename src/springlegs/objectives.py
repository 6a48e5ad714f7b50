"""A leg's running measures as objectives of a search (docs/methods.md §9).

Each is one of the paper's own measures, computed from steps-to-fall cells of the leg's
sweep (``simulate.sweep_parameters``) by the same functions as the study's metrics
(``metrics``), on only the cells it needs, so that it equals what the full sweep's
metrics give (``tests/test_optimize.py`` runs the pipeline on a found design):

* ``speed_range`` [m/s]: highest minus lowest speed with a stable cell in the k_tilde
  row ``k_tilde`` (Fig. 5a; C1-C3); 0 when the row has none;
* ``highest_speed`` [m/s]: the highest swept speed with a stable cell anywhere on the
  grid (C4-C5, the design table's v_highest); 0 when there is none;
* ``stable_cells``: stable cells of the grid at speed ``v0`` (Fig. 6; C6, Q5).

Every objective is maximised. A cell's steps do not depend on which other cells are
computed with it (each is its own run), so computing a subset is exact. A value the sweep
censors is a lower bound (``leg_objectives`` names them): a highest speed at the sweep's top,
and a speed range whose row is stable at the sweep's top or bottom (the leg may be stable
faster or slower), as the design map writes them (``metrics.swept_bound``).
"""

from __future__ import annotations

import numpy as np

from . import metrics
from .simulate import Grid, Integrator, cells_at_speeds

#: the objectives, in the order they are reported
OBJECTIVES = ("speed_range", "highest_speed", "stable_cells")
#: unit of each objective (tables and figures)
UNITS = {"speed_range": "m/s", "highest_speed": "m/s", "stable_cells": "cells"}


def check_objectives(which) -> tuple[str, ...]:
    """``which`` as a tuple in the order of OBJECTIVES; ValueError naming an unknown one."""
    which = list(which)
    bad = [w for w in which if w not in OBJECTIVES]
    if bad or not which or len(set(which)) != len(which):
        raise ValueError(
            f"objectives must be distinct names among {', '.join(OBJECTIVES)}, got {which!r}"
        )
    return tuple(o for o in OBJECTIVES if o in which)


def leg_objectives(
    params: dict,
    speeds,
    k_tilde: float,
    v0: float,
    which=OBJECTIVES,
    threads: int | None = None,
) -> tuple[dict, tuple[str, ...]]:
    """The objectives ``which`` of the leg of sweep parameters ``params`` on the swept
    ``speeds`` [m/s] (ascending): the speed range in the row ``k_tilde`` (a grid node,
    ``metrics.grid_row``; for the highest speed alone, whose search starts from the nearest
    row's, any k_tilde), the highest stable speed, the stable cells at ``v0`` (one of
    ``speeds``). Returns objective -> value (floats; stable cells an int), and the
    objectives whose value is a lower bound, since the sweep censors it (in the order of
    OBJECTIVES)."""
    which = check_objectives(which)
    speeds = np.asarray(sorted(float(v) for v in speeds))
    grid = Grid(**params["grid"])
    k, alpha = grid.k_tilde, grid.alpha0
    integ = Integrator(**params["integrator"])
    leg_kw = {"max_compression": params["max_compression"], "spring": params.get("spring")}

    def stable(vs, ks):
        steps = cells_at_speeds(
            params["model"],
            params["beta0"],
            vs,
            ks,
            alpha,
            params["max_steps"],
            params["y0"],
            integ,
            threads=threads,
            **leg_kw,
        )[0]
        return steps == params["max_steps"]

    out, bounded = {}, set()
    lower = -1  # index into speeds of a speed known to have a stable cell
    if "speed_range" in which or "highest_speed" in which:
        # the speed range's row is a grid node; for the highest speed alone any row's
        # stable speeds bound it from below, so the nearest row serves
        j = (
            metrics.grid_row(k, k_tilde)
            if "speed_range" in which
            else int(np.argmin(np.abs(k - float(k_tilde))))
        )
        row = stable(speeds, k[[j]])[:, 0, :]
        lo, hi, _, n = metrics.speed_range(row, speeds)
        if "speed_range" in which:
            out["speed_range"] = float(hi - lo) if n else 0.0
            ends = [metrics.swept_bound(lo, speeds[0], speeds[-1], True),
                    metrics.swept_bound(hi, speeds[0], speeds[-1], False)]  # fmt: skip
            if n and any(ends):
                bounded.add("speed_range")
        if n:
            lower = int(np.flatnonzero(speeds == hi)[0])
    if "stable_cells" in which:
        if float(v0) not in speeds:
            raise ValueError(f"v0 = {v0:g} m/s is not among the swept speeds")
        cells = int(stable([float(v0)], k)[0].sum())
        out["stable_cells"] = cells
        if cells:
            lower = max(lower, int(np.flatnonzero(speeds == float(v0))[0]))
    if "highest_speed" in which:
        # from the top down to the first speed with a stable cell, above the lower bound
        out["highest_speed"] = float(speeds[lower]) if lower >= 0 else 0.0
        for i in range(speeds.size - 1, lower, -1):
            if stable([speeds[i]], k).any():
                out["highest_speed"] = float(speeds[i])
                break
        if metrics.swept_bound(out["highest_speed"] or None, speeds[0], speeds[-1], False):
            bounded.add("highest_speed")
    return {o: out[o] for o in which}, tuple(o for o in which if o in bounded)

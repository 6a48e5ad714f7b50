"""A config's whole study at two integrator tolerances, or two step counts: how many grid
cells differ.

    python tools/compare_tolerances.py            # default rtol against rtol 1e-13
    python tools/compare_tolerances.py --rtol 1e-10 --against 1e-12 --config config/smoke.yaml
    python tools/compare_tolerances.py --against 1e-11 --max-steps 100   # 50 steps against 100

Runs every configuration of the config (default config/config.yaml: five configurations,
1-100 m/s, 64x64) in process with its own grid, speeds, max_steps, y0 and max_compression,
changing only the integrator (about 10 s per tolerance at the default, 20 s at 1e-13, on
2 cores), and with ``--max-steps N`` the second run's steps counted (the stability horizon,
§2.3). Prints the cells whose outcome differs, per configuration: within the shorter
horizon, their steps or fall reason; beyond it, the cells stable at the shorter that fall
before the longer (with the speeds they are at). atol is rtol/10 throughout. Exit status 1
if any cell differs.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from springlegs import kernels
from springlegs.pipeline import config as cfg
from springlegs.simulate import Integrator, sweep_cells


def study(config: dict, rtol: float, max_steps: int | None = None) -> dict:
    """Per configuration ``(steps, fall, max_steps, v0)`` of every cell at rtol (atol =
    rtol/10), with the configuration's steps counted, or ``max_steps``."""
    out = {}
    for name, params, v in cfg.study_work(config):
        p = params if max_steps is None else dict(params, max_steps=max_steps)
        s, f = sweep_cells(p, v, Integrator(rtol, rtol / 10))
        out[name] = (s, f, p["max_steps"], np.asarray(v, dtype=float))
    return out


def differences(one: tuple, two: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell masks of two runs of one configuration (:func:`study`): steps or fall reason
    differing within the shorter horizon m (a cell that survived m steps counts as m);
    stable at m in both but falling before the longer horizon in one; their union."""
    s1, f1, m1, _ = one
    s2, f2, m2, _ = two
    m = min(m1, m2)
    c1, c2 = np.minimum(s1, m), np.minimum(s2, m)
    within = (c1 != c2) | ((c1 < m) & (f1 != f2))
    later = (c1 == m) & (c2 == m) & ((s1 < m1) | (s2 < m2))
    return within, later, within | later


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--config", default="config/config.yaml", help="the study (default config/config.yaml)"
    )
    ap.add_argument(
        "--rtol",
        type=float,
        default=kernels.RTOL,
        help=f"the first tolerance, atol rtol/10 (default {kernels.RTOL:g}, the study's)",
    )
    ap.add_argument(
        "--against", type=float, default=1e-13, help="the second tolerance (default 1e-13)"
    )
    ap.add_argument(
        "--max-steps",
        type=int,
        default=None,
        help="the second run's steps counted (default: the config's, as the first run's)",
    )
    a = ap.parse_args(argv)
    if a.max_steps is not None and a.max_steps < 1:
        ap.error(f"--max-steps must be at least 1, got {a.max_steps}")
    config = cfg.validate(cfg.load_yaml(a.config))
    one, two = study(config, a.rtol), study(config, a.against, a.max_steps)
    n_within = n_later = n_cells = total = 0
    lines = []
    for name, run in one.items():
        within, later, d = differences(run, two[name])
        n_within += int(within.sum())
        n_later += int(later.sum())
        n_cells += int(d.sum())
        total += d.size
        line = f"  {name}: {int(d.sum())}"
        if later.any():
            v = run[3][later.any(axis=(1, 2))]
            line += f" ({int(later.sum())} fall later, at {v.min():g}-{v.max():g} m/s)"
        lines.append(line)
    m1, m2 = ("/".join(sorted({str(run[2]) for run in r.values()})) for r in (one, two))
    horizons = "" if m1 == m2 else f", max_steps {m1} against {m2}"
    print(
        f"rtol {a.rtol:g} against {a.against:g}{horizons}: {n_cells} of {total} cells differ "
        f"(steps or fall reason within the shorter horizon {n_within}, stable there and "
        f"falling before the longer {n_later})"
    )
    print("\n".join(lines))
    return 1 if n_cells else 0


if __name__ == "__main__":
    sys.exit(main())

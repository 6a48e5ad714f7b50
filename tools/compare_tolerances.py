"""A config's whole study at two integrator tolerances: how many grid cells differ.

    python tools/compare_tolerances.py            # default rtol against rtol 1e-13
    python tools/compare_tolerances.py --rtol 1e-10 --against 1e-12 --config config/smoke.yaml

Runs every configuration of the config (default config/config.yaml: five configurations,
1-100 m/s, 64x64) in process with its own grid, speeds, max_steps, y0 and max_compression,
changing only the integrator (about 10 s per tolerance at the default, 20 s at 1e-13, on
2 cores). Prints the cells whose steps or fall reason differ, per configuration; atol is
rtol/10 throughout. Exit status 1 if any cell differs.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from springlegs import kernels
from springlegs.pipeline import config as cfg
from springlegs.simulate import Integrator, sweep_cells


def study(config: dict, rtol: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Steps and fall reasons of every configuration at rtol (atol = rtol/10)."""
    return {
        name: sweep_cells(params, v, Integrator(rtol, rtol / 10))
        for name, params, v in cfg.study_work(config)
    }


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
    a = ap.parse_args(argv)
    config = cfg.validate(cfg.load_yaml(a.config))
    one, two = study(config, a.rtol), study(config, a.against)
    n_steps = n_fall = n_cells = total = 0
    lines = []
    for name, (s1, f1) in one.items():
        s2, f2 = two[name]
        d = (s1 != s2) | (f1 != f2)
        n_steps += int((s1 != s2).sum())
        n_fall += int((f1 != f2).sum())
        n_cells += int(d.sum())
        total += d.size
        lines.append(f"  {name}: {int(d.sum())}")
    print(
        f"rtol {a.rtol:g} against {a.against:g}: {n_cells} of {total} cells differ "
        f"(steps {n_steps}, fall reason {n_fall})"
    )
    print("\n".join(lines))
    return 1 if n_cells else 0


if __name__ == "__main__":
    sys.exit(main())

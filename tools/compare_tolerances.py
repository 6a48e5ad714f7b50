"""Whole default study at two integrator tolerances: how many grid cells differ.

    python tools/compare_tolerances.py            # default rtol against rtol 1e-13
    python tools/compare_tolerances.py --rtol 1e-10 --against 1e-13

Runs the five configurations of config/config.yaml's study (1-92 m/s, 64x64) in process
(about 10 s per tolerance at the default, 20 s at 1e-13, on 2 cores) and prints the cells
whose steps or fall reason differ, per configuration. atol is rtol/10 throughout.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import springlegs as sl
from springlegs import kernels
from springlegs.simulate import cells_at_speeds

CONFIGS = [("slip", None), ("constant", 115.0), ("constant", 165.0), ("jcurve", 115.0),
           ("jcurve", 165.0)]


def study(rtol: float) -> tuple[np.ndarray, np.ndarray]:
    g = sl.Grid()
    speeds = np.arange(1.0, 93.0)
    out = [cells_at_speeds(m, b, speeds, g.k_tilde, g.alpha0,
                           integrator=sl.Integrator(rtol, rtol / 10)) for m, b in CONFIGS]
    return np.array([s for s, _ in out]), np.array([f for _, f in out])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rtol", type=float, default=kernels.RTOL)
    ap.add_argument("--against", type=float, default=1e-13)
    a = ap.parse_args(argv)
    s1, f1 = study(a.rtol)
    s2, f2 = study(a.against)
    diff = (s1 != s2) | (f1 != f2)
    print(f"rtol {a.rtol:g} against {a.against:g}: {int(diff.sum())} of {diff.size} cells "
          f"differ (steps {int((s1 != s2).sum())}, fall reason {int((f1 != f2).sum())})")
    for (m, b), d in zip(CONFIGS, diff, strict=True):
        print(f"  {m}{'' if b is None else f'-{b:g}'}: {int(d.sum())}")
    return 1 if diff.any() else 0


if __name__ == "__main__":
    sys.exit(main())

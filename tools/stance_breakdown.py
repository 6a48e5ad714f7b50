"""Where a stance's time goes (issue 28): counts from the kernels run as plain Python, and
costs of the compiled pieces, for one leg at one speed over a sample of its grid.

    python tools/stance_breakdown.py counts [--model jcurve --beta0 115 --v0 29]
    python tools/stance_breakdown.py costs  [--model jcurve --beta0 115 --v0 29]

``counts`` runs the kernels with ``SPRINGLEGS_NO_JIT=1`` (it sets it) and counts, per
stance: force evaluations (``equations.stance_derivs``) by phase (the accepted and
rejected integrator steps, event location, lift-off polishing, touchdown), integrator
steps accepted and rejected, and the event refinements. ``costs`` times the compiled
pieces: one force evaluation, one DOP853 step, one stance, one whole apex-to-apex step,
each in a compiled loop, min over rounds. The sample is every 8th k~ row and alpha0 column
of the study's 64 x 64 grid (64 cells), up to 50 steps each, as a sweep runs them.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections import Counter


def _args(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["counts", "costs"])
    ap.add_argument("--model", default="jcurve", choices=["slip", "constant", "jcurve"])
    ap.add_argument("--beta0", type=float, default=115.0)
    ap.add_argument("--v0", type=float, default=29.0)
    ap.add_argument("--every", type=int, default=8, help="sample every n-th row and column")
    return ap.parse_args(argv)


def _cells(every):
    from springlegs.simulate import Grid

    g = Grid()
    return [(k, a) for k in g.k_tilde[::every] for a in g.alpha0[::every]]


def counts(a) -> dict:
    os.environ["SPRINGLEGS_NO_JIT"] = "1"
    from springlegs import _dop853_step, equations, integrators, kernels, models, simulate

    c = Counter()
    phase = ["touchdown"]

    def wrap(mod, name, key=None, as_phase=None):
        f = getattr(mod, name)

        def g(*args, **kw):
            if key:
                c[key] += 1
            if as_phase:
                phase.append(as_phase)
            try:
                return f(*args, **kw)
            finally:
                if as_phase:
                    phase.pop()

        setattr(mod, name, g)

    def derivs(*args):
        c["evals." + phase[-1]] += 1
        return raw(*args)

    raw = equations.stance_derivs
    for mod in (equations, _dop853_step, kernels, integrators):
        if getattr(mod, "stance_derivs", None) is raw:
            mod.stance_derivs = derivs
    wrap(kernels, "stance", "stances", "touchdown")
    wrap(kernels, "rk_step_piece", "steps tried", "step")
    wrap(kernels, "shrink_rejected", "steps rejected")
    wrap(kernels, "_compression_crossing", None, "events")
    wrap(kernels, "_earliest_event", None, "events")
    wrap(kernels, "_refine_crossing", "event refinements", "events")
    wrap(kernels, "_liftoff", "lift-offs polished", "lift-off")
    fall = Counter()
    n_cells = 0
    for k, alpha in _cells(a.every):
        leg_kw = {} if a.model == "slip" else {"beta0": a.beta0}
        r = simulate.steps_to_fall(models.leg(a.model, k_tilde=k, **leg_kw), a.v0, alpha)
        fall[str(r.fall)] += 1
        n_cells += 1
    n = c["stances"]
    out = {"cells": n_cells, "stances": n, "falls": dict(fall)}
    for key in sorted(c):
        if key != "stances":
            out[key + " per stance"] = c[key] / n
    out["evals per stance"] = sum(v for k, v in c.items() if k.startswith("evals.")) / n
    return out


def costs(a) -> dict:
    import numpy as np

    from springlegs import _dop853_step, equations, kernels, models, simulate
    from springlegs._jit import jit

    cells = _cells(a.every)
    leg_kw = {} if a.model == "slip" else {"beta0": a.beta0}
    integ = simulate.Integrator().kernel()
    legs = [models.leg(a.model, k_tilde=k, **leg_kw).kernel_leg() for k, _ in cells]
    alphas = np.radians([al for _, al in cells])
    leg0 = legs[len(legs) // 2]

    @jit
    def many_derivs(n, leg):
        s = 0.0
        x, y = -0.3, 0.9
        for i in range(n):
            ax, ay, db = equations.stance_derivs(x + 1e-9 * i, y, 10.0, -1.0, 0.1, leg)
            s += ax + ay + db
        return s

    @jit
    def many_steps(n, leg, rtol, atol):
        s = 0.0
        a0 = equations.stance_point(-0.3, 0.95, 10.0, -1.0, 0.0, leg)
        for i in range(n):
            b, err = _dop853_step.dop853_step(a0, 1e-4 + 1e-12 * i, leg, rtol, atol)
            s += b.x + err
        return s

    @jit
    def all_stances(legs_y, legs_v, alpha, leg, integ):
        n = 0
        for i in range(alpha.size):
            l0 = leg.l0
            y_td = l0 * math.sin(alpha[i])
            vy = -math.sqrt(2.0 * leg.g * (legs_y - y_td)) if legs_y > y_td else -0.1
            r = kernels.stance(-l0 * math.cos(alpha[i]), y_td, legs_v, vy, leg, integ)
            n += r[0]
        return n

    def best(f, *args, rounds=5):
        f(*args)  # compile
        t = math.inf
        for _ in range(rounds):
            t0 = time.perf_counter()
            f(*args)
            t = min(t, time.perf_counter() - t0)
        return t

    n = 2_000_000
    out = {"force evaluation [ns]": best(many_derivs, n, leg0) / n * 1e9}
    m = 200_000
    out["DOP853 step [ns]"] = best(many_steps, m, leg0, 1e-11, 1e-12) / m * 1e9
    reps = np.repeat(alphas, 20)
    out["one stance from a 1 m apex [us]"] = (
        best(all_stances, 1.0, a.v0, reps, leg0, integ) / reps.size * 1e6
    )
    return out


def main(argv=None):
    a = _args(argv)
    res = counts(a) if a.mode == "counts" else costs(a)
    for k, v in res.items():
        print(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}")


if __name__ == "__main__":
    sys.exit(main())

"""Where a stance's time goes (issue 28): counts from the kernels run as plain Python, and
costs of the compiled pieces, for one leg at one speed over a sample of its grid.

    python tools/stance_breakdown.py counts [--model jcurve --beta0 115 --v0 29]
    python tools/stance_breakdown.py costs  [--model jcurve --beta0 115 --v0 29]
    python tools/stance_breakdown.py table  [...]   # both, as a row of BENCHMARKS.md's table

``counts`` runs the kernels with ``SPRINGLEGS_NO_JIT=1`` (it sets it) and counts, per
stance: force evaluations (``equations.stance_derivs``) by phase (the accepted and
rejected integrator steps, event location, lift-off polishing, touchdown), integrator
steps accepted and rejected, and the event refinements. ``costs`` times the compiled
pieces: one force evaluation, one DOP853 step, one stance, one whole apex-to-apex step,
each in a compiled loop, min over rounds. Both run the same cells: every ``--every``-th k~
row and alpha0 column of the study's 64 x 64 grid, up to 50 steps each without the early
exit (so that every stance is run), one thread.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections import Counter


def _args(argv):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("mode", choices=["counts", "costs", "table"], help="see above")
    ap.add_argument(
        "--model",
        default="jcurve",
        choices=["slip", "constant", "jcurve"],
        help="leg model (jcurve)",
    )
    ap.add_argument(
        "--beta0", type=float, default=115.0, help="knee angle [deg] (115; not for slip)"
    )
    ap.add_argument("--v0", type=float, default=29.0, help="speed at the first apex [m/s] (29)")
    ap.add_argument("--every", type=int, default=2, help="sample every n-th row and column (2)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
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
        leg = models.leg(a.model, k_tilde=k, **leg_kw)
        r = simulate.steps_to_fall(leg, a.v0, alpha, early_exit=False)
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
    from springlegs import _dop853_step, equations, integrators, models, simulate
    from springlegs._jit import jit

    leg_kw = {} if a.model == "slip" else {"beta0": a.beta0}
    leg0 = models.leg(a.model, k_tilde=25.0, **leg_kw).kernel_leg()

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
    def chained_derivs(n, leg):
        x = -0.3
        for _i in range(n):  # each evaluation waits for the last: its latency
            ax, ay, db = equations.stance_derivs(x, 0.9, 10.0, -1.0, 0.1, leg)
            x = -0.3 + 1e-12 * (ax + ay + db)
        return x

    @jit
    def many_controls(n, integ):
        h, h_prev, err_prev = 1e-4, 0.0, 1.0
        for i in range(n):  # each waits for the last, as the next step waits for h
            err = 0.3 + 1e-3 * (i % 7) + 1e-9 * h
            h, h_prev, err_prev = integrators.next_step(h, err, h_prev, err_prev, False, 1.0, integ)
            h = min(max(h, 1e-5), 1e-3)
        return h

    def best(f, *args, rounds=5):
        f(*args)  # compile
        t = math.inf
        for _ in range(rounds):
            t0 = time.perf_counter()
            f(*args)
            t = min(t, time.perf_counter() - t0)
        return t

    n = 2_000_000
    out = {"force evaluation, independent ones [ns]": best(many_derivs, n, leg0) / n * 1e9}
    out["force evaluation, each waiting for the last [ns]"] = (
        best(chained_derivs, n, leg0) / n * 1e9
    )
    m = 200_000
    out["DOP853 step [ns]"] = best(many_steps, m, leg0, 1e-11, 1e-12) / m * 1e9
    integ = simulate.Integrator().kernel()
    out["step control [ns]"] = best(many_controls, n, integ) / n * 1e9
    g = simulate.Grid()
    ks, als = g.k_tilde[:: a.every], g.alpha0[:: a.every]

    def grid(ks=ks, als=als):
        return simulate.cells_at_speed(
            a.model, None if a.model == "slip" else a.beta0, a.v0, ks, als,
            early_exit=False, threads=1,
        )  # fmt: skip

    # less the call's own cost (legs, arrays, the kernel's launch): one cell that falls
    # at its first apex (alpha0 = 90 deg: touchdown above the 1 m apex)
    t = best(grid) - best(grid, ks[:1], [90.0])
    steps, fall = grid()
    from springlegs.falls import Fall

    # a run whose apex is below touchdown has no stance
    stances = int(steps.sum() + ((fall != 0) & (fall != int(Fall.APEX_BELOW_TOUCHDOWN))).sum())
    out["stances (one thread, no early exit)"] = stances
    out["one stance, whole step (flight, stance, events) [us]"] = t / stances * 1e6
    return out


def table(a) -> str:
    """One Markdown row per model of where one stance's time goes (``counts`` in a child
    process, as plain Python, then ``costs``)."""
    import json
    import subprocess

    cmd = [sys.executable, __file__, "counts", "--model", a.model, "--beta0", str(a.beta0)]
    cmd += ["--v0", str(a.v0), "--every", str(a.every), "--json"]
    c = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    k = costs(a)
    total = k["one stance, whole step (flight, stance, events) [us]"] * 1e3  # ns
    step = k["DOP853 step [ns]"]
    lat = k["force evaluation, each waiting for the last [ns]"]
    tried = c["steps tried per stance"]
    rej = c["steps rejected per stance"]
    evals_steps = c["evals.step per stance"]
    liftoff = c["evals.lift-off per stance"] / 12.0 * step
    events = c.get("evals.events per stance", 0.0) / 12.0 * step
    parts = {
        "accepted steps": (tried - rej) * step,
        "rejected steps": rej * step,
        "lift-off polishing": liftoff,
        "event location": events,
        "step control": (tried - rej) * k["step control [ns]"],
    }
    rest = total - sum(parts.values())
    evals = evals_steps + c["evals.lift-off per stance"] + c.get("evals.events per stance", 0) + 1
    name = a.model if a.model == "slip" else f"{a.model} {a.beta0:g}"
    cells = ", ".join(f"{v:.0f} ns ({v / total:.0%})" for v in [*parts.values(), rest])
    return (
        f"| {name} | {total / 1e3:.2f} | {tried:.1f} ({rej:.2f} rejected) | "
        f"{evals:.0f} | {lat:.1f} ({k['force evaluation, independent ones [ns]']:.1f}) | "
        f"{step:.0f} | "
        f"{cells} |"
    )


def main(argv=None):
    a = _args(argv)
    if a.mode == "table":
        print(table(a))
        return 0
    res = counts(a) if a.mode == "counts" else costs(a)
    if a.json:
        import json

        print(json.dumps(res))
        return 0
    for k, v in res.items():
        print(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

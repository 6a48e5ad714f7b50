"""How far the steps-to-fall sweep could go faster with every cell kept (issue 28 §2):
measured upper bounds, each a lever the stance breakdown left
(``tools/stance_breakdown.py``; BENCHMARKS.md "What is left of the 1.6x").

    python tools/speed_bounds.py lanes [--widths 8 16 32 64 128]
    python tools/speed_bounds.py exit  [--every 1]
    python tools/speed_bounds.py start [--runs 3]
    python tools/speed_bounds.py threads [--runs 3 --every 1]

``lanes``: the DOP853 step of W cells at once, stage by stage over the lanes (each stage
one loop over W, the form numba's loop vectorizer takes), generated from the scalar step
``_dop853_step.dop853_step`` for the built-in J leg. It checks that each lane's end point
and error are bit for bit the scalar step's, then times both on the same W stance points
(ns per lane and step, three back-to-back rounds) and counts the packed (vector) square
roots in the machine code.

``exit``: where a sweep's time goes by steps, and what an earlier exit on a converged apex
would save. The J 115 sweep (5-92 m/s, 64 x 64) timed with max_steps 1, 2, 5, 10, 20 and 50
(a cell's first stances cost what they cost at 50), then every configuration of the
default study run without the early exit, every apex height kept: for each exit tolerance,
the stances its stable cells would run and the cells it would count as stable that fall
before step 50 (with ``--every n``, every n-th speed).

``start``: the whole-process sweep of one speed, by phase: interpreter and imports of
springlegs, xarray (pandas), zarr, numba's first cached kernel, the cells, the store.

``threads``: how well the parallel sweep shares its cells between the two cores. The J 115
sweep (5-92 m/s, 64 x 64; with ``--every n``, every n-th speed) as the parallel kernel's two
static shares (its scrambled cell order split in halves), each run alone on one thread, then
the parallel call on two threads, ``--runs`` rounds back to back. Checks that the two
shares together give every cell the parallel call gives, bit for bit; a parallel call much
slower than the longer share is time the cores did not give the sweep.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the stage variables of the generated scalar step and their rows in a lane workspace
_VAR = {"u": 0, "w": 1, "p": 2, "q": 3, "r": 4}
_STATE = ("x0", "y0", "u0", "w0", "b0", "ax0", "ay0", "db0")
_STAGES = 13
_ROW_H, _ROW_K = 8, 9
_ROW_END = 10 + 5 * _STAGES  # x1, y1, b1, err


def lane_step_source() -> str:
    """Source of ``step_lanes(T, L, m, dbeta30, g, rtol, atol)``: the scalar DOP853 step of
    ``_dop853_step.py`` for the built-in J leg, each stage a loop over the lanes (columns)
    of one workspace ``T[row, lane]``: rows 0-7 the stance point, 8 h [s], 9 the torque
    scale T [N m], then u, w, p, q, r of each stage, then x1, y1, dbeta1 and the error."""
    src = (ROOT / "src/springlegs/_dop853_step.py").read_text()
    body = src[src.index("def dop853_step(") : src.index("def dop853_step_piece(")]
    lines = [s.strip() for s in body.splitlines() if s.startswith("    ")]
    lines = lines[next(i for i, s in enumerate(lines) if s.startswith("x0, y0")) + 1 :]

    def sub(s):
        s = re.sub(
            r"\b([uwpqr])_(\d+)\b",
            lambda m: f"T[{10 + 5 * int(m.group(2)) + _VAR[m.group(1)]}, l]",
            s,
        )
        for i, name in enumerate(_STATE):
            s = re.sub(rf"\b{name}\b", f"T[{i}, l]", s)
        s = re.sub(r"\bh\b", f"T[{_ROW_H}, l]", s)
        for i, name in enumerate(("x1", "y1", "b1")):
            s = re.sub(rf"\b{name}\b", f"T[{_ROW_END + i}, l]", s)
        return s

    out = ["import math", "", "", "def step_lanes(T, L, m, dbeta30, g, rtol, atol):"]
    out.append("    n = T.shape[1]")
    stage = []
    k = 0
    while not lines[k].startswith("e5 = 0.0"):
        s = lines[k]
        k += 1
        m = re.match(r"p_(\d+), q_\d+, r_\d+ = stance_derivs\((.*), leg\)", s)
        if not m:
            stage.append(sub(s))
            continue
        j = int(m.group(1))
        args = ", ".join(sub(a.strip()) for a in m.group(2).split(","))
        # equations.stance_derivs_inlined for JCURVE, operation for operation
        out += ["    for l in range(n):"] + ["        " + c for c in stage]
        out += [
            f"        x, y, u, w, db = {args}",
            "        r2 = x * x + y * y",
            "        ll = math.sqrt(r2)",
            "        c = math.sqrt(1.0 - r2 * (0.25 / (L * L)))",
            "        inv = 1.0 / (ll * c)",
            "        xx = db * (1.0 / dbeta30)",
            f"        tau = T[{_ROW_K}, l] * (((((-16.0 * xx + 48.0) * xx - 11.0) * xx + 4.0)"
            " * xx) / 25.0)",
            "        s = tau * inv * (1.0 / (m * L))",
            f"        T[{10 + 5 * j + 2}, l] = s * x",
            f"        T[{10 + 5 * j + 3}, l] = s * y - g",
            f"        T[{10 + 5 * j + 4}, l] = -(x * u + y * w) * inv * (1.0 / L)",
        ]
        stage = []
    out.append("    for l in range(n):")
    for s in lines[k:]:
        if s.startswith("return"):
            break
        if s.startswith("err ="):
            out.append("            " + sub(s).replace("err =", f"T[{_ROW_END + 3}, l] ="))
        else:
            out.append("        " + sub(s))
    return "\n".join(out) + "\n"


def _lanes(widths):
    import numpy as np

    from springlegs import _jit, equations, simulate
    from springlegs._dop853_step import dop853_step

    njit = _jit.numba.njit  # numba, imported once springlegs has set its cache directory

    ns = {}
    exec(compile(lane_step_source(), "<lane step>", "exec"), ns)
    step_lanes = njit(error_model="numpy")(ns["step_lanes"])
    leg = simulate.leg("jcurve", 1.0, 115.0).kernel_leg()

    @njit(error_model="numpy")
    def scalar(T, leg, n):
        acc = 0.0
        for _ in range(n):
            for j in range(T.shape[1]):
                lg = equations.with_stiffness(leg, T[9, j])
                s0 = equations.StancePoint(
                    T[0, j], T[1, j], T[2, j], T[3, j], T[4, j], T[5, j], T[6, j], T[7, j]
                )
                acc += dop853_step(s0, T[8, j], lg, 1e-11, 1e-12)[1]
        return acc

    @njit(error_model="numpy")
    def lanes(T, L, m, d30, g, n):
        acc = 0.0
        for _ in range(n):
            step_lanes(T, L, m, d30, g, 1e-11, 1e-12)
            acc += T[-1, 0]
        return acc

    rng = np.random.default_rng(2026)
    identical = True
    print("| lanes W | scalar step [ns] | lane step [ns per lane] | ratio | bit-identical |")
    print("|---|---|---|---|---|")
    for w in widths:
        T = np.zeros((_ROW_END + 4, w))
        T[_ROW_K] = leg.stiffness * rng.uniform(10.0, 50.0, w)
        T[_ROW_H] = rng.uniform(5e-5, 2e-4, w)
        for j in range(w):  # touchdown-like points of the 29 m/s grid, slightly compressed
            a0 = np.radians(rng.uniform(40.0, 80.0))
            x, y = -leg.l0 * np.cos(a0), 0.98 * leg.l0 * np.sin(a0)
            lg = equations.with_stiffness(leg, T[_ROW_K, j])
            T[:8, j] = (
                x,
                y,
                29.0,
                -1.0,
                0.01,
                *equations.stance_derivs(x, y, 29.0, -1.0, 0.01, lg),
            )
        n = max(1, 400_000 // w)
        scalar(T, leg, 1)
        lanes(T, leg.L, leg.m, leg.dbeta30, leg.g, 1)
        t_s, t_l = [], []
        for _ in range(3):
            t = time.perf_counter()
            scalar(T, leg, n)
            t_s.append((time.perf_counter() - t) / n / w * 1e9)
            t = time.perf_counter()
            lanes(T, leg.L, leg.m, leg.dbeta30, leg.g, n)
            t_l.append((time.perf_counter() - t) / n / w * 1e9)
        same = True
        for j in range(w):
            lg = equations.with_stiffness(leg, T[_ROW_K, j])
            s1, err = dop853_step(equations.StancePoint(*T[:8, j]), T[_ROW_H, j], lg, 1e-11, 1e-12)
            last = 10 + 5 * (_STAGES - 1)
            got = (T[_ROW_END, j], T[_ROW_END + 1, j], T[last, j], T[last + 1, j])
            got += (T[_ROW_END + 2, j], T[last + 2, j], T[last + 3, j], T[last + 4, j])
            same &= bool(tuple(s1) == got and err == T[_ROW_END + 3, j])
        identical &= same
        print(f"| {w} | {min(t_s):.0f} | {min(t_l):.0f} | {min(t_s) / min(t_l):.2f} | {same} |")
    asm = next(iter(step_lanes.inspect_asm().values()))
    print(
        f"\nsquare roots in the lane step's machine code: {asm.count('vsqrtpd')} packed, "
        f"{asm.count('vsqrtsd')} scalar (26 in the source: 2 per stage)"
    )
    return identical


def _exit(every):
    import numpy as np

    from springlegs import kernels, simulate
    from springlegs.pipeline import config as pconfig

    grid = simulate.Grid()
    speeds = np.arange(5.0, 93.0)
    print("J 115, 5-92 m/s, 64 x 64, both cores (the sweep of issue 28's whole-process target):")
    print("| max_steps | seconds | cells surviving |\n|---|---|---|")
    simulate.cells_at_speeds("jcurve", 115.0, [29.0], grid.k_tilde[:2], grid.alpha0[:2])
    for ms in (1, 2, 5, 10, 20, 50):
        t = time.perf_counter()
        s, _f = simulate.cells_at_speeds(
            "jcurve", 115.0, speeds, grid.k_tilde, grid.alpha0, max_steps=ms
        )
        print(f"| {ms} | {time.perf_counter() - t:.2f} | {int((s == ms).sum())} |")

    runs = []
    cfg = pconfig.load_yaml(ROOT / "config/config.yaml")
    for name, p, speeds_of in pconfig.study_work(cfg):  # each configuration's sweep
        g = simulate.Grid(**p["grid"])
        integ = simulate.Integrator(**p["integrator"]).kernel()
        leg_kw = {"max_compression": p["max_compression"], "spring": p.get("spring")}
        unit = simulate.leg(p["model"], 1.0, p["beta0"], **leg_kw).kernel_leg()
        apex = np.empty(p["max_steps"] + 1)
        for v in speeds_of[::every]:
            for k in g.k_tilde:
                kl = kernels.with_stiffness(unit, unit.stiffness * k)
                for a in np.radians(g.alpha0):
                    n = kernels.steps_to_fall(
                        p["y0"], float(v), a, kl, integ, p["max_steps"], False, apex
                    )[0]
                    if n >= 2:
                        runs.append(apex.copy())
        print(f"{name}: {len(runs)} cells with two or more steps so far", file=sys.stderr)
    A = np.array(runs)
    n_steps = A.shape[1] - 1
    stable = ~np.isnan(A[:, -1])
    D = np.abs(np.diff(A, axis=1))  # D[:, i - 1]: |y_i - y_i-1|
    full = n_steps * int(stable.sum())
    print(
        f"\nDefault study (every {every} speed(s)), no early exit: {int(stable.sum())} stable "
        f"cells, {full} stances in them."
    )
    print(
        f"| exit when the apex repeats within [m] | stable cells' stances | of all {n_steps} | "
        "median exit step | cells counted stable that fall |"
    )
    print("|---|---|---|---|---|")
    for tol in (1e-12, 1e-10, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4):
        hit = D <= tol
        run = np.where(hit.any(1), hit.argmax(1) + 1, n_steps)  # stances run, with this exit
        wrong = int(((~stable) & hit.any(1)).sum())
        print(
            f"| {tol:g} | {int(run[stable].sum())} | {run[stable].sum() / full:.2f} | "
            f"{np.median(run[stable]):.0f} | {wrong} |"
        )


_START = r"""
import sys, time
t0 = time.perf_counter()
import springlegs.cli
if sys.argv[2] == "freeze":
    springlegs._jit.end_without_final_collection()
t1 = time.perf_counter()
import xarray
t2 = time.perf_counter()
import zarr
t3 = time.perf_counter()
import numpy as np
from springlegs import simulate, store
leg = simulate.leg("jcurve", 1.0, 115.0)
leg.kernel_leg()
simulate.cells_at_speeds("jcurve", 115.0, [29.0], [1.0], [60.0])
t4 = time.perf_counter()
g = simulate.Grid()
simulate.cells_at_speeds("jcurve", 115.0, [29.0], g.k_tilde, g.alpha0)
t5 = time.perf_counter()
store.write_store(store.sweep("jcurve", 115.0, [29.0], progress=False), sys.argv[1])
t6 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5)
"""


def _start(runs):
    import tempfile

    names = (
        "import springlegs.cli (numba)",
        "import xarray (pandas)",
        "import zarr",
        "numba's first cached kernel",
        "the 64 x 64 cells at 29 m/s",
        "store.sweep again (cells and store)",
    )
    rows = {"collect": [], "freeze": []}
    with tempfile.TemporaryDirectory() as d:
        for _ in range(runs):
            for how, r in rows.items():  # back to back
                t = time.perf_counter()
                out = subprocess.run(
                    [sys.executable, "-c", _START, f"{d}/s.zarr", how],
                    capture_output=True,
                    text=True,
                    check=True,
                ).stdout.split()
                r.append([float(x) for x in out] + [time.perf_counter() - t])
    print("| phase | seconds (min of runs) |\n|---|---|")
    for i, name in enumerate(names):
        print(f"| {name} | {min(r[i] for r in rows['collect']):.2f} |")
    for how, what in (("collect", "with"), ("freeze", "without")):
        whole = min(r[-1] for r in rows[how])
        rest = whole - min(sum(r[:-1]) for r in rows[how])
        print(
            f"| the whole process, {what} the final collection | {whole:.2f} "
            f"(start and exit: {rest:.2f}) |"
        )


def _halves(n):
    """numba's static schedule of n iterations on two threads: two contiguous halves"""
    return ((0, n // 2), (n // 2, n))


def _threads(runs, every, split=_halves):
    import math

    import numpy as np

    from springlegs import _jit, kernels, simulate

    njit = _jit.numba.njit  # numba, imported once springlegs has set its cache directory

    @njit
    def share(lo, hi, y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out):
        """cells lo..hi-1 of the parallel kernel's scrambled order, on this thread"""
        ncell = v0s.shape[0] * k_tildes.shape[0] * alpha0s.shape[0]
        stride = kernels.scramble_stride(ncell)
        for cc in range(lo, hi):
            c = (cc * stride) % ncell
            kernels._grid_cell(
                c, y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out
            )

    g = simulate.Grid()
    speeds = np.arange(5.0, 93.0)[::every]
    shape = (speeds.size, g.n_k, g.n_alpha)
    steps, fall = np.zeros(shape, np.int16), np.zeros(shape, np.int8)
    leg = simulate.leg("jcurve", 1.0, 115.0).kernel_leg()
    integ = simulate.Integrator().kernel()
    args = (simulate.Y0, speeds, np.radians(g.alpha0), leg, g.k_tilde, integ)
    args += (simulate.MAX_STEPS, True, (steps, fall, np.empty((0, 0, 0, 2))))
    n = math.prod(shape)
    halves = split(n)
    share(0, 1, *args)
    simulate.cells_at_speeds("jcurve", 115.0, [29.0], g.k_tilde[:2], g.alpha0[:2], threads=2)
    print(f"J 115, {speeds.size} speeds of 5-92 m/s, 64 x 64:")
    print("| round | first share, one thread [s] | second share [s] | both, two threads [s] "
          "| two threads / the longer share |\n|---|---|---|---|---|")  # fmt: skip
    same = True
    for r in range(runs):
        ts = []
        for lo, hi in halves:
            t = time.perf_counter()
            share(lo, hi, *args)
            ts.append(time.perf_counter() - t)
        t = time.perf_counter()
        s2, f2 = simulate.cells_at_speeds("jcurve", 115.0, speeds, g.k_tilde, g.alpha0, threads=2)
        both = time.perf_counter() - t
        same &= bool(np.array_equal(s2, steps) and np.array_equal(f2, fall))
        print(f"| {r + 1} | {ts[0]:.2f} | {ts[1]:.2f} | {both:.2f} | {both / max(ts):.2f} |")
    print(f"the two shares give the parallel call's cells: {same}")
    return same


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("mode", choices=["lanes", "exit", "start", "threads"], help="see above")
    ap.add_argument(
        "--widths",
        type=int,
        nargs="+",
        default=[8, 16, 32, 64, 128],
        help="lanes: the lane counts W timed (8 16 32 64 128)",
    )
    ap.add_argument("--every", type=int, default=1, help="exit, threads: every n-th speed (1)")
    ap.add_argument(
        "--runs", type=int, default=3, help="start: processes timed; threads: rounds (3)"
    )
    a = ap.parse_args(argv)
    if a.mode == "lanes":
        if not _lanes(a.widths):
            sys.exit("the lane step is not bit for bit the scalar DOP853 step")
    elif a.mode == "exit":
        _exit(a.every)
    elif a.mode == "threads":
        if not _threads(a.runs, a.every):
            sys.exit("the two shares do not give the parallel call's cells")
    else:
        _start(a.runs)


if __name__ == "__main__":
    main()

"""Command line: ``springlegs {point,force,returnmap,sweep}``.

Every subcommand prints a readable summary by default and one JSON object with
``--json``. Bad input exits with status 2 and one line naming the option, before
any work; the library's checks (which name their parameter) are translated to the
option that sets it.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from . import __version__, _jit
from .errors import ParameterError
from .models import MAX_COMPRESSION, MODELS
from .returnmap import N_Y, Y_SPAN
from .simulate import MAX_STEPS, Y0, Grid, Integrator


class _Parser(argparse.ArgumentParser):
    """One line on error; ``options``: each option by its destination (the library's
    parameter name), so that a :class:`ParameterError` names the option a user typed."""

    def __init__(self, *args, **kwargs):
        self.options: dict[str, argparse.Action] = {}
        self.commands: dict[str, _Parser] = {}
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        return self.record(super().add_argument(*args, **kwargs))

    def record(self, action: argparse.Action) -> argparse.Action:
        if action.option_strings:
            self.options[action.dest] = action
        return action

    def error(self, message):  # one line, status 2, no usage dump or traceback
        sys.stderr.write(f"springlegs: error: {message}\n")
        sys.exit(2)


def _number(kind, integer=False):
    """An argparse type that parses ``kind`` (a float, or an integer). The bounds are the
    library's own checks (LegModel, Grid, Integrator, the simulate and returnmap calls):
    their messages name the parameter, and :func:`_as_option_error` names the option."""

    def parse(text):
        try:
            return int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}") from None

    return parse


_BETA0 = _number("an angle [deg]")
_SPEED = _number("a speed [m/s]")
_KT = _number("a dimensionless stiffness")
_ALPHA = _number("an angle [deg]")
_FRACTION = _number("a fraction")
_TOL = _number("a tolerance")
_STEPS = _number("an integer", integer=True)
_THREADS = _number("an integer", integer=True)
_GRIDN = _number("an integer", integer=True)
_NONNEG = _number("a number")
_POS = _number("a number")


def _add_leg(p, k_tilde=True):
    p.add_argument("--model", required=True, choices=MODELS, help="leg model")
    p.add_argument(
        "--beta0",
        type=_BETA0,
        default=None,
        metavar="DEG",
        help="nominal knee angle [deg] (two-segment legs; default 115; SLIP has no knee)",
    )
    if k_tilde:
        p.add_argument(
            "--k-tilde",
            type=_KT,
            required=True,
            metavar="K",
            help="dimensionless reference stiffness k~10%%",
        )
    p.add_argument(
        "--max-compression",
        type=_FRACTION,
        default=MAX_COMPRESSION,
        metavar="X",
        help=f"fall bound on the compression dl/l0 (default {MAX_COMPRESSION:g})",
    )
    p.add_argument(
        "--spring-points",
        default=None,
        metavar="'X,Y X,Y ...'",
        help="the spring curve as data: normalised elongation,force points from 0,0 "
        "through 1,1 (x: elongation over that at 30%% compression; y: force over the force "
        "at x = 1); the knee spring of --model segmented, or the leg spring of --model slip",
    )
    p.add_argument(
        "--interpolation",
        choices=("polynomial", "pchip"),
        default=None,
        help="through the spring points: the unique polynomial (as the paper's J curve, "
        "eq. 7-8) or a monotone cubic (default polynomial; only with --spring-points)",
    )


def _add_integ(p):
    d = Integrator()
    p.add_argument(
        "--rtol",
        type=_TOL,
        default=None,
        help=f"relative tolerance of the stance integrator, DOP853 (default {d.rtol:g})",
    )
    p.add_argument(
        "--atol",
        type=_TOL,
        default=None,
        help=f"absolute tolerance of the stance integrator (default {d.atol:g})",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="springlegs", description="SLIP and two-segment spring-leg running models")
    ap.add_argument("--version", action="version", version=f"springlegs {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("point", help="steps-to-fall of one (k_tilde, alpha0) at v0")
    ap.commands["point"] = p
    _add_leg(p)
    p.add_argument(
        "--v0",
        type=_SPEED,
        required=True,
        metavar="M/S",
        help="horizontal speed at the first apex [m/s]",
    )
    p.add_argument(
        "--alpha0",
        type=_ALPHA,
        required=True,
        metavar="DEG",
        help="angle of attack from the horizontal [deg]",
    )
    p.add_argument(
        "--max-steps",
        type=_STEPS,
        default=MAX_STEPS,
        metavar="N",
        help=f"apex-to-apex steps run; a point that runs them all is stable (default {MAX_STEPS})",
    )
    p.add_argument(
        "--y0", type=_POS, default=Y0, metavar="M", help=f"first apex height [m] (default {Y0:g})"
    )
    _add_integ(p)

    p = sub.add_parser("force", help="virtual-leg force at a compression dl/l0")
    ap.commands["force"] = p
    _add_leg(p)
    p.add_argument(
        "--compression",
        type=_number("a compression dl/l0"),
        required=True,
        metavar="X",
        help="leg compression dl/l0 [1] (0.1: the force F10%% the stiffness is normalised at)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("returnmap", help="apex return map at fixed energy and its fixed points")
    ap.commands["returnmap"] = p
    _add_leg(p)
    p.add_argument(
        "--alpha0",
        type=_ALPHA,
        required=True,
        metavar="DEG",
        help="angle of attack from the horizontal [deg]",
    )
    e = p.add_mutually_exclusive_group(required=True)
    p.record(
        e.add_argument(
            "--v0",
            type=_SPEED,
            metavar="M/S",
            help=f"the map's energy as that of an apex at {Y0:g} m with this speed [m/s]",
        )
    )
    p.record(e.add_argument("--energy", type=_POS, metavar="J", help="the map's energy [J]"))
    p.add_argument(
        "--n",
        type=_number("an integer", integer=True),
        default=N_Y,
        metavar="N",
        help=f"apex heights on the map, evenly spaced (default {N_Y})",
    )
    p.add_argument(
        "--y-min",
        type=_NONNEG,
        default=None,
        metavar="M",
        help="lowest apex height of the map [m] (default: the touchdown height l0 sin(alpha0))",
    )
    p.add_argument(
        "--y-max",
        type=_POS,
        default=None,
        metavar="M",
        help=f"highest apex height of the map [m] (default: {Y_SPAN:g} l0 above y-min, at "
        "most the height where the apex has no speed left)",
    )
    _add_integ(p)

    p = sub.add_parser("sweep", help="steps-to-fall grids at several speeds -> zarr store")
    ap.commands["sweep"] = p
    _add_leg(p, k_tilde=False)
    p.add_argument(
        "--v0",
        type=_SPEED,
        nargs="+",
        required=True,
        metavar="M/S",
        help="horizontal speeds at the first apex [m/s], one grid each",
    )
    p.add_argument("--out", required=True, metavar="PATH.zarr", help="output zarr store")
    g = Grid()  # the paper's grid: the defaults
    p.add_argument(
        "--n-k", type=_GRIDN, default=g.n_k, metavar="N", help=f"k_tilde grid points ({g.n_k})"
    )
    p.add_argument(
        "--n-alpha",
        type=_GRIDN,
        default=g.n_alpha,
        metavar="N",
        help=f"alpha0 grid points ({g.n_alpha})",
    )
    p.add_argument(
        "--k-min", type=_NONNEG, default=g.k_min, metavar="K", help=f"lowest k_tilde ({g.k_min:g})"
    )
    p.add_argument(
        "--k-max", type=_POS, default=g.k_max, metavar="K", help=f"highest k_tilde ({g.k_max:g})"
    )
    p.add_argument(
        "--alpha-min",
        type=_ALPHA,
        default=g.alpha_min,
        metavar="DEG",
        help=f"lowest alpha0 [deg] ({g.alpha_min:g})",
    )
    p.add_argument(
        "--alpha-max",
        type=_ALPHA,
        default=g.alpha_max,
        metavar="DEG",
        help=f"highest alpha0 [deg] ({g.alpha_max:g})",
    )
    p.add_argument(
        "--max-steps",
        type=_STEPS,
        default=MAX_STEPS,
        metavar="N",
        help=f"apex-to-apex steps run; a cell that runs them all is stable ({MAX_STEPS})",
    )
    p.add_argument(
        "--threads", type=_THREADS, default=None, metavar="N", help="numba threads (all cores)"
    )
    p.add_argument(
        "--force", action="store_true", help="replace the store at --out if there is one"
    )
    p.add_argument("--no-progress", action="store_true", help="never show a progress bar")
    p.add_argument(
        "--no-early-exit",
        action="store_true",
        help="run every step even when the apex height has converged",
    )
    _add_integ(p)
    return ap


def _integrator(a):
    from .simulate import Integrator

    kw = {k: getattr(a, k) for k in ("rtol", "atol") if getattr(a, k, None) is not None}
    return Integrator(**kw)


def _leg(a):
    """The leg the options describe (a data-defined spring when --spring-points is given)."""
    from .models import leg

    return leg(a.model, a.k_tilde, a.beta0, spring=_spring(a), max_compression=a.max_compression)


def _spring(a):
    from .springs import Spring, parse_points

    if a.spring_points is None:
        if a.interpolation is not None:
            raise ParameterError(
                "interpolation", "has no points to interpolate: give --spring-points", sep=": "
            )
        return None
    return Spring(parse_points(a.spring_points), a.interpolation or "polynomial")


def _cmd_point(a) -> dict:
    from .simulate import steps_to_fall

    m = _leg(a)
    r = steps_to_fall(m, a.v0, a.alpha0, a.max_steps, a.y0, _integrator(a))
    return {
        "steps": r.steps,
        "fall": None if r.fall == 0 else r.fall.name,
        "apex_heights": [float(y) for y in r.apex_heights],
    }


def _cmd_force(a) -> dict:
    m = _leg(a)
    return {"force": float(m.force(a.compression)), "force_10": m.force_10}


def _cmd_returnmap(a) -> dict:
    from .returnmap import energy_of, fall_counts, return_map

    m = _leg(a)
    energy = a.energy if a.energy is not None else energy_of(m, a.v0)
    rm = return_map(m, a.alpha0, energy, a.y_min, a.y_max, a.n, _integrator(a))
    return {
        "energy": energy,
        "alpha0": a.alpha0,
        "y_range": [float(rm.y[0]), float(rm.y[-1])],
        "fixed_points": [fp.as_dict() for fp in rm.fixed_points],
        "falls": fall_counts(rm.fall),
    }


def _check_out(path: str, force: bool) -> None:
    """Refuse an --out that cannot or must not be written, before any work."""
    from .store import is_store

    p = Path(path)
    if p.exists() or p.is_symlink():
        if not is_store(p):
            raise ParameterError(
                "out", f"{path} exists and is not a zarr store; not replacing it", sep=": "
            )
        if not force:
            raise ParameterError("out", f"{path} exists; pass --force to replace it", sep=": ")
    parent = p.parent
    if not parent.is_dir():
        raise ParameterError("out", f"the directory {str(parent)!r} does not exist", sep=": ")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ParameterError("out", f"the directory {str(parent)!r} is not writable", sep=": ")


def _cmd_sweep(a) -> dict:
    from .simulate import Grid
    from .store import sweep, write_store

    _check_out(a.out, a.force)
    grid = Grid(a.k_min, a.k_max, a.n_k, a.alpha_min, a.alpha_max, a.n_alpha)
    ds = sweep(
        a.model,
        a.beta0,
        a.v0,
        grid,
        a.max_steps,
        integrator=_integrator(a),
        max_compression=a.max_compression,
        threads=a.threads,
        progress=False if a.no_progress else None,
        early_exit=not a.no_early_exit,
        spring=_spring(a),
    )
    write_store(ds, a.out)
    stable = (ds.steps == a.max_steps).sum(("k_tilde", "alpha0")).values
    return {
        "out": a.out,
        "v0": [float(v) for v in ds.v0.values],
        "stable_cells": [int(s) for s in stable],
    }


def _human(cmd, r) -> str:
    if cmd == "point":
        fall = r["fall"] or "none (ran all steps)"
        ys = ", ".join(f"{y:.4f}" for y in r["apex_heights"][:6])
        more = " ..." if len(r["apex_heights"]) > 6 else ""
        return f"steps: {r['steps']}\nfall: {fall}\napex heights [m]: {ys}{more}"
    if cmd == "force":
        return f"force: {r['force']:.6g} N  (F10% = {r['force_10']:.6g} N)"
    if cmd == "returnmap":
        lines = [
            f"energy: {r['energy']:.1f} J, alpha0: {r['alpha0']} deg, "
            f"y in [{r['y_range'][0]:.4f}, {r['y_range'][1]:.4f}] m"
        ]
        if not r["fixed_points"]:
            lines.append("no fixed point in this range")
        for fp in r["fixed_points"]:
            lines.append(
                f"fixed point y* = {fp['y']:.6f} m, slope s = {fp['slope']:.4f}, "
                f"stable (|s|<1): {fp['stable']}, stable (paper, s<1): "
                f"{fp['stable_paper']}"
            )
        return "\n".join(lines)
    return "\n".join(
        [f"wrote {r['out']}"]
        + [
            f"v0 = {v:g} m/s: {s} stable cells"
            for v, s in zip(r["v0"], r["stable_cells"], strict=True)
        ]
    )


def main(argv=None) -> int:
    _jit.end_without_final_collection()
    ap = build_parser()
    a = ap.parse_args(argv)
    cmd = {
        "point": _cmd_point,
        "force": _cmd_force,
        "returnmap": _cmd_returnmap,
        "sweep": _cmd_sweep,
    }[a.command]
    try:
        r = cmd(a)
    except ParameterError as e:  # library validation (names the parameter)
        ap.error(_as_option_error(ap.commands[a.command], e))
    text = json.dumps(r) if getattr(a, "json", False) else _human(a.command, r)
    try:
        print(text, flush=True)
    except BrokenPipeError:  # e.g. `springlegs ... --json | head`: the reader has gone
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the final flush does not fail
        return 141  # 128 + SIGPIPE, as a Unix tool killed by the closed pipe
    return 0


#: library parameter names that no single option sets
_LIBRARY_NAMES = {"grid": "--v0 / --n-k / --n-alpha"}


def _as_option_error(parser: _Parser, e: ParameterError) -> str:
    """'y_max must be ...' -> 'argument --y-max: must be ...' (the option a user typed)."""
    option = parser.options.get(e.name)
    flag = option.option_strings[0] if option else _LIBRARY_NAMES.get(e.name)
    return f"argument {flag}: {e.message}" if flag else str(e)


if __name__ == "__main__":
    sys.exit(main())

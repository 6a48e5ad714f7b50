"""A data-defined spring's curve, one piece per integrator step (compiled).

A pchip curve is only C1 at its breakpoints, and a DOP853 step across one loses its
order (its error estimate then rejects it, again and again). So ``kernels.stance``
evaluates the force of each step on one piece of the curve (``equations.with_piece``),
continued past the piece's ends, and ends the step where the spring coordinate x leaves
the piece; the next step goes on on the piece entered. This module finds that exit:

* :func:`piece_exit`: whether a step's end lies beyond its piece, and through which end;
* :func:`dense_exit`: the exit time and state on the DOP853 step's dense output (scipy's
  7th-order interpolant, three more force evaluations; ``_dop853_step.dop853_step_piece``
  calls it), so that no step is thrown away;
* :func:`dense_state`: that interpolant at a fraction of the step.

A KernelLeg's law is smooth and never gets here.
"""

from __future__ import annotations

import math

from ._jit import jit
from .equations import (
    StancePoint,
    State,
    curve_on_piece,
    hermite,
    piece_bounds,
    piece_of,
    spring_coordinate,
    spring_rate,
    stance_derivs,
)


@jit(inline="always")
def piece_exit(leg, b):
    """``(left, up, x_end, next_piece)`` of a step on ``leg``'s piece ending at stance
    point ``b``: whether x ends beyond the piece, upwards, the x of the end it left by,
    and the piece beyond that end."""
    lo, hi = piece_bounds(leg, leg.piece)
    xb = spring_coordinate(leg, b)
    up = xb > hi
    return up or xb < lo, up, hi if up else lo, leg.piece + 1 if up else leg.piece - 1


@jit(inline="always")
def dense_state(a, F, theta):
    """The state (x, y, vx, vy, dbeta) at the fraction ``theta`` in [0, 1] of a DOP853
    step from stance point ``a`` with dense output coefficients ``F`` (F0..F6, each a
    5-tuple; scipy's ``Dop853DenseOutput``)."""
    q = 1.0 - theta
    return State(
        a.x + _dense_sum(F, 0, theta, q),
        a.y + _dense_sum(F, 1, theta, q),
        a.vx + _dense_sum(F, 2, theta, q),
        a.vy + _dense_sum(F, 3, theta, q),
        a.dbeta + _dense_sum(F, 4, theta, q),
    )


@jit(inline="always")
def _dense_sum(F, i, theta, q):
    v = F[6][i] * theta
    v = (v + F[5][i]) * q
    v = (v + F[4][i]) * theta
    v = (v + F[3][i]) * q
    v = (v + F[2][i]) * theta
    v = (v + F[1][i]) * q
    return (v + F[0][i]) * theta


@jit(inline="always")
def _dense_g(leg, a, F, theta, sg, xe):
    """sg (x - xe) at the fraction ``theta`` of the step."""
    return sg * (spring_coordinate(leg, dense_state(a, F, theta)) - xe)


@jit
def dense_exit(leg, a, b, h, F, up, xe, nxt):
    """Where the accepted DOP853 step from ``a`` to ``b`` (size h [s], dense output F)
    leaves ``leg``'s piece through its end at x = xe (upwards when ``up``):
    ``(b_s, s, nxt)``, the stance point there (its derivatives on piece ``nxt``), the
    time s [s] into the step and the piece entered.

    The root of x - xe on the interpolant, to ~1e-15 of the step: a first estimate from
    the cubic Hermite interpolant of x and x' at the step's ends (one Newton step from the
    secant), then secant steps kept inside the bracket: fewer evaluations of the
    interpolant per exit than the Illinois method from [0, 1] (BENCHMARKS.md). A step
    that starts on the end it leaves by (it entered there and turned back) and never
    comes back onto the piece is not cut (s = inf): it goes on on the piece holding its
    end.
    """
    sg = 1.0 if up else -1.0  # g = sg (x - xe): < 0 on the piece, >= 0 beyond its end
    tl = 0.0
    gl = sg * (spring_coordinate(leg, a) - xe)
    th = 1.0
    gh = sg * (spring_coordinate(leg, b) - xe)
    if gl < 0.0:
        # the secant start, then one Newton step on the cubic Hermite interpolant of x
        # (its full root, by hermite_root's six Newton steps, cost more than it saved)
        dl = sg * spring_rate(leg, a) * h
        dh = sg * spring_rate(leg, b) * h
        t0 = -gl / (gh - gl)
        val, slope = hermite(gl, dl, gh, dh, 1.0, t0)
        if slope > 0.0:
            t0 = min(max(t0 - val / slope, 0.0), 1.0)
            slope = hermite(gl, dl, gh, dh, 1.0, t0)[1]
        else:
            slope = gh - gl
    else:
        k = 0
        while gl >= 0.0:  # the first sampled point back on the piece brackets the exit
            k += 1
            if k == 8:
                return b, math.inf, piece_of(leg, spring_coordinate(leg, b))
            tl = k / 8.0
            gl = _dense_g(leg, a, F, tl, sg, xe)
        t0 = (tl * gh - th * gl) / (gh - gl)
        slope = (gh - gl) / (th - tl)
    g0 = _dense_g(leg, a, F, t0, sg, xe)
    for _it in range(60):
        if g0 >= 0.0:
            th, gh = t0, g0
        else:
            tl, gl = t0, g0
        if g0 == 0.0:
            break
        t = t0 - g0 / slope if slope != 0.0 else math.nan
        if not tl < t < th:  # the secant left the bracket: the bracket's own secant
            t = (tl * gh - th * gl) / (gh - gl)
            if not tl < t < th:
                t = 0.5 * (tl + th)
        if abs(t - t0) <= 1e-15 or th - tl <= 1e-15:  # the root to ~1e-15 of the step
            t0 = t
            break
        g = _dense_g(leg, a, F, t, sg, xe)
        slope = (g - g0) / (t - t0)
        t0, g0 = t, g
    xs, ys, us, ws, bs = dense_state(a, F, t0)
    p, q, r = stance_derivs(xs, ys, us, ws, bs, curve_on_piece(leg, nxt))
    return StancePoint(xs, ys, us, ws, bs, p, q, r), t0 * h, nxt

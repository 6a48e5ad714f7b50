"""The stance integrators: one record type per method, and their steps (compiled).

The kernels take the integrator as a record and call :func:`rk_step`,
:func:`first_step`, :func:`max_step`, :func:`next_step` and :func:`shrink_rejected`;
each is compiled per record type (numba ``overload``), so a kernel compiled for
DOP853 contains no other method and the default study pays nothing for the others.

* ``Dop853(rtol, atol)``: the default. Dormand-Prince 8(5,3) (generated step,
  ``_dop853_step.py``), scipy's error norm, a predictive (Gustafsson) step controller.
* ``Dp54(rtol, atol)``: Dormand-Prince 5(4) as MATLAB's ``ode45`` runs it (a 2016 MATLAB
  user's integrator; defaults RelTol 1e-3, AbsTol 1e-6): ode45's error norm (largest
  component of |err| / max(|y_start|, |y_end|, AbsTol/RelTol), over the five states,
  the knee flexion included: a MATLAB user computing the knee angle from the leg length
  gets its error from the positions'), accepted when at most RelTol; after an accepted
  step h / max(0.2, 1.25 (err/RelTol)^(1/5)), no growth right after a rejection; a first
  rejection shrinks by max(0.1, 0.8 (RelTol/err)^(1/5)), a repeated one halves.
* ``Rk4(dt)``: classical fixed-step Runge-Kutta 4 with step dt [s]; no error estimate.

For all three, events inside a step (lift-off, falls) are located on the cubic Hermite
interpolant of the step and refined with partial steps of the same method
(``kernels``). A data-defined spring's steps are taken on one piece of its curve
(:func:`rk_step_piece`, ``pieces``) and end where the spring leaves the piece. DP5(4)
starts and is bounded as ode45 is: its first step from the scaled size of the derivative,
its largest step ode45's default MaxStep for tspan = [0, 1] s.
"""

from __future__ import annotations

import math
from collections import namedtuple

from . import _dop853_tableau as tab
from ._dop853_step import dop853_step, dop853_step_piece
from ._jit import jit, operation, record
from .equations import (
    CurveLeg,
    StancePoint,
    State,
    hermite_root,
    piece_of,
    spring_coordinate,
    spring_rate,
    stance_derivs,
)
from .pieces import piece_exit

#: DOP853 with relative / absolute tolerance (scipy's norm)
Dop853 = namedtuple("Dop853", "rtol atol")
#: Dormand-Prince 5(4) with ode45's error control, RelTol / AbsTol
Dp54 = namedtuple("Dp54", "rtol atol")
#: classical RK4 with fixed step dt [s]
Rk4 = namedtuple("Rk4", "dt")

#: method name (config, CLI, store attrs) -> record type
METHODS = {"dop853": Dop853, "dp54": Dp54, "rk4": Rk4}

#: first trial step and largest step of DOP853: FACTOR * l0 / |v| [s]
H0_FACTOR = 0.03
H_MAX_FACTOR = 0.3
#: ode45's largest step [s]: its default MaxStep, 0.1 |tf - t0|, for a stance integrated
#: over tspan = [0, 1] s (longer than any stance here)
DP54_MAX_STEP = 0.1

# ode45's controller (MATLAB R2016: ode45.m)
_DP54_EXP = 1.0 / 5.0

# Dormand-Prince 5(4) tableau (Dormand & Prince 1980; ode45's)
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = (
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
)
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
# E = b5 - b4 (ode45's E; the 7th stage is the derivative at the step's end, FSAL)
_E1, _E3, _E4, _E5, _E6, _E7 = (
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
)


@jit(inline="always")
def _stage(s0, h, c1, k1, c2, k2, c3, k3, c4, k4, c5, k5, leg):
    """The state s0 + h * sum(c_i k_i) and its derivative (k_i: the derivative of the
    state's five components at stage i, a 5-tuple in the order of :data:`State`)."""
    x = s0.x + h * (c1 * k1[0] + c2 * k2[0] + c3 * k3[0] + c4 * k4[0] + c5 * k5[0])
    y = s0.y + h * (c1 * k1[1] + c2 * k2[1] + c3 * k3[1] + c4 * k4[1] + c5 * k5[1])
    u = s0.vx + h * (c1 * k1[2] + c2 * k2[2] + c3 * k3[2] + c4 * k4[2] + c5 * k5[2])
    w = s0.vy + h * (c1 * k1[3] + c2 * k2[3] + c3 * k3[3] + c4 * k4[3] + c5 * k5[3])
    b = s0.dbeta + h * (c1 * k1[4] + c2 * k2[4] + c3 * k3[4] + c4 * k4[4] + c5 * k5[4])
    p, q, r = stance_derivs(x, y, u, w, b, leg)
    return State(x, y, u, w, b), (u, w, p, q, r)


@jit(inline="always")
def _rate(pt):
    """The derivative of a stance point's state (a 5-tuple in the order of State)."""
    return (pt.vx, pt.vy, pt.ax, pt.ay, pt.dbeta_rate)


@jit(inline="always")
def _point(s, k):
    """The stance point of state ``s`` whose derivative (a stage's) is ``k``."""
    return StancePoint(s.x, s.y, s.vx, s.vy, s.dbeta, k[2], k[3], k[4])


@jit(inline="always")
def _finite_point(pt):
    """Whether a stance point is finite (a stage beyond the straight knee, l > 2L, is not)."""
    return math.isfinite(pt.x + pt.y + pt.vx + pt.vy + pt.dbeta + pt.ax + pt.ay + pt.dbeta_rate)


@jit
def dp54_step(s0, h, leg, rtol, atol):
    """One Dormand-Prince 5(4) step of size h [s] from the stance point ``s0``.

    Returns the stance point at the end (5th-order solution) and ode45's error
    measure divided by rtol (accepted when <= 1; the module docstring): (s1, err);
    err is inf when a stage left the leg's domain (the knee beyond straight).
    """
    z = (0.0, 0.0, 0.0, 0.0, 0.0)
    k1 = _rate(s0)
    _s, k2 = _stage(s0, h, _A21, k1, 0.0, z, 0.0, z, 0.0, z, 0.0, z, leg)
    _s, k3 = _stage(s0, h, _A31, k1, _A32, k2, 0.0, z, 0.0, z, 0.0, z, leg)
    _s, k4 = _stage(s0, h, _A41, k1, _A42, k2, _A43, k3, 0.0, z, 0.0, z, leg)
    _s, k5 = _stage(s0, h, _A51, k1, _A52, k2, _A53, k3, _A54, k4, 0.0, z, leg)
    _s, k6 = _stage(s0, h, _A61, k1, _A62, k2, _A63, k3, _A64, k4, _A65, k5, leg)
    s1, k7 = _stage(s0, h, _B1, k1, _B3, k3, _B4, k4, _B5, k5, _B6, k6, leg)
    thr = atol / rtol
    err = 0.0
    for i in range(5):  # x, y, vx, vy and the flexion
        e = h * (_E1 * k1[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i] + _E7 * k7[i])
        sc = max(abs(s0[i]), abs(s1[i]), thr)
        err = max(err, abs(e) / sc)
    end = _point(s1, k7)
    return end, err / rtol if _finite_point(end) else math.inf


@jit
def rk4_step(s0, h, leg):
    """One classical Runge-Kutta 4 step of size h [s] from the stance point ``s0``:
    ``(end point, 0)``, or ``(end, inf)`` when a stage left the leg's domain (the knee
    beyond straight), so that the step is retried smaller as an adaptive one would be."""
    z = (0.0, 0.0, 0.0, 0.0, 0.0)
    k1 = _rate(s0)
    _s, k2 = _stage(s0, h, 0.5, k1, 0.0, z, 0.0, z, 0.0, z, 0.0, z, leg)
    _s, k3 = _stage(s0, h, 0.0, k1, 0.5, k2, 0.0, z, 0.0, z, 0.0, z, leg)
    _s, k4 = _stage(s0, h, 0.0, k1, 0.0, k2, 1.0, k3, 0.0, z, 0.0, z, leg)
    s6 = 1.0 / 6.0
    s3 = 1.0 / 3.0
    s1, k5 = _stage(s0, h, s6, k1, s3, k2, s3, k3, s6, k4, 0.0, z, leg)
    end = _point(s1, k5)
    return end, 0.0 if _finite_point(end) else math.inf


# ----------------------------------------------------------------- the generic interface
# Each operation is registered once for Python and compiled code (``_jit.operation``): it
# returns the method's implementation from :data:`OPERATIONS`, so a kernel compiled for one
# record type holds only that method. A new method is a record type and a row of the table.
@operation
def rk_step(a, h, leg, integ):
    """One step of size h [s] of the method ``integ`` from stance point ``a``:
    ``(end point, scaled error)``; accepted when the error is below 1 (RK4: 0 unless a
    stage left the leg's domain). A data spring's DOP853 steps are all piece-locked ones
    (one compiled DOP853 step, the largest function to compile, not two); the stance takes
    them inside its piece only (events: at most to the step's cut), so the end is the
    step's."""
    if record(integ) is Dop853 and record(leg) is CurveLeg:
        return _dop853_curve_step
    return OPERATIONS[record(integ)].step


@operation
def rk_step_piece(a, h, leg, integ):
    """:func:`rk_step` for a leg locked on one piece of its data-defined spring curve
    (``equations.with_piece``; ``pieces``): ``(end point, scaled error, s, piece)``.
    When the accepted step ends beyond the piece, the end point is where x leaves it, s
    [s] the time into the step and ``piece`` the piece entered; otherwise s is inf and
    ``piece`` the leg's (0 for a KernelLeg). DOP853 locates the exit on its dense output
    (``_dop853_step.dop853_step_piece``); DP5(4) and RK4 redo the step to the exit's
    cubic Hermite estimate (:func:`_restep_exit`)."""
    if record(leg) is not CurveLeg:
        return _uncut_step
    return _dop853_piece_step if record(integ) is Dop853 else _restep_exit


@operation
def first_step(a, l0, speed, integ):
    """First trial step of a stance [s] from stance point ``a`` (l0 [m], speed [m/s])."""
    return OPERATIONS[record(integ)].first_step


@operation
def max_step(l0, speed, integ):
    """Largest step of a stance [s]."""
    return OPERATIONS[record(integ)].max_step


@operation
def shrink_rejected(h, err, rejected, integ):
    """Next trial step [s] after a step rejected with scaled error ``err`` (>= 1 or not
    finite); ``rejected``: the previous trial of this step was rejected too."""
    return OPERATIONS[record(integ)].shrink_rejected


@operation
def next_step(h, err, h_prev, err_prev, rejected, h_max, integ):
    """Step after an accepted step of size h [s]: ``(h_next, h_prev, err_prev)``."""
    return OPERATIONS[record(integ)].next_step


# ------------------------------------------------------------ each method's implementations
@jit(inline="always")
def _dop853_rk_step(a, h, leg, integ):
    return dop853_step(a, h, leg, integ.rtol, integ.atol)


@jit(inline="always")
def _dop853_curve_step(a, h, leg, integ):
    b, err, _s, _p = dop853_step_piece(a, h, leg, integ.rtol, integ.atol)
    return b, err


@jit(inline="always")
def _dop853_piece_step(a, h, leg, integ):
    return dop853_step_piece(a, h, leg, integ.rtol, integ.atol)


@jit(inline="always")
def _uncut_step(a, h, leg, integ):
    b, err = rk_step(a, h, leg, integ)
    return b, err, math.inf, 0


@jit(inline="always")
def _dp54_rk_step(a, h, leg, integ):
    return dp54_step(a, h, leg, integ.rtol, integ.atol)


@jit(inline="always")
def _rk4_rk_step(a, h, leg, integ):
    return rk4_step(a, h, leg)


@jit(inline="always")
def _restep_exit(a, h, leg, integ):
    b, err = rk_step(a, h, leg, integ)
    if not err < 1.0:
        return b, err, math.inf, leg.piece
    left, up, xe, nxt = piece_exit(leg, b)
    if not left:
        return b, err, math.inf, leg.piece
    sg = 1.0 if up else -1.0  # g = sg (x - xe): < 0 on the piece
    ga = sg * (spring_coordinate(leg, a) - xe)
    if ga >= 0.0:  # it starts on the end it leaves by: go on on the piece it ends on
        return b, err, math.inf, piece_of(leg, spring_coordinate(leg, b))
    gb = sg * (spring_coordinate(leg, b) - xe)
    s = hermite_root(ga, sg * spring_rate(leg, a), gb, sg * spring_rate(leg, b), h)
    bs, _e = rk_step(a, s, leg, integ)
    return bs, err, s, nxt


@jit(inline="always")
def _dop853_first_step(a, l0, speed, integ):
    return H0_FACTOR * l0 / speed


@jit(inline="always")
def _dp54_first_step(a, l0, speed, integ):
    return _dp54_first(a, integ.rtol, integ.atol)


@jit(inline="always")
def _fixed_step(a, l0, speed, integ):
    return integ.dt


@jit(inline="always")
def _dop853_max_step(l0, speed, integ):
    return H_MAX_FACTOR * l0 / speed


@jit(inline="always")
def _dp54_max_step(l0, speed, integ):
    return DP54_MAX_STEP


@jit(inline="always")
def _fixed_max_step(l0, speed, integ):
    return integ.dt


@jit
def _dp54_first(a, rtol, atol):
    """ode45's first step: MaxStep, unless the derivative's scaled size says less."""
    thr = atol / rtol
    # the largest |d(x, y, vx, vy)/dt| = |(vx, vy, ax, ay)| over its component's scale
    rh = abs(a.vx) / max(abs(a.x), thr)
    rh = max(rh, abs(a.vy) / max(abs(a.y), thr))
    rh = max(rh, abs(a.ax) / max(abs(a.vx), thr))
    rh = max(rh, abs(a.ay) / max(abs(a.vy), thr))
    rh /= 0.8 * rtol**_DP54_EXP
    h = DP54_MAX_STEP
    return 1.0 / rh if h * rh > 1.0 else h


@jit(inline="always")
def _dop853_shrink(h, err):
    fac = tab.SAFETY * err**tab.ERROR_EXPONENT if math.isfinite(err) else tab.MIN_FACTOR
    return h * max(tab.MIN_FACTOR, fac)


@jit(inline="always")
def _dop853_next(h, err, h_prev, err_prev, rejected, h_max):
    """Predictive (Gustafsson) step control."""
    e = tab.ERROR_EXPONENT
    err_c = max(err, 1e-2)
    pow_c = err_c**e  # = err**e unless err < 1e-2: one pow less per step
    if err == 0.0:
        fac = tab.MAX_FACTOR
    else:
        fac = min(tab.MAX_FACTOR, tab.SAFETY * (pow_c if err >= 1e-2 else err**e))
    if h_prev > 0.0:
        fac = min(fac, tab.SAFETY * pow_c * (h / h_prev) * (err_prev / err_c) ** (-e))
    if rejected:
        fac = min(1.0, fac)
    return min(h * max(tab.MIN_FACTOR, fac), h_max), h, err_c


@jit
def _dp54_shrink(h, err, rejected):
    if rejected or not math.isfinite(err):
        return 0.5 * h
    return h * max(0.1, 0.8 * err ** (-_DP54_EXP))


@jit
def _dp54_next(h, err, rejected, h_max):
    if rejected:
        return min(h, h_max)
    temp = 1.25 * err**_DP54_EXP
    h_new = h / temp if temp > 0.2 else 5.0 * h
    return min(h_new, h_max)


@jit(inline="always")
def _dop853_shrink_rejected(h, err, rejected, integ):
    return _dop853_shrink(h, err)


@jit(inline="always")
def _dp54_shrink_rejected(h, err, rejected, integ):
    return _dp54_shrink(h, err, rejected)


@jit(inline="always")
def _dop853_next_step(h, err, h_prev, err_prev, rejected, h_max, integ):
    return _dop853_next(h, err, h_prev, err_prev, rejected, h_max)


@jit(inline="always")
def _dp54_next_step(h, err, h_prev, err_prev, rejected, h_max, integ):
    return _dp54_next(h, err, rejected, h_max), h, err_prev


@jit(inline="always")
def _fixed_next_step(h, err, h_prev, err_prev, rejected, h_max, integ):
    return integ.dt, h, err_prev


#: what each method does at each operation (RK4 never rejects a finite step: it shrinks
#: as DOP853 does only where a stage left the leg's domain)
Operations = namedtuple("Operations", "step first_step max_step shrink_rejected next_step")
OPERATIONS = {
    Dop853: Operations(
        _dop853_rk_step,
        _dop853_first_step,
        _dop853_max_step,
        _dop853_shrink_rejected,
        _dop853_next_step,
    ),
    Dp54: Operations(
        _dp54_rk_step, _dp54_first_step, _dp54_max_step, _dp54_shrink_rejected, _dp54_next_step
    ),
    Rk4: Operations(
        _rk4_rk_step, _fixed_step, _fixed_max_step, _dop853_shrink_rejected, _fixed_next_step
    ),
}

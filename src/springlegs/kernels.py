"""Compiled kernels: stance integration, the apex-to-apex step, steps-to-fall grids.

Everything here works on plain floats, arrays and one record: the leg, an
:class:`equations.KernelLeg` built by ``LegModel.kernel_leg()``. A stance point is
the tuple (x, y, vx, vy, dbeta, ax, ay, dbeta'): the state and its derivatives.

Stance (spec §1): the foot is a frictionless pivot at the origin and
``m*a = F_leg(l)*r/l - m*g*y_hat``. The state is (x, y, vx, vy, dbeta): the knee
legs carry their flexion dbeta (0 at touchdown, dbeta' = -l'/(L cos(beta/2)),
``equations.stance_derivs``), which spares an asin per force evaluation (SLIP:
dbeta' = 0). It is integrated by the method of the integrator record ``integ``
(``integrators``): by default an embedded Dormand-Prince 8(5,3) pair (DOP853,
adaptive step; the step itself is generated straight-line code, ``_dop853_step.py``)
with a predictive (Gustafsson) controller, which follows the steadily shrinking steps
as a knee leg straightens towards lift-off without a rejection every other step; steps
are at most H_MAX_FACTOR*l0/|v|, so that a stance is never one step (with no leg force
the error estimate is zero). The readings study also runs ode45's Dormand-Prince 5(4)
and fixed-step RK4 through the same stance code.

Events inside an accepted step [a, b] (spec §2 falls and lift-off) each get a
crossing time from the cubic Hermite interpolant of their event function on the
step; when two or more are candidates, each time is refined on the real solution
(safeguarded Newton, every iterate a real integrator step from a). The earliest
decides, so the outcome depends neither on the order of the checks nor on the
interpolation error:

* over-compression: l < (1 - max_compression)*l0 at b, or a minimum of l inside
  the step below the bound (located by Newton on l' = 0 with real integrator
  steps, only when it can lie beyond the bound: l is convex at its minimum, so
  l_min >= l_a + l'_a*h);
* horizontal reversal (vx <= 0 at b, or at lift-off: beyond l0 the extended leg
  law would turn vx positive again by the end of the step) and ground contact (y <= 0);
* lift-off, l = l0 with l' > 0: one real step to the root, then Newton
  corrections (second-order Taylor steps) until |l - l0| <= 1e-13*l0. A first step
  that ends extended either had l' >= 0 at touchdown (no stance: no upward push) or
  holds the whole compression, and is then retried smaller.

Compile time (a cold start compiles all of this once): every separately compiled
function links, and optimizes again, the DOP853 step it calls, so the stance's helpers,
the apex step and ``steps_to_fall`` are inlined into their callers (``inline="always"``),
while ``equations.stance_derivs`` stays a call (LLVM inlines it where it pays; the
numbers are in BENCHMARKS.md). The grid's cell stays a call: inlined into the parallel
kernel's ``prange``
loop, it changed which convergence outputs came out NaN (numba's parfors; a test compares
the parallel and the serial kernel).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit, jit_parallel, prange
from .equations import hermite_root, stance_derivs, stance_point, with_piece, with_stiffness
from .falls import Fall
from .integrators import (
    first_step,
    max_step,
    next_step,
    rk_step,
    rk_step_piece,
    shrink_rejected,
)

#: default relative / absolute tolerance of the stance integrator
RTOL = 1e-11
ATOL = 1e-12
#: accepted integrator steps after which a stance is given up (Fall.INTEGRATION_FAILURE)
MAX_STANCE_STEPS = 20000
#: lift-off located to |l - l0| <= LIFTOFF_TOL*l0
LIFTOFF_TOL = 1e-13
#: early exit: apex heights repeating within this [m] count as a converged run
EARLY_EXIT_TOL = 1e-12

_F_NONE = int(Fall.NONE)
_F_APEX = int(Fall.APEX_BELOW_TOUCHDOWN)
_F_COMP = int(Fall.OVER_COMPRESSION)
_F_VX = int(Fall.HORIZONTAL_REVERSAL)
_F_NO_SPEED = int(Fall.NO_SPEED_AT_APEX)
_F_GROUND = int(Fall.GROUND_CONTACT)
_F_NOFLY = int(Fall.NO_UPWARD_SPEED_AT_LIFTOFF)
_F_INTEG = int(Fall.INTEGRATION_FAILURE)


@jit(inline="always")
def stance_rhs(x, y, vx, vy, dbeta, leg):
    """Time derivative of the stance state (x, y, vx, vy, dbeta) [m, m/s, rad]."""
    ax, ay, db = stance_derivs(x, y, vx, vy, dbeta, leg)
    return vx, vy, ax, ay, db


@jit(inline="always")
def _leg_length_rate(x, y, u, w):
    """Leg length l [m] and its rate l' [m/s] of a stance state (x, y, vx, vy)."""
    l = math.sqrt(x * x + y * y)
    return l, (x * u + y * w) / l


@jit(inline="always")
def _event_value(ev, pt, l0, l_bound):
    """Event function g and its time derivative at a stance point; g crosses 0 upwards.

    ev: _F_COMP (l_bound - l), _F_VX (-vx), _F_GROUND (-y), _F_NONE: lift-off (l - l0).
    """
    if ev == _F_VX:
        return -pt.vx, -pt.ax
    if ev == _F_GROUND:
        return -pt.y, -pt.vy
    l, ld = _leg_length_rate(pt.x, pt.y, pt.vx, pt.vy)
    if ev == _F_COMP:
        return l_bound - l, -ld
    return l - l0, ld


@jit(inline="always")
def _refine_crossing(ev, s, hi, tol, a, leg, l_bound, integ):
    """Crossing time in (0, hi] of an event function (g(0) < 0 <= g(hi)) on the real solution.

    Safeguarded Newton from the estimate ``s``: each iterate is a real integrator step
    of that size from the step start ``a`` (a stance point); bisection whenever Newton
    leaves the bracket.
    """
    lo = 0.0
    for _it in range(60):
        pt, _e = rk_step(a, s, leg, integ)
        gv, dg = _event_value(ev, pt, leg.l0, l_bound)
        if gv >= 0.0:
            hi = s
        else:
            lo = s
        if hi - lo <= tol:
            break
        sn = s - gv / dg if dg != 0.0 else -1.0
        if not lo < sn < hi:
            sn = 0.5 * (lo + hi)
        if abs(sn - s) <= tol:
            s = sn
            break
        s = sn
    return s


@jit(inline="always")
def _compression_crossing(a, la, lda, lb, ldb, h, t, leg, l_bound, integ):
    """Over-compression inside the accepted step [a, a + h]: ``(t_cross, bracket_end)``.

    t_cross is inf when l stays above the bound. When l ends above it but has a minimum
    inside the step that may dip below (l is convex there, so l_min >= l_a + l'_a h),
    the minimum is located by Newton on l'(s) = 0 with real integrator steps from ``a``,
    and the crossing bracketed by it.
    """
    if lb < l_bound:
        return hermite_root(l_bound - la, -lda, l_bound - lb, -ldb, h), h
    if not (lda < 0.0 <= ldb and la + lda * h < l_bound):
        return math.inf, h
    sm = h * (-lda) / (ldb - lda)
    for _it in range(8):
        pm, _e = rk_step(a, sm, leg, integ)
        lm, ldm = _leg_length_rate(pm.x, pm.y, pm.vx, pm.vy)
        # l'' = (|v|^2 - l'^2) / l + (r . a) / l
        ldd = (pm.vx * pm.vx + pm.vy * pm.vy - ldm * ldm) / lm + (pm.x * pm.ax + pm.y * pm.ay) / lm
        ds = -ldm / ldd
        sm = min(max(sm + ds, 0.0), h)
        if abs(ds) <= 1e-15 * (t + h):
            break
    pm, _e = rk_step(a, sm, leg, integ)
    lm = math.sqrt(pm.x * pm.x + pm.y * pm.y)
    if lm < l_bound:
        return hermite_root(l_bound - la, -lda, l_bound - lm, 0.0, sm), sm
    return math.inf, h


@jit(inline="always")
def _earliest_event(t_comp, s_comp, t_vx, t_gr, t_lo, h, t, a, leg, l_bound, integ):
    """The event that comes first inside the step: ``(code, time [s] from its start)``.

    Candidates (inf: none) in the order over-compression, horizontal reversal, ground
    contact, lift-off (code _F_NONE); ties go to the earlier in that order. With two or
    more candidates each time is first refined on the real solution
    (:func:`_refine_crossing`), so the outcome does not hang on the interpolation error.
    The time is inf when there is no event.
    """
    times = (t_comp, t_vx, t_gr, t_lo)
    ends = (s_comp, h, h, h)
    codes = (_F_COMP, _F_VX, _F_GROUND, _F_NONE)
    n_ev = 0
    for i in range(4):
        n_ev += times[i] < math.inf
    tol = 1e-15 * (t + h)
    ev = _F_COMP
    t_ev = math.inf
    for i in range(4):
        ti = times[i]
        if ti < math.inf and n_ev >= 2:
            ti = _refine_crossing(codes[i], ti, ends[i], tol, a, leg, l_bound, integ)
        if ti < t_ev:
            t_ev = ti
            ev = codes[i]
    return ev, t_ev


@jit(inline="always")
def _liftoff(a, sl, h, t, leg, integ):
    """Polish the lift-off l = l0 near ``sl`` [s] into the step from ``a`` (a stance point).

    One real step to the root, then Newton corrections of the remaining tiny interval d
    by a second-order Taylor step (its error, ~ d^3 * jerk, is far below the integration
    error) until |l - l0| <= LIFTOFF_TOL*l0; a real step again only if the root was poor.
    Returns ``(fall, x, y, vx, vy, t)`` as :func:`stance` does.
    """
    l0 = leg.l0
    pt, _e = rk_step(a, sl, leg, integ)
    xt, yt, ut, wt, bt, ppt, qt, rt = pt
    for _it in range(12):
        lt, ldt = _leg_length_rate(xt, yt, ut, wt)
        gt = lt - l0
        if abs(gt) <= LIFTOFF_TOL * l0:
            break
        d = -gt / ldt
        if abs(d) <= 1e-6 * h:
            xt += d * ut + 0.5 * d * d * ppt
            yt += d * wt + 0.5 * d * d * qt
            ut += d * ppt
            wt += d * qt
            bt += d * rt
            sl += d
            _, _, ppt, qt, rt = stance_rhs(xt, yt, ut, wt, bt, leg)
        else:
            sl = min(max(sl + d, 0.0), h)
            pt, _e = rk_step(a, sl, leg, integ)
            xt, yt, ut, wt, bt, ppt, qt, rt = pt
    if ut <= 0.0:
        # vx crossed zero before lift-off (beyond l0 the extended leg law would raise
        # it again, hiding the crossing from the step end)
        return _F_VX, xt, yt, ut, wt, t + hermite_root(-a.vx, -a.ax, -ut, -ppt, sl)
    return _F_NONE, xt, yt, ut, wt, t + sl


@jit
def stance(x0, y0, vx0, vy0, leg, integ):
    """Integrate one stance from touchdown (l = l0) to lift-off (spec §2).

    ``leg`` is the :class:`equations.KernelLeg`; (x0, y0) [m] the mass relative to
    the foot at touchdown, (vx0, vy0) [m/s] its velocity. Returns
    ``(fall, x, y, vx, vy, t)``: the fall code (0: lift-off reached) and the state
    [m, m/s] and time [s] at lift-off (or where the fall was seen).
    """
    l0 = leg.l0
    l_bound = (1.0 - leg.max_compression) * l0
    a = stance_point(x0, y0, vx0, vy0, 0.0, leg)  # dbeta(l0) = 0
    speed = math.sqrt(vx0 * vx0 + vy0 * vy0 + leg.g * l0)  # [m/s]
    h_max = max_step(l0, speed, integ)
    h = first_step(a, l0, speed, integ)
    t = 0.0
    la, lda = _leg_length_rate(x0, y0, vx0, vy0)
    compressed = False
    rejected = False
    h_prev = 0.0
    err_prev = 1.0
    n_acc = 0
    # a data-defined spring's force is evaluated on one piece of its curve per step (a
    # pchip curve is only C1 at its breakpoints, and a DOP853 step across one loses its
    # order): each accepted step is cut where x leaves the piece (rk_step_piece), and the
    # next one goes on on the piece entered. A KernelLeg has no pieces (legp is leg).
    piece = 0  # x = 0 at touchdown
    legp = with_piece(leg, piece)
    on_piece = 2  # accepted steps since the last cut (>= 2 until the first: no limit)
    while True:
        if n_acc >= MAX_STANCE_STEPS or h < 1e-14:
            return _F_INTEG, a.x, a.y, a.vx, a.vy, t
        b, err, s_cut, piece_next = rk_step_piece(a, h, legp, integ)
        if err >= 1.0 or not math.isfinite(err):
            h = shrink_rejected(h, err, rejected, integ)
            rejected = True
            continue
        n_acc += 1
        hs = min(h, s_cut)  # the part of the step taken: less where x left the curve piece
        lb, ldb = _leg_length_rate(b.x, b.y, b.vx, b.vy)
        if lb < l0:
            compressed = True
        # events inside (a, b] (the module docstring): each candidate's crossing time
        # from the cubic Hermite interpolant of its event function on the step
        t_comp, s_comp = _compression_crossing(a, la, lda, lb, ldb, hs, t, legp, l_bound, integ)
        t_vx = hermite_root(-a.vx, -a.ax, -b.vx, -b.ax, hs) if b.vx <= 0.0 else math.inf
        t_gr = hermite_root(-a.y, -a.vy, -b.y, -b.vy, hs) if b.y <= 0.0 else math.inf
        t_lo = math.inf
        if lb >= l0:
            if not compressed:
                # first step ends extended. With l' >= 0 at touchdown (or a dip no deeper
                # than the lift-off tolerance, l_min >= l_a + l'_a h) the leg extends at
                # once: no stance, no upward push. Otherwise the whole compression lies
                # inside this step: resolve it with a smaller one.
                if -lda * hs <= LIFTOFF_TOL * l0:
                    return _F_NOFLY, a.x, a.y, a.vx, a.vy, t
                n_acc -= 1
                h = hs * 0.25
                continue
            t_lo = hermite_root(la - l0, lda, lb - l0, ldb, hs)
        ev, t_ev = _earliest_event(t_comp, s_comp, t_vx, t_gr, t_lo, hs, t, a, legp, l_bound, integ)
        if t_ev < math.inf:
            if ev == _F_NONE:
                return _liftoff(a, t_ev, hs, t, legp, integ)
            return ev, b.x, b.y, b.vx, b.vy, t + t_ev
        # accept
        t += hs
        a = b
        la = lb
        lda = ldb
        if piece_next != piece:
            piece = piece_next
            legp = with_piece(leg, piece)
        h_taken = h
        h, h_prev, err_prev = next_step(h, err, h_prev, err_prev, rejected, h_max, integ)
        on_piece = 0 if s_cut < math.inf else on_piece + 1
        if on_piece == 1:
            # the second step on a new piece grows no more than the first: the step
            # control's history is the last piece's (fewer rejected steps, BENCHMARKS.md)
            h = min(h, h_taken)
        rejected = False


@jit(inline="always")
def apex_step(y_apex, vx, alpha0, leg, integ):
    """One step from apex (height y_apex [m], speed vx [m/s]) to the next apex.

    Flight is closed-form (ballistic): touchdown at y_td = l0*sin(alpha0) with the
    foot l0*cos(alpha0) ahead (alpha0 [rad]); lift-off to apex y = y_lo + vy_lo^2/(2g)
    (spec §2). Returns ``(fall, y_next, vx_next)``; on a fall the next apex is NaN.
    """
    l0 = leg.l0
    g = leg.g
    y_td = l0 * math.sin(alpha0)
    if y_apex < y_td:
        return _F_APEX, math.nan, math.nan
    vy_td = -math.sqrt(2.0 * g * (y_apex - y_td))
    fall, x, y, vxl, vyl, _t = stance(-l0 * math.cos(alpha0), y_td, vx, vy_td, leg, integ)
    if fall != _F_NONE:
        return fall, math.nan, math.nan
    if vyl <= 0.0:
        return _F_NOFLY, math.nan, math.nan
    return _F_NONE, y + vyl * vyl / (2.0 * g), vxl


@jit(inline="always")
def steps_to_fall(y0, v0, alpha0, leg, integ, max_steps, early_exit, apex_out):
    """Count successful steps from apex (y0 [m], v0 [m/s]) up to ``max_steps``.

    ``integ`` is the stance integrator record (``integrators``). ``apex_out``
    (length >= max_steps + 1, or 0 to skip) receives the apex heights [m],
    ``apex_out[0] = y0``; unreached entries are NaN. With ``early_exit`` a run whose
    apex repeats within EARLY_EXIT_TOL is counted as reaching ``max_steps`` (the apex
    state is then a fixed point).
    Returns ``(steps, fall, d1, d2)``: with the last three apex heights y_N, y_N-1,
    y_N-2 of a run that reached max_steps, d1 = |y_N - y_N-1| and d2 = |y_N - y_N-2| [m]
    (how far the apex is from a period-1 and a period-2 orbit; an early exit has both
    equal to its repeat), NaN when it fell.
    """
    record = apex_out.shape[0] > 0
    if record:
        apex_out[:] = math.nan
        apex_out[0] = y0
    y = y0
    y1 = math.nan  # the apex before y
    y2 = math.nan  # and the one before that
    vx = v0
    for i in range(max_steps):
        fall, yn, vxn = apex_step(y, vx, alpha0, leg, integ)
        if fall != _F_NONE:
            return i, fall, math.nan, math.nan
        d = abs(yn - y)
        if early_exit and d <= EARLY_EXIT_TOL:
            if record:
                apex_out[i + 1 : max_steps + 1] = yn
            return max_steps, _F_NONE, d, d
        y2 = y1
        y1 = y
        y = yn
        vx = vxn
        if record:
            apex_out[i + 1] = y
    return max_steps, _F_NONE, abs(y - y1), abs(y - y2)


@jit
def scramble_stride(n):
    """A stride coprime to n (a prime near 1e6, or 1): c -> (c*stride) % n permutes 0..n-1.

    Neighbouring cells cost alike (whole regions of a grid fall at once or survive), so
    visiting cells in this scrambled order gives every thread's contiguous share of the
    parallel loop about the same work, whatever the threading layer's schedule.
    """
    for cand in (1000003, 999983, 999979, 999961):
        a, b = cand, n
        while b:
            a, b = b, a % b
        if a == 1:
            return cand
    return 1


@jit
def _grid_cell(c, y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out):
    """Cell ``c`` (flat index over v0 x k_tilde x alpha0) of :func:`steps_to_fall_grid`;
    ``out`` is (steps_out, fall_out, conv_out)."""
    steps_out, fall_out, conv_out = out
    nk = k_tildes.shape[0]
    na = alpha0s.shape[0]
    v = c // (nk * na)
    i = (c // na) % nk
    j = c % na
    leg = with_stiffness(unit_leg, unit_leg.stiffness * k_tildes[i])
    n, f, d1, d2 = steps_to_fall(
        y0, v0s[v], alpha0s[j], leg, integ, max_steps, early_exit, np.empty(0)
    )
    steps_out[v, i, j] = n
    fall_out[v, i, j] = f
    if conv_out.shape[0] > 0:
        conv_out[v, i, j, 0] = d1
        conv_out[v, i, j, 1] = d2


@jit_parallel
def steps_to_fall_grid(y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out):
    """Steps-to-fall on a (v0 x k_tilde x alpha0) grid, parallel over all cells.

    ``unit_leg`` is the leg at k_tilde = 1 (the normalisation is linear in k_tilde,
    so a cell's stiffness is k_tilde times its stiffness); alpha0s in radians.
    ``out = (steps_out, fall_out, conv_out)``: writes ``steps_out[v, i, j]`` and
    ``fall_out[v, i, j]`` for v0s[v], k_tildes[i], alpha0s[j], and unless it is empty
    ``conv_out[v, i, j] = (d1, d2)``, the apex's distance from a period-1 / period-2 orbit
    at the end (:func:`steps_to_fall`). Cells cost from one to thousands of stance phases;
    they are visited in a scrambled order (:func:`scramble_stride`) so that the threads'
    shares are balanced.
    """
    ncell = v0s.shape[0] * k_tildes.shape[0] * alpha0s.shape[0]
    stride = scramble_stride(ncell)
    for cc in prange(ncell):
        c = (cc * stride) % ncell
        _grid_cell(c, y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out)


@jit
def steps_to_fall_grid_serial(
    y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out
):
    """:func:`steps_to_fall_grid` on the calling thread (the same cells, the same values):
    for one thread it spares compiling the parallel kernel on a cold start)."""
    for c in range(v0s.shape[0] * k_tildes.shape[0] * alpha0s.shape[0]):
        _grid_cell(c, y0, v0s, alpha0s, unit_leg, k_tildes, integ, max_steps, early_exit, out)


@jit
def _return_map_point(c, energy, ys, alpha0, leg, integ, y_out, fall_out):
    """Point ``c`` of :func:`return_map_kernel`."""
    v2 = 2.0 * (energy / leg.m - leg.g * ys[c])
    if v2 <= 0.0:
        y_out[c] = math.nan
        fall_out[c] = _F_NO_SPEED
        return
    f, yn, _vx = apex_step(ys[c], math.sqrt(v2), alpha0, leg, integ)
    y_out[c] = yn
    fall_out[c] = f


@jit_parallel
def return_map_kernel(energy, ys, alpha0, leg, integ, y_out, fall_out):
    """Apex return map y_{i+1}(y_i) at fixed energy [J] for the apex heights ``ys`` [m].

    The horizontal apex speed is vx = sqrt(2*(E/m - g*y)); NaN where it falls.
    """
    for c in prange(ys.shape[0]):
        _return_map_point(c, energy, ys, alpha0, leg, integ, y_out, fall_out)


@jit
def return_map_kernel_serial(energy, ys, alpha0, leg, integ, y_out, fall_out):
    """:func:`return_map_kernel` on the calling thread (the same points, the same values)."""
    for c in range(ys.shape[0]):
        _return_map_point(c, energy, ys, alpha0, leg, integ, y_out, fall_out)

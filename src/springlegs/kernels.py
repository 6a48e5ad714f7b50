"""Compiled kernels: stance integration, the apex-to-apex step, steps-to-fall grids.

Everything here works on plain floats and arrays. A leg is passed as the tuple
``LegModel.kernel_args()``::

    model, stiffness, l0, L, beta0, dbeta30, m, g, max_compression

Stance (spec §1): the foot is a frictionless pivot at the origin and
``m*a = F_leg(l)*r/l - m*g*y_hat``. It is integrated with an embedded
Dormand-Prince 8(5,3) pair (DOP853, adaptive step). Events inside a step are
refined by Newton iterations on *real* integrator steps from the start of the
step (no interpolant), so the lift-off state is as accurate as the integration:

* lift-off: l(t) = l0 with l' > 0, refined until |l - l0| <= 1e-13*l0;
* maximum compression: l'(t) = 0 from below; refined only when the minimum can
  lie beyond the bound (l is convex at its minimum, so l_min >= l_a - |l'_a|*h).
"""

from __future__ import annotations

import math

import numpy as np

from . import _dop853_tableau as tab
from ._jit import jit, jit_parallel, prange
from .equations import leg_force
from .falls import Fall

_A = tab.A
_B = tab.B
_E3 = tab.E3
_E5 = tab.E5
_NS = tab.N_STAGES
_SAFETY = tab.SAFETY
_MIN_FACTOR = tab.MIN_FACTOR
_MAX_FACTOR = tab.MAX_FACTOR
_ERR_EXP = tab.ERROR_EXPONENT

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
_F_GROUND = int(Fall.GROUND_CONTACT)
_F_NOFLY = int(Fall.NO_UPWARD_SPEED_AT_LIFTOFF)
_F_INTEG = int(Fall.INTEGRATION_FAILURE)


@jit
def stance_rhs(x, y, vx, vy, model, stiffness, l0, L, beta0, dbeta30, m, g):
    """Time derivative of the stance state (x, y, vx, vy) [m, m/s] relative to the foot."""
    l = math.sqrt(x * x + y * y)
    s = leg_force(model, l, stiffness, l0, L, beta0, dbeta30) / (m * l)
    return vx, vy, s * x, s * y - g


@jit
def _dop853_step(s0, h, K, out, model, stiffness, l0, L, beta0, dbeta30, m, g, rtol, atol):
    """One DOP853 step of size h from state s0 (K[0] must hold f(s0)).

    Writes the new state into ``out`` and f(out) into K[12]; returns the
    scaled error norm (< 1 means acceptable).
    """
    tmp = np.empty(4)
    for s in range(1, _NS):
        for i in range(4):
            acc = 0.0
            for j in range(s):
                acc += _A[s, j] * K[j, i]
            tmp[i] = s0[i] + h * acc
        K[s, 0], K[s, 1], K[s, 2], K[s, 3] = stance_rhs(
            tmp[0], tmp[1], tmp[2], tmp[3], model, stiffness, l0, L, beta0, dbeta30, m, g)
    for i in range(4):
        acc = 0.0
        for j in range(_NS):
            acc += _B[j] * K[j, i]
        out[i] = s0[i] + h * acc
    K[_NS, 0], K[_NS, 1], K[_NS, 2], K[_NS, 3] = stance_rhs(
        out[0], out[1], out[2], out[3], model, stiffness, l0, L, beta0, dbeta30, m, g)
    e5 = 0.0
    e3 = 0.0
    for i in range(4):
        sc = atol + rtol * max(abs(s0[i]), abs(out[i]))
        a5 = 0.0
        a3 = 0.0
        for j in range(_NS + 1):
            a5 += _E5[j] * K[j, i]
            a3 += _E3[j] * K[j, i]
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * 4.0)


@jit
def _radial(s):
    """Leg length l [m] and its rate l' [m/s] of a stance state."""
    l = math.sqrt(s[0] * s[0] + s[1] * s[1])
    return l, (s[0] * s[2] + s[1] * s[3]) / l


@jit
def _radial_accel(s, f):
    """l'' [m/s^2] of state s with derivative f."""
    l, ld = _radial(s)
    v2 = s[2] * s[2] + s[3] * s[3]
    return (v2 - ld * ld) / l + (s[0] * f[2] + s[1] * f[3]) / l


@jit
def stance(x0, y0, vx0, vy0, model, stiffness, l0, L, beta0, dbeta30, m, g, max_compression,
           rtol, atol):
    """Integrate one stance from touchdown (l = l0) to lift-off (spec §2).

    Returns ``(fall, x, y, vx, vy, t)``: the fall code (0: lift-off reached)
    and the state [m, m/s] and time [s] at lift-off (or where the fall was seen).
    """
    K = np.empty((_NS + 1, 4))
    Kt = np.empty((_NS + 1, 4))
    sa = np.empty(4)
    sb = np.empty(4)
    st = np.empty(4)
    sa[0] = x0
    sa[1] = y0
    sa[2] = vx0
    sa[3] = vy0
    l_bound = (1.0 - max_compression) * l0
    fa = np.empty(4)
    fa[0], fa[1], fa[2], fa[3] = stance_rhs(x0, y0, vx0, vy0, model, stiffness, l0, L, beta0,
                                            dbeta30, m, g)
    speed = math.sqrt(vx0 * vx0 + vy0 * vy0 + g * l0)
    h = 0.01 * l0 / speed
    t = 0.0
    la, lda = _radial(sa)
    compressed = False
    rejected = False
    n_acc = 0
    while True:
        if n_acc >= MAX_STANCE_STEPS or h < 1e-14:
            return _F_INTEG, sa[0], sa[1], sa[2], sa[3], t
        K[0, :] = fa
        err = _dop853_step(sa, h, K, sb, model, stiffness, l0, L, beta0, dbeta30, m, g,
                           rtol, atol)
        if err >= 1.0 or not math.isfinite(err):
            fac = _SAFETY * err ** _ERR_EXP if math.isfinite(err) else _MIN_FACTOR
            h *= max(_MIN_FACTOR, fac)
            rejected = True
            continue
        n_acc += 1
        lb, ldb = _radial(sb)
        if lb < l0:
            compressed = True
        # --- maximum compression inside [a, b]: l' crosses 0 from below ------------
        if lb < l_bound:
            return _F_COMP, sb[0], sb[1], sb[2], sb[3], t + h
        if lda < 0.0 <= ldb and la + lda * h < l_bound:
            # the minimum may dip below the bound: Newton on l'(s) = 0 with real steps
            sm = h * (-lda) / (ldb - lda)
            for _it in range(8):
                Kt[0, :] = fa
                _dop853_step(sa, sm, Kt, st, model, stiffness, l0, L, beta0, dbeta30, m, g,
                             rtol, atol)
                lm, ldm = _radial(st)
                ldd = _radial_accel(st, Kt[_NS])
                ds = -ldm / ldd
                sm = min(max(sm + ds, 0.0), h)
                if abs(ds) <= 1e-15 * (t + h):
                    break
            Kt[0, :] = fa
            _dop853_step(sa, sm, Kt, st, model, stiffness, l0, L, beta0, dbeta30, m, g,
                         rtol, atol)
            lm, ldm = _radial(st)
            if lm < l_bound:
                return _F_COMP, st[0], st[1], st[2], st[3], t + sm
        # --- lift-off inside [a, b]: l crosses l0 from below ------------------------
        if lb >= l0:
            if not compressed or la >= l0:
                # the leg extends at once: no stance, so no upward push (alpha0 = 90 deg)
                return _F_NOFLY, sa[0], sa[1], sa[2], sa[3], t
            ga = la - l0
            gb = lb - l0
            sl = h * (-ga) / (gb - ga)
            for _it in range(12):
                Kt[0, :] = fa
                _dop853_step(sa, sl, Kt, st, model, stiffness, l0, L, beta0, dbeta30, m, g,
                             rtol, atol)
                lt, ldt = _radial(st)
                gt = lt - l0
                if abs(gt) <= LIFTOFF_TOL * l0:
                    break
                sl = min(max(sl - gt / ldt, 0.0), h)
            if st[2] <= 0.0:
                return _F_VX, st[0], st[1], st[2], st[3], t + sl
            if st[1] <= 0.0:
                return _F_GROUND, st[0], st[1], st[2], st[3], t + sl
            return _F_NONE, st[0], st[1], st[2], st[3], t + sl
        if sb[2] <= 0.0:
            return _F_VX, sb[0], sb[1], sb[2], sb[3], t + h
        if sb[1] <= 0.0:
            return _F_GROUND, sb[0], sb[1], sb[2], sb[3], t + h
        # --- accept ------------------------------------------------------------------
        t += h
        sa[:] = sb
        fa[:] = K[_NS]
        la = lb
        lda = ldb
        if err == 0.0:
            fac = _MAX_FACTOR
        else:
            fac = min(_MAX_FACTOR, _SAFETY * err ** _ERR_EXP)
        if rejected:
            fac = min(1.0, fac)
        rejected = False
        h *= fac


@jit
def apex_step(y_apex, vx, alpha0, model, stiffness, l0, L, beta0, dbeta30, m, g,
              max_compression, rtol, atol):
    """One step from apex (height y_apex [m], speed vx [m/s]) to the next apex.

    Flight is closed-form (ballistic): touchdown at y_td = l0*sin(alpha0) with the
    foot l0*cos(alpha0) ahead; lift-off to apex y = y_lo + vy_lo^2/(2g) (spec §2).
    Returns ``(fall, y_next, vx_next)``; on a fall the next apex is NaN.
    """
    y_td = l0 * math.sin(alpha0)
    if y_apex < y_td:
        return _F_APEX, math.nan, math.nan
    vy_td = -math.sqrt(2.0 * g * (y_apex - y_td))
    fall, x, y, vxl, vyl, _t = stance(-l0 * math.cos(alpha0), y_td, vx, vy_td, model,
                                      stiffness, l0, L, beta0, dbeta30, m, g,
                                      max_compression, rtol, atol)
    if fall != _F_NONE:
        return fall, math.nan, math.nan
    if vyl <= 0.0:
        return _F_NOFLY, math.nan, math.nan
    return _F_NONE, y + vyl * vyl / (2.0 * g), vxl


@jit
def steps_to_fall(y0, v0, alpha0, model, stiffness, l0, L, beta0, dbeta30, m, g,
                  max_compression, rtol, atol, max_steps, early_exit, apex_out):
    """Count successful steps from apex (y0 [m], v0 [m/s]) up to ``max_steps``.

    ``apex_out`` (length >= max_steps + 1, or 0 to skip) receives the apex
    heights [m], ``apex_out[0] = y0``; unreached entries are NaN. With
    ``early_exit`` a run whose apex repeats within EARLY_EXIT_TOL is counted as
    reaching ``max_steps`` (the apex state is then a fixed point).
    Returns ``(steps, fall)``.
    """
    record = apex_out.shape[0] > 0
    if record:
        apex_out[:] = math.nan
        apex_out[0] = y0
    y = y0
    vx = v0
    for i in range(max_steps):
        fall, yn, vxn = apex_step(y, vx, alpha0, model, stiffness, l0, L, beta0, dbeta30,
                                  m, g, max_compression, rtol, atol)
        if fall != _F_NONE:
            return i, fall
        if early_exit and abs(yn - y) <= EARLY_EXIT_TOL:
            if record:
                apex_out[i + 1:max_steps + 1] = yn
            return max_steps, _F_NONE
        y = yn
        vx = vxn
        if record:
            apex_out[i + 1] = y
    return max_steps, _F_NONE


@jit_parallel
def steps_to_fall_grid(y0, v0, alpha0s, stiff_per_k, k_tildes, model, l0, L, beta0, dbeta30,
                       m, g, max_compression, rtol, atol, max_steps, early_exit,
                       steps_out, fall_out):
    """Steps-to-fall on a (k_tilde x alpha0) grid at one v0, parallel over cells.

    ``stiff_per_k`` is the model stiffness at k_tilde = 1 (normalisation is
    linear in k_tilde); alpha0s in radians. Writes ``steps_out[i, j]`` and
    ``fall_out[i, j]`` for k_tildes[i], alpha0s[j].
    """
    nk = k_tildes.shape[0]
    na = alpha0s.shape[0]
    empty = np.empty(0)
    for c in prange(nk * na):
        i = c // na
        j = c % na
        n, f = steps_to_fall(y0, v0, alpha0s[j], model, stiff_per_k * k_tildes[i], l0, L, beta0,
                             dbeta30, m, g, max_compression, rtol, atol, max_steps, early_exit,
                             empty)
        steps_out[i, j] = n
        fall_out[i, j] = f


@jit_parallel
def return_map_kernel(energy, ys, alpha0, model, stiffness, l0, L, beta0, dbeta30, m, g,
                      max_compression, rtol, atol, y_out, fall_out):
    """Apex return map y_{i+1}(y_i) at fixed energy [J] for the apex heights ``ys`` [m].

    The horizontal apex speed is vx = sqrt(2*(E/m - g*y)); NaN where it falls.
    """
    for c in prange(ys.shape[0]):
        v2 = 2.0 * (energy / m - g * ys[c])
        if v2 <= 0.0:
            y_out[c] = math.nan
            fall_out[c] = _F_VX
            continue
        f, yn, _vx = apex_step(ys[c], math.sqrt(v2), alpha0, model, stiffness, l0, L, beta0,
                               dbeta30, m, g, max_compression, rtol, atol)
        y_out[c] = yn
        fall_out[c] = f

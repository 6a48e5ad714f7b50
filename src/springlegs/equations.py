"""The model equations of the paper, on plain floats (compiled).

Each function cites the paper's equation (eq. N) or the replication spec (§N).
Angles are in radians here; the public API takes degrees.

Leg models (spec §1):

* ``SLIP``      F = k*dl                                    (eq. 4)
* ``CONSTANT``  tau = c*dbeta                               (eq. 5, 6)
* ``JCURVE``    tau = T*p(dbeta/dbeta30), T = F_max*R      (eq. 7, 8, 11, 12, 15)

and for both two-segment legs the virtual-leg force from the knee torque by
virtual work, F = tau*l/(L^2*sin(beta)) = tau/(L*cos(beta/2))   (eq. 10).

``leg_force`` is the law as a function of the leg length (normalisation, Fig. 4);
``stance_derivs`` is the same law on the integrator's state, where the knee legs
carry their flexion dbeta as a fifth variable (no asin in the hot path).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ._jit import JIT_OPTIONS, NO_JIT, constant_buffer, jit, load, overload

SLIP = 0
CONSTANT = 1
JCURVE = 2
#: a two-segment leg whose knee spring is a curve given as data (``springs.Spring``)
KNEE_SPRING = 3
#: a leg without a knee whose leg spring is a curve given as data
LEG_SPRING = 4

#: The leg as the compiled kernels receive it (built by ``LegModel.kernel_leg()``).
#: model: SLIP / CONSTANT / JCURVE; stiffness: k [N/m], c [N m/rad] or T [N m];
#: l0 [m] rest length; L [m] segment length; dbeta30 [rad] knee flexion at the J
#: spring's full compression (eq. 14); m [kg]; g [m/s^2]; max_compression [1 of l0],
#: the stance fall bound (spec §2). SLIP carries the default knee geometry, unused.
KernelLeg = namedtuple("KernelLeg", "model stiffness l0 L dbeta30 m g max_compression")
#: A leg whose spring is a curve given as data (KNEE_SPRING, LEG_SPRING): the same
#: fields, then the curve: ``curve``, the address of its pieces (``_jit.constant_buffer``
#: of ``springs.Spring.pieces``: the n_pieces piece starts x_i, then a row of n_coefs
#: power coefficients in x - x_i per piece, highest first), ``n_pieces``, ``n_coefs``;
#: and ``dl_full`` [m], a leg spring's elongation at x = 1 (0.3 l0). An address, not
#: arrays: numba reference-counts the arrays of a record at every call it is passed to
#: (20-30 % of a stance's time, measured). The address is valid in the process that built
#: the record (``LegModel.kernel_leg()``, the only builder); never pickle one. A record type
#: of its own, so that the built-in laws' kernels carry none of it.
CurveLeg = namedtuple("CurveLeg", KernelLeg._fields + ("curve", "n_pieces", "n_coefs", "dl_full"))


def curve_fields(breaks: np.ndarray, coefs: np.ndarray) -> tuple[int, int, int]:
    """CurveLeg's ``(curve, n_pieces, n_coefs)`` for a curve's pieces
    (``springs.Spring.pieces``): the buffer laid out as :func:`spring_curve` reads it."""
    curve = constant_buffer(np.concatenate([breaks, coefs.ravel()]))
    return curve, breaks.shape[0], coefs.shape[1]


def with_stiffness(leg, stiffness: float):
    """``leg`` with another stiffness (same units), e.g. k_tilde times the unit leg's."""
    return leg._replace(stiffness=stiffness)


def knee_curve(leg, dbeta: float) -> float:
    """A data-defined knee spring's normalised force y(dbeta/dbeta30) (CurveLeg only)."""
    return _knee_curve(leg, dbeta)


def leg_curve(leg, l: float) -> float:
    """A data-defined leg spring's normalised force y(dl/dl_full) at length l [m]."""
    return _leg_curve(leg, l)


@jit(inline="always")
def _knee_curve(leg, dbeta):
    return spring_curve(leg, dbeta * (1.0 / leg.dbeta30))


@jit(inline="always")
def _leg_curve(leg, l):
    return spring_curve(leg, (leg.l0 - l) * (1.0 / leg.dl_full))


def curve_break_crossing(leg, a, b, h: float) -> float:
    """Time [s] into the step from stance point ``a`` to ``b`` (size h) at which the
    spring coordinate x first crosses an interior breakpoint of a data-defined piecewise
    curve (cubic Hermite estimate), or inf. A pchip curve is only C1 there, and a DOP853
    step across it loses its order; ``kernels.stance`` ends a step at the crossing instead.
    A KernelLeg and a one-piece curve have no breakpoint."""
    return _break_crossing(leg, a, b, h) if hasattr(leg, "curve") else math.inf


@jit(inline="always")
def _spring_coordinate(leg, pt):
    """A data-defined spring's coordinate x and its rate x' [1/s] at a stance point."""
    if leg.model == KNEE_SPRING:  # x = dbeta/dbeta30, x' = dbeta'/dbeta30
        k = 1.0 / leg.dbeta30
        return pt[4] * k, pt[7] * k
    k = 1.0 / leg.dl_full  # leg spring: x = (l0 - l)/dl_full, x' = -l'/dl_full
    l = math.sqrt(pt[0] * pt[0] + pt[1] * pt[1])
    return (leg.l0 - l) * k, -(pt[0] * pt[2] + pt[1] * pt[3]) / l * k


@jit
def _break_crossing(leg, a, b, h):
    n = leg.n_pieces
    if n < 2:
        return math.inf
    xa, da = _spring_coordinate(leg, a)
    xb, db = _spring_coordinate(leg, b)
    t = math.inf
    for i in range(1, n):
        xi = load(leg.curve, i)
        if xa < xi < xb:
            t = min(t, hermite_root(xa - xi, da, xb - xi, db, h))
        elif xb < xi < xa:
            t = min(t, hermite_root(xi - xa, -da, xi - xb, -db, h))
    return t


@jit
def hermite_root(ga, da, gb, db, h):
    """Root in [0, h] of the cubic Hermite interpolant of g (values ga < 0 <= gb, slopes da, db)."""
    s = h * (-ga) / (gb - ga)  # secant start
    for _ in range(6):
        t = s / h
        h00 = (1 + 2 * t) * (1 - t) ** 2
        h10 = t * (1 - t) ** 2
        h01 = t * t * (3 - 2 * t)
        h11 = t * t * (t - 1)
        val = h00 * ga + h10 * h * da + h01 * gb + h11 * h * db
        d00 = 6 * t * t - 6 * t
        d10 = 3 * t * t - 4 * t + 1
        d01 = -d00
        d11 = 3 * t * t - 2 * t
        der = (d00 * ga + d01 * gb) / h + d10 * da + d11 * db
        if der == 0.0:
            break
        s = min(max(s - val / der, 0.0), h)
    return s


if not NO_JIT:
    # compiled per record type: a KernelLeg has no curve (its models never ask for one)
    @overload(with_stiffness, jit_options=JIT_OPTIONS)
    def _with_stiffness_impl(leg, stiffness):
        if "curve" in leg.fields:
            return lambda leg, stiffness: CurveLeg(
                leg.model,
                stiffness,
                leg.l0,
                leg.L,
                leg.dbeta30,
                leg.m,
                leg.g,
                leg.max_compression,
                leg.curve,
                leg.n_pieces,
                leg.n_coefs,
                leg.dl_full,
            )
        return lambda leg, stiffness: KernelLeg(
            leg.model, stiffness, leg.l0, leg.L, leg.dbeta30, leg.m, leg.g, leg.max_compression
        )

    @overload(knee_curve, jit_options=JIT_OPTIONS)
    def _knee_curve_impl(leg, dbeta):
        if "curve" in leg.fields:
            return lambda leg, dbeta: _knee_curve(leg, dbeta)
        return lambda leg, dbeta: 0.0

    @overload(curve_break_crossing, jit_options=JIT_OPTIONS)
    def _break_crossing_impl(leg, a, b, h):
        if "curve" in leg.fields:
            return lambda leg, a, b, h: _break_crossing(leg, a, b, h)
        return lambda leg, a, b, h: math.inf

    @overload(leg_curve, jit_options=JIT_OPTIONS)
    def _leg_curve_impl(leg, l):
        if "curve" in leg.fields:
            return lambda leg, l: _leg_curve(leg, l)
        return lambda leg, l: 0.0


@jit(inline="always")
def spring_curve(leg, x: float) -> float:
    """A data-defined spring's normalised force y(x) (``springs``; a CurveLeg's curve):
    the piece holding x (the first or last one continued outside), evaluated with
    Horner in x - x_i."""
    c = leg.curve
    n = leg.n_pieces
    i = 0
    while i + 1 < n and x >= load(c, i + 1):
        i += 1
    t = x - load(c, i)
    v = 0.0
    row = n + i * leg.n_coefs
    for k in range(leg.n_coefs):
        v = v * t + load(c, row + k)
    return v


@jit
def has_knee(model: int) -> bool:
    """Whether the leg model is a two-segment leg (its force comes from a knee torque)."""
    return model != SLIP and model != LEG_SPRING


@jit
def leg_spring_force(leg, l: float) -> float:
    """Force [N] of a leg without a knee at leg length l [m]: SLIP k*dl (eq. 4), or the
    data-defined leg spring S*y(dl/dl_full)."""
    if leg.model == SLIP:
        return leg.stiffness * (leg.l0 - l)
    return leg.stiffness * leg_curve(leg, l)


@jit
def j_curve(x: float) -> float:
    """Normalised "J"-curve spring force p(x) = F_s/F_max, x = l_s/l_max (eq. 7-8).

    p(x) = (-16 x^4 + 48 x^3 - 11 x^2 + 4 x)/25, Table 1's points through eq. 8.
    """
    return ((((-16.0 * x + 48.0) * x - 11.0) * x + 4.0) * x) / 25.0


@jit
def segment_length(l0: float, beta0: float) -> float:
    """Segment length L = l0/(2 sin(beta0/2)) so that the rest virtual leg is l0 [m]."""
    return l0 / (2.0 * math.sin(0.5 * beta0))


@jit
def knee_angle(l: float, L: float) -> float:
    """Knee angle beta [rad] of two equal segments L spanning the virtual leg l."""
    return 2.0 * math.asin(l / (2.0 * L))


@jit
def flexion_at_compression(compression: float, l0: float, beta0: float) -> float:
    """Knee flexion dbeta [rad] at virtual-leg compression dl/l0 (eq. 13, 14)."""
    L = segment_length(l0, beta0)
    return beta0 - knee_angle((1.0 - compression) * l0, L)


@jit
def knee_torque(leg, dbeta: float) -> float:
    """Knee spring torque tau [N m] at flexion dbeta [rad] of a two-segment leg.

    CONSTANT: tau = c*dbeta (eq. 5); JCURVE: tau = T*p(dbeta/dbeta30) (eq. 11, 12, 15);
    KNEE_SPRING: tau = S*y(dbeta/dbeta30), y the data-defined curve. The one place the
    knee law is chosen (:func:`leg_force`, :func:`stance_derivs`).
    """
    if leg.model == CONSTANT:
        return leg.stiffness * dbeta
    if leg.model == JCURVE:
        return leg.stiffness * j_curve(dbeta * (1.0 / leg.dbeta30))
    return leg.stiffness * knee_curve(leg, dbeta)


@jit
def leg_force(leg, l: float) -> float:
    """Virtual-leg force F_leg(l) [N] along foot->mass at leg length l [m] (eq. 4, 6, 10).

    The flexion is geometric, dbeta = beta0 - beta(l), with the rest angle
    beta0 = beta(l0) (eq. 13), so that the force vanishes at l0. For l > l0 the
    smooth extension of each law is returned (the leg has lifted off by then).
    """
    if not has_knee(leg.model):
        return leg_spring_force(leg, l)
    half = l / (2.0 * leg.L)
    tau = knee_torque(leg, knee_angle(leg.l0, leg.L) - 2.0 * math.asin(half))
    # eq. 10: tau*l/(L^2 sin beta) == tau/(L cos(beta/2)), cos(beta/2) = sqrt(1-half^2)
    return tau / (leg.L * math.sqrt(1.0 - half * half))


@jit
def stance_derivs(x: float, y: float, u: float, w: float, dbeta: float, leg):
    """Stance accelerations (ax, ay) [m/s^2] and knee flexion rate dbeta' [rad/s].

    The mass at (x, y) [m] relative to the foot, velocity (u, w) [m/s]:
    a = F_leg/(m l) * r - g y_hat (eq. 4, 9, 10). The knee legs carry their flexion
    dbeta = beta0 - beta [rad] as a state, dbeta' = -l'/(L cos(beta/2)) (from
    l = 2 L sin(beta/2), eq. 13), so that no asin is needed; the force is then
    F = tau(dbeta)/(L cos(beta/2)), cos(beta/2) = sqrt(1 - l^2/(4 L^2)). Same law as
    :func:`leg_force` when dbeta is the geometric flexion. SLIP: dbeta' = 0.
    """
    r2 = x * x + y * y
    l = math.sqrt(r2)
    if not has_knee(leg.model):
        s = leg_spring_force(leg, l) / (leg.m * l)
        return s * x, s * y - leg.g, 0.0
    L = leg.L
    c = math.sqrt(1.0 - r2 * (0.25 / (L * L)))
    inv = 1.0 / (l * c)
    s = knee_torque(leg, dbeta) * inv * (1.0 / (leg.m * L))
    return s * x, s * y - leg.g, -(x * u + y * w) * inv * (1.0 / L)


@jit
def leg_force_array(leg, l: np.ndarray) -> np.ndarray:
    """``leg_force`` over an array of leg lengths [m] -> forces [N]."""
    out = np.empty(l.shape[0])
    for i in range(l.shape[0]):
        out[i] = leg_force(leg, l[i])
    return out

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

from ._jit import ProcessLocal, constant_buffer, jit, load, operation, record

SLIP = 0
CONSTANT = 1
JCURVE = 2
#: a two-segment leg whose knee spring is a curve given as data (``springs.Spring``)
KNEE_SPRING = 3
#: a leg without a knee whose leg spring is a curve given as data
LEG_SPRING = 4

#: The stance state (x, y) [m] of the mass relative to the foot, (vx, vy) [m/s] and the
#: knee flexion dbeta = beta0 - beta [rad] (0 for SLIP): what the integrators advance.
State = namedtuple("State", "x y vx vy dbeta")
#: A stance point: the state and the rest of its derivative, the accelerations (ax, ay)
#: [m/s^2] and the flexion rate dbeta_rate [rad/s] (:func:`stance_derivs`); the
#: integrators' steps start and end on one, so that no stage recomputes the first.
StancePoint = namedtuple("StancePoint", State._fields + ("ax", "ay", "dbeta_rate"))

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
#: ``x_scale``, x per unit of the spring's elongation (1/dbeta30 [1/rad] for a knee
#: spring, 1/(0.3 l0) [1/m] for a leg spring: x = dbeta x_scale, or (l0 - l) x_scale;
#: a product, not a division, in the force); and ``piece``, the piece
#: the force is evaluated on (-1: the one holding x; ``kernels.stance`` locks it for each
#: integrator step, see :func:`with_piece`). An address, not
#: arrays: numba reference-counts the arrays of a record at every call it is passed to
#: (BENCHMARKS.md). The address is valid in the process that built the record
#: (``LegModel.kernel_leg()``, the only builder), so the record refuses to be pickled
#: (``_jit.ProcessLocal``). A record type of its own, so that the built-in laws' kernels
#: carry none of it.
_CURVE_FIELDS = ("curve", "n_pieces", "n_coefs", "x_scale", "piece")


class CurveLeg(ProcessLocal, namedtuple("CurveLeg", KernelLeg._fields + _CURVE_FIELDS)):
    __slots__ = ()


def curve_fields(breaks: np.ndarray, coefs: np.ndarray) -> tuple[int, int, int]:
    """CurveLeg's ``(curve, n_pieces, n_coefs)`` for a curve's pieces
    (``springs.Spring.pieces``): the buffer laid out as :func:`spring_curve` reads it."""
    curve = constant_buffer(np.concatenate([breaks, coefs.ravel()]))
    return curve, breaks.shape[0], coefs.shape[1]


# The leg operations that depend on the record type, each registered once for Python and
# for compiled code (``_jit.operation``): a KernelLeg's kernels hold no curve code.
@operation
def with_stiffness(leg, stiffness: float):
    """``leg`` with another stiffness (same units), e.g. k_tilde times the unit leg's."""
    return _curve_with_stiffness if record(leg) is CurveLeg else _kernel_with_stiffness


@operation
def knee_curve(leg, dbeta: float) -> float:
    """A data-defined knee spring's normalised force y(dbeta/dbeta30) (0 for a KernelLeg,
    whose laws are built in)."""
    return _knee_curve if record(leg) is CurveLeg else _no_knee_curve


@operation
def leg_curve(leg, l: float) -> float:
    """A data-defined leg spring's normalised force y(dl/(0.3 l0)) at length l [m] (0 for
    a KernelLeg)."""
    return _leg_curve if record(leg) is CurveLeg else _no_leg_curve


@operation
def with_piece(leg, piece: int):
    """``leg`` with its spring's force evaluated on piece ``piece`` of its curve alone,
    continued past the piece's ends (-1: on the piece holding x); a KernelLeg has no
    pieces and is returned as it is. ``kernels.stance`` locks the piece for each
    integrator step, so that a step sees a smooth force even where the curve is only C1
    (pchip's breakpoints), and ends the step where x leaves the piece (``pieces``)."""
    return curve_on_piece if record(leg) is CurveLeg else _same_leg


@jit(inline="always")
def _knee_curve(leg, dbeta):
    return spring_curve(leg, dbeta * leg.x_scale)


@jit(inline="always")
def _leg_curve(leg, l):
    return spring_curve(leg, (leg.l0 - l) * leg.x_scale)


@jit(inline="always")
def _no_knee_curve(leg, dbeta):
    return 0.0


@jit(inline="always")
def _no_leg_curve(leg, l):
    return 0.0


@jit(inline="always")
def _same_leg(leg, piece):
    return leg


@jit(inline="always")
def _kernel_with_stiffness(leg, stiffness):
    return KernelLeg(
        leg.model, stiffness, leg.l0, leg.L, leg.dbeta30, leg.m, leg.g, leg.max_compression
    )


@jit(inline="always")
def _curve_with_stiffness(leg, stiffness):
    return _curve_leg(leg, stiffness, leg.piece)


@jit(inline="always")
def curve_on_piece(leg, piece):
    """:func:`with_piece` of a CurveLeg (for code that only ever sees one)."""
    return _curve_leg(leg, leg.stiffness, piece)


@jit(inline="always")
def _curve_leg(leg, stiffness, piece):
    """A CurveLeg as ``leg`` with another stiffness and piece (numba has no _replace)."""
    return CurveLeg(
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
        leg.x_scale,
        piece,
    )


@jit(inline="always")
def piece_of(leg, x):
    """The piece of a CurveLeg's curve that holds x (the first or the last beyond the
    curve's ends; at a breakpoint the piece that starts there)."""
    i = 0
    while i + 1 < leg.n_pieces and x >= load(leg.curve, i + 1):
        i += 1
    return i


@jit(inline="always")
def piece_bounds(leg, piece):
    """The x range ``(lo, hi)`` of a CurveLeg's curve piece; the first piece reaches down
    to -inf and the last up to +inf (each is continued beyond the curve's ends)."""
    lo = load(leg.curve, piece) if piece > 0 else -math.inf
    hi = load(leg.curve, piece + 1) if piece + 1 < leg.n_pieces else math.inf
    return lo, hi


@jit(inline="always")
def spring_rate(leg, pt):
    """The rate x' [1/s] of a data-defined spring's coordinate at a stance point."""
    if leg.model == KNEE_SPRING:
        return pt.dbeta_rate * leg.x_scale
    l = math.sqrt(pt.x * pt.x + pt.y * pt.y)
    return -(pt.x * pt.vx + pt.y * pt.vy) / l * leg.x_scale


@jit(inline="always")
def spring_coordinate(leg, s):
    """A data-defined spring's coordinate x at a :data:`State` or :data:`StancePoint`
    ``s``: dbeta/dbeta30 for a knee spring, (l0 - l)/(0.3 l0) for a leg spring."""
    if leg.model == KNEE_SPRING:
        return s.dbeta * leg.x_scale
    return (leg.l0 - math.sqrt(s.x * s.x + s.y * s.y)) * leg.x_scale


@jit(inline="always")
def hermite(ga, da, gb, db, h, t):
    """``(value, d/ds)`` at s = t h of the cubic Hermite interpolant of g on [0, h]
    (values ga, gb and slopes da, db [per unit s] at its ends)."""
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
    return val, der


@jit
def hermite_root(ga, da, gb, db, h):
    """Root in [0, h] of the cubic Hermite interpolant of g (values ga < 0 <= gb, slopes da, db)."""
    s = h * (-ga) / (gb - ga)  # secant start
    for _ in range(6):
        val, der = hermite(ga, da, gb, db, h, s / h)
        if der == 0.0:
            break
        s = min(max(s - val / der, 0.0), h)
    return s


@jit(inline="always")
def spring_curve(leg, x: float) -> float:
    """A data-defined spring's normalised force y(x) (``springs``; a CurveLeg's curve):
    the piece holding x (the first or last one continued outside), or the leg's locked
    ``piece`` continued past its ends, a polynomial in x - x_i."""
    c = leg.curve
    n = leg.n_pieces
    i = leg.piece
    if i < 0:
        i = piece_of(leg, x)
    t = x - load(c, i)
    nc = leg.n_coefs
    row = n + i * nc
    # Estrin's scheme for the common degrees (pchip's cubics, the quartic through five
    # points): the force is on the critical path of every integrator stage, and Horner's
    # chain of dependent multiply-adds is twice as long (BENCHMARKS.md)
    if nc == 4:
        t2 = t * t
        return (load(c, row) * t + load(c, row + 1)) * t2 + (
            load(c, row + 2) * t + load(c, row + 3)
        )
    if nc == 5:
        t2 = t * t
        return (
            (load(c, row) * t + load(c, row + 1)) * t2 + (load(c, row + 2) * t + load(c, row + 3))
        ) * t + load(c, row + 4)
    v = 0.0
    for k in range(nc):
        v = v * t + load(c, row + k)
    return v


@jit
def has_knee(model: int) -> bool:
    """Whether the leg model is a two-segment leg (its force comes from a knee torque)."""
    return model != SLIP and model != LEG_SPRING


@jit
def leg_spring_force(leg, l: float) -> float:
    """Force [N] of a leg without a knee at leg length l [m]: SLIP k*dl (eq. 4), or the
    data-defined leg spring S*y(dl/(0.3 l0))."""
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
    """Stance accelerations (ax, ay) [m/s^2] and knee flexion rate dbeta' [rad/s]
    (:func:`stance_derivs_inlined`, as a call)."""
    return stance_derivs_inlined(x, y, u, w, dbeta, leg)


@jit(inline="always")
def stance_derivs_inlined(x: float, y: float, u: float, w: float, dbeta: float, leg):
    """Stance accelerations (ax, ay) [m/s^2] and knee flexion rate dbeta' [rad/s].

    The mass at (x, y) [m] relative to the foot, velocity (u, w) [m/s]:
    a = F_leg/(m l) * r - g y_hat (eq. 4, 9, 10). The knee legs carry their flexion
    dbeta = beta0 - beta [rad] as a state, dbeta' = -l'/(L cos(beta/2)) (from
    l = 2 L sin(beta/2), eq. 13), so that no asin is needed; the force is then
    F = tau(dbeta)/(L cos(beta/2)), cos(beta/2) = sqrt(1 - l^2/(4 L^2)). Same law as
    :func:`leg_force` when dbeta is the geometric flexion. SLIP: dbeta' = 0.

    Inlined into its callers (the DOP853 step for a data-defined spring, where it pays);
    the built-in legs' step calls :func:`stance_derivs`, which keeps their cold
    compile short.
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


@jit(inline="always")
def stance_point(x: float, y: float, vx: float, vy: float, dbeta: float, leg):
    """The :data:`StancePoint` of a state (m, m/s, rad): the state and its derivatives."""
    ax, ay, dbeta_rate = stance_derivs(x, y, vx, vy, dbeta, leg)
    return StancePoint(x, y, vx, vy, dbeta, ax, ay, dbeta_rate)


@jit
def leg_force_array(leg, l: np.ndarray) -> np.ndarray:
    """``leg_force`` over an array of leg lengths [m] -> forces [N]."""
    out = np.empty(l.shape[0])
    for i in range(l.shape[0]):
        out[i] = leg_force(leg, l[i])
    return out

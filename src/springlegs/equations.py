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

import numpy as np

from ._jit import jit

SLIP = 0
CONSTANT = 1
JCURVE = 2

#: coefficients of 25*p(x), highest power first (eq. 8 with F_max = l_max = 1)
J_POLY = (-16.0, 48.0, -11.0, 4.0, 0.0)


@jit
def j_curve(x: float) -> float:
    """Normalised "J"-curve spring force p(x) = F_s/F_max, x = l_s/l_max (eq. 7-8)."""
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
def leg_force(
    model: int, l: float, stiffness: float, l0: float, L: float, beta0: float, dbeta_ref: float
) -> float:
    """Virtual-leg force F_leg(l) [N] along foot->mass (eq. 4, 6, 10).

    ``stiffness`` is k [N/m] (SLIP), c [N m/rad] (CONSTANT) or T = F_max*R [N m]
    (JCURVE); ``dbeta_ref`` is dbeta30 [rad] (JCURVE only). For l > l0 the
    smooth extension of each law is returned (the leg has lifted off by then).
    """
    if model == SLIP:
        return stiffness * (l0 - l)
    half = l / (2.0 * L)
    dbeta = beta0 - 2.0 * math.asin(half)
    if model == CONSTANT:
        tau = stiffness * dbeta
    else:
        tau = stiffness * j_curve(dbeta / dbeta_ref)
    # eq. 10: tau*l/(L^2 sin beta) == tau/(L cos(beta/2)), cos(beta/2) = sqrt(1-half^2)
    return tau / (L * math.sqrt(1.0 - half * half))


@jit
def stance_derivs(
    x: float,
    y: float,
    u: float,
    w: float,
    dbeta: float,
    model: int,
    stiffness: float,
    l0: float,
    L: float,
    dbeta_ref: float,
    m: float,
    g: float,
) -> tuple[float, float, float]:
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
    if model == SLIP:
        s = stiffness * (l0 - l) / (m * l)
        return s * x, s * y - g, 0.0
    c = math.sqrt(1.0 - r2 * (0.25 / (L * L)))
    inv = 1.0 / (l * c)
    if model == CONSTANT:
        tau = stiffness * dbeta
    else:
        tau = stiffness * j_curve(dbeta * (1.0 / dbeta_ref))
    s = tau * inv * (1.0 / (m * L))
    return s * x, s * y - g, -(x * u + y * w) * inv * (1.0 / L)


@jit
def leg_force_array(
    model: int, l: np.ndarray, stiffness: float, l0: float, L: float, beta0: float, dbeta_ref: float
) -> np.ndarray:
    """``leg_force`` over an array of leg lengths [m] -> forces [N]."""
    out = np.empty(l.shape[0])
    for i in range(l.shape[0]):
        out[i] = leg_force(model, l[i], stiffness, l0, L, beta0, dbeta_ref)
    return out

"""Apex return maps at fixed energy and their fixed points (spec §5, paper eq. 16)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _jit, kernels
from .errors import ParameterError
from .falls import Fall
from .models import LegModel, _finite
from .simulate import Y0, Integrator, _check_alpha0


def energy_of(model: LegModel, v0: float, y0: float = Y0) -> float:
    """Total energy E = m*v0^2/2 + m*g*y0 [J] of an apex (paper eq. 2)."""
    return 0.5 * model.m * v0 * v0 + model.m * model.g * y0


@dataclass(frozen=True)
class FixedPoint:
    y: float  #: apex height y* [m]
    slope: float  #: s = dy_{i+1}/dy_i at y* (eq. 16)
    stable: bool  #: |s| < 1 (the correct reading)
    stable_paper: bool  #: s < 1 (the paper's reading, §2.3)

    def as_dict(self) -> dict:
        return {
            "y": self.y,
            "slope": self.slope,
            "stable": self.stable,
            "stable_paper": self.stable_paper,
        }


@dataclass(frozen=True)
class ReturnMap:
    energy: float  #: [J]
    alpha0: float  #: [deg]
    y: np.ndarray  #: apex heights y_i [m]
    y_next: np.ndarray  #: y_{i+1} [m], NaN where the step falls
    fall: np.ndarray  #: fall code per y_i
    fixed_points: list[FixedPoint] = field(default_factory=list)


def _next_apex(
    model: LegModel, energy: float, y: float, alpha0_rad: float, integ: Integrator
) -> float:
    v2 = 2.0 * (energy / model.m - model.g * y)
    if v2 <= 0.0:
        return math.nan
    f, yn, _ = kernels.apex_step(y, math.sqrt(v2), alpha0_rad, model.kernel_leg(), integ.kernel())
    return yn if f == 0 else math.nan


def _slope(model, energy, y, a, integ, h0=1e-3, tol=1e-7) -> float:
    """Converged central finite difference of the map at y (halving h, Richardson)."""
    prev = math.nan
    h = h0
    for _ in range(12):
        fp = _next_apex(model, energy, y + h, a, integ)
        fm = _next_apex(model, energy, y - h, a, integ)
        d = (fp - fm) / (2.0 * h)
        if math.isfinite(prev) and math.isfinite(d) and abs(d - prev) < tol * max(1.0, abs(d)):
            return d + (d - prev) / 3.0  # Richardson for the O(h^2) error
        prev = d
        h *= 0.5
    return prev


#: default span of the apex heights above the touchdown height [l0] and number of points
Y_SPAN = 1.5
N_Y = 600


#: the default map's top, a hair below E/(m g) (there the apex has no speed to step with)
_BELOW_TOP = 1.0 - 1e-9


def _no_speed_left(model: LegModel, energy: float) -> float:
    """E/(m g) [m]: the apex height at which all of the energy ``energy`` [J] is potential."""
    return energy / (model.m * model.g)


def return_map(
    model: LegModel,
    alpha0: float,
    energy: float,
    y_min: float | None = None,
    y_max: float | None = None,
    n: int = N_Y,
    integrator: Integrator = Integrator(),
    span: float = Y_SPAN,
) -> ReturnMap:
    """Return map y_{i+1}(y_i) at fixed energy and its fixed points (spec §5, eq. 16).

    Parameters
    ----------
    model : LegModel
    alpha0 : float
        Angle of attack [deg], in (0, 90].
    energy : float
        Total energy E [J]; it must lift the body above the touchdown height.
    y_min, y_max : float or None
        Apex heights [m] of the map. Defaults: from the touchdown height
        y_td = l0*sin(alpha0) to y_td + span*l0, at most E/(m g) (all energy potential);
        ``y_max`` above E/(m g) raises ValueError.
    n : int
        Number of apex heights, >= 3.
    integrator : Integrator
    span : float
        Default extent of the map above y_td [l0].

    Returns
    -------
    ReturnMap
        ``y``, ``y_next`` [m] (NaN where the step falls), ``fall`` codes and
        ``fixed_points``: bracketed on the map and refined with brentq (xtol 1e-12 m),
        each with its slope s (a converged central difference) and both stability labels.
    """
    energy = _finite("energy", energy, 0.0)
    a_deg = _check_alpha0(alpha0)
    a = math.radians(a_deg)
    if not isinstance(n, (int, np.integer)) or n < 3:
        raise ParameterError("n", f"must be an integer >= 3, got {n!r}")
    y_top = _no_speed_left(model, energy)
    y_td = model.l0 * math.sin(a)
    if y_top <= y_td:
        raise ParameterError(
            "energy",
            f"E = {energy:g} J cannot lift the body above the touchdown height "
            f"l0*sin(alpha0) = {y_td:.6g} m (it needs E > m*g*y_td = "
            f"{model.m * model.g * y_td:.6g} J)",
            sep=": ",
        )
    lo = y_td if y_min is None else _finite("y_min", y_min, 0.0)
    if lo >= y_top:
        raise ParameterError(
            "y_min",
            f"must be below E/(m*g) = {y_top:.6g} m (the apex height with no speed "
            f"left at E = {energy:g} J), got {y_min!r}",
        )
    if y_max is None:
        hi = min(y_top * _BELOW_TOP, lo + _finite("span", span, 0.0) * model.l0)
    else:
        hi = _finite("y_max", y_max, lo)
        if hi > y_top:
            raise ParameterError(
                "y_max",
                f"must be at most E/(m*g) = {y_top:.6g} m (the apex height with no "
                f"speed left at E = {energy:g} J), got {y_max!r}",
            )
    ys = np.linspace(lo, hi, n)
    y_next = np.empty(n)
    fall = np.empty(n, dtype=np.int8)
    args = (energy, ys, a, model.kernel_leg(), integrator.kernel(), y_next, fall)
    _jit.call_kernel(kernels.return_map_kernel, kernels.return_map_kernel_serial, *args)
    from scipy.optimize import brentq  # here: the CLI imports this module for its defaults

    g = y_next - ys
    fps = []
    for i in range(n - 1):
        if not (np.isfinite(g[i]) and np.isfinite(g[i + 1])):
            continue
        if g[i] == 0.0 or g[i] * g[i + 1] < 0.0:
            if g[i] == 0.0:
                ystar = float(ys[i])
            else:
                ystar = brentq(
                    lambda y: _next_apex(model, energy, y, a, integrator) - y,
                    ys[i],
                    ys[i + 1],
                    xtol=1e-12,
                    rtol=1e-14,
                )
            s = _slope(model, energy, ystar, a, integrator)
            fps.append(FixedPoint(float(ystar), float(s), bool(abs(s) < 1.0), bool(s < 1.0)))
    return ReturnMap(energy, a_deg, ys, y_next, fall, fps)


def extended_map(
    model: LegModel, alpha0: float, energy: float, n: int, span: float, integrator: Integrator
):
    """:func:`return_map` on [y_td, y_td + span*l0] ([m]; ``n`` apex heights) and, while it
    has no fixed point, its continuation in further spans of the same spacing, up to
    E/(m g), the apex height with no speed left (a fixed point searched for wherever one
    can be). Returns (y, y_next, fall, fixed points, where the first span ends [m])."""
    rm = return_map(model, alpha0, energy, n=n, span=span, integrator=integrator)
    y, y_next, fall = list(rm.y), list(rm.y_next), list(rm.fall)
    fps = list(rm.fixed_points)
    first_end = float(rm.y[-1])
    y_top = _no_speed_left(model, energy) * _BELOW_TOP
    spacing = (rm.y[-1] - rm.y[0]) / (n - 1)
    while not fps and y[-1] < y_top:
        lo, hi = float(y[-1]), min(float(y[-1]) + span * model.l0, y_top)
        k = max(3, math.ceil((hi - lo) / spacing - 1e-9) + 1)
        seg = return_map(model, alpha0, energy, y_min=lo, y_max=hi, n=k, integrator=integrator)
        y += list(seg.y[1:])  # its first height is the last one already computed
        y_next += list(seg.y_next[1:])
        fall += list(seg.fall[1:])
        fps += seg.fixed_points
    return y, y_next, fall, fps, first_end


def fall_counts(fall) -> dict[str, int]:
    """How many y_i of a map fall (``fall``: its fall codes, e.g. ``ReturnMap.fall``), by
    reason name."""
    codes, counts = np.unique(np.asarray(fall), return_counts=True)
    return {Fall(int(c)).name: int(k) for c, k in zip(codes, counts, strict=True) if c != 0}

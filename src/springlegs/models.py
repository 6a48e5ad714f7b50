"""Leg models: parameters, validation and the stiffness normalisation (spec §1).

A :class:`LegModel` is built from the dimensionless reference stiffness
``k_tilde`` (k~10%, eq. 19) and scaled so that its leg force at 10 % compression
is ``k_tilde*m*g/l0 * 0.1*l0`` (eq. 17-19).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import equations as eq
from .errors import ParameterError
from .springs import Spring, spring_of

#: the paper's three legs, and "segmented": the two-segment leg with a knee spring given
#: as data (``spring``); "slip" with a ``spring`` is a leg spring given as data
MODELS = ("slip", "constant", "jcurve", "segmented")
MODEL_IDS = {
    "slip": eq.SLIP,
    "constant": eq.CONSTANT,
    "jcurve": eq.JCURVE,
    "segmented": eq.KNEE_SPRING,
}

#: defaults of the paper (§2.4): body mass [kg], gravity [m/s^2], rest leg length [m]
MASS = 80.0
GRAVITY = 9.81
L0 = 1.0
#: reference compression dl/l0 of the stiffness normalisation (eq. 17)
REFERENCE_COMPRESSION = 0.1
#: compression dl/l0 at which the J spring reaches l_max (eq. 14: 0.3*l0)
J_FULL_COMPRESSION = 0.3
#: compression dl/l0 beyond which a stance is a fall (§2.2.2, spec §2)
MAX_COMPRESSION = 0.3
#: default nominal knee angle [deg] when none is given for a two-segment leg
BETA0_DEFAULT = 115.0


def interval_text(low=None, high=None, low_open=True, high_open=True) -> str:
    """An interval as text, e.g. '(0, 180)' or '[0, inf)'."""
    lo_b = "(" if low_open else "["
    hi_b = ")" if high_open else "]"
    return f"{lo_b}{'-inf' if low is None else low}, {'inf' if high is None else high}{hi_b}"


def in_interval(v: float, low=None, high=None, low_open=True, high_open=True) -> bool:
    """``v`` is finite and inside the interval."""
    ok = math.isfinite(v)
    if ok and low is not None:
        ok = v > low if low_open else v >= low
    if ok and high is not None:
        ok = v < high if high_open else v <= high
    return ok


def _finite(name: str, value, low=None, high=None, low_open=True, high_open=True) -> float:
    """Return ``float(value)`` or raise ValueError naming ``name`` and the allowed range."""
    rng = interval_text(low, high, low_open, high_open)
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a finite number in {rng}, got {value!r}") from None
    if not in_interval(v, low, high, low_open, high_open):
        raise ParameterError(name, f"must be a finite number in {rng}, got {value!r}")
    return v


def check_model_name(model: str) -> str:
    """Return ``model`` if it is one of :data:`MODELS`, else raise ValueError."""
    if model not in MODELS:
        raise ParameterError("model", f"must be one of {', '.join(MODELS)}, got {model!r}")
    return model


#: LegModel's other numeric fields and their open bounds (None: unbounded)
_FIELD_BOUNDS = {
    "m": (0.0, None),
    "g": (0.0, None),
    "l0": (0.0, None),
    "max_compression": (0.0, 1.0),
    "reference_compression": (0.0, 1.0),
    "j_full_compression": (0.0, 1.0),
}


def check_leg(model: str, k_tilde: float, beta0=None, spring=None, **fields) -> dict:
    """The checks of a :class:`LegModel`, without building it (no compiled code runs, so a
    config can be validated cheaply): the checked values by field name, or ValueError naming
    the first bad one (``beta0`` None takes the default for a knee leg)."""
    check_model_name(model)
    spring = spring_of(spring)
    if model == "segmented" and spring is None:
        raise ParameterError(
            "spring_points", "is required for model 'segmented' (its knee spring as data)"
        )
    if model in ("constant", "jcurve") and spring is not None:
        raise ParameterError(
            "spring_points",
            f"model {model!r} has its own knee spring; for a curve given as data use model "
            "'segmented'",
            sep=": ",
        )
    out = {"spring": spring, "k_tilde": _finite("k_tilde", k_tilde, 0.0, None, low_open=False)}
    if model == "slip":
        if beta0 is not None:
            raise ParameterError(
                "beta0",
                f"has no meaning for model 'slip' (a leg without a knee), got {beta0!r}; "
                "leave it out",
            )
        out["beta0"] = None
    else:
        out["beta0"] = _finite("beta0", BETA0_DEFAULT if beta0 is None else beta0, 0.0, 180.0)
    for name, value in fields.items():
        if name not in _FIELD_BOUNDS:
            raise TypeError(f"check_leg() got an unexpected field {name!r}")
        if name == "max_compression" and value is None:
            out[name] = None  # no over-compression bound (a reading of the methods)
            continue
        low, high = _FIELD_BOUNDS[name]
        out[name] = _finite(name, value, low, high)
    if spring is not None:
        spring.check_curve(*spring_reach(model, out["beta0"], **fields))
    return out


def spring_reach(model: str, beta0, **fields) -> tuple[float, str]:
    """How far along its curve (x [1]) a data-defined spring of this leg can be stretched
    before the compression bound ends the stance (no bound: the leg's full compression),
    and that reason in words (:meth:`springs.Spring.check_curve`)."""
    bound = fields.get("max_compression", MAX_COMPRESSION)
    c = 1.0 if bound is None else float(bound)
    full = float(fields.get("j_full_compression", J_FULL_COMPRESSION))
    if model == "slip":  # the leg spring: x = (dl/l0) / full
        x = c / full
    else:  # the knee spring: x = dbeta / dbeta(full)
        l0, b0 = float(fields.get("l0", L0)), math.radians(beta0)
        x = eq.flexion_at_compression(c, l0, b0) / eq.flexion_at_compression(full, l0, b0)
    what = "no compression bound" if bound is None else f"the compression bound {c:g}"
    return x, f"{what} lets the leg stretch its spring to x = {x:.4g}"


@dataclass(frozen=True)
class LegModel:
    """One leg model with its normalised stiffness.

    Parameters
    ----------
    model : {"slip", "constant", "jcurve", "segmented"}
    k_tilde : float
        Dimensionless reference stiffness k~10% (eq. 19), >= 0.
    beta0 : float or None
        Nominal knee angle beta0 [deg] in (0, 180) of a two-segment leg (None: the
        default, 115). SLIP has no knee: its ``beta0`` is None, and giving one raises.
    spring : springs.Spring or None
        The spring curve as data: the knee spring of "segmented" (required there), or
        the leg spring of "slip" (None: linear); the other models have their own.
    m, g, l0 : float
        Mass [kg], gravity [m/s^2], rest leg length [m].
    max_compression : float or None
        Fall bound on dl/l0 during stance, in (0, 1); None: no bound (the stance then
        ends only by lift-off or another fall, e.g. the mass reaching the ground).
    """

    model: str
    k_tilde: float
    beta0: float | None = None
    m: float = MASS
    g: float = GRAVITY
    l0: float = L0
    max_compression: float | None = MAX_COMPRESSION
    reference_compression: float = REFERENCE_COMPRESSION
    j_full_compression: float = J_FULL_COMPRESSION
    spring: Spring | None = None
    # derived (set in __post_init__)
    model_id: int = field(init=False)
    L: float = field(init=False)
    dbeta30: float = field(init=False)
    stiffness: float = field(init=False)

    def __post_init__(self):
        set_ = object.__setattr__
        fields = {f: getattr(self, f) for f in _FIELD_BOUNDS}
        for k, v in check_leg(self.model, self.k_tilde, self.beta0, self.spring, **fields).items():
            set_(self, k, v)
        leg_spring = self.model == "slip" and self.spring is not None
        set_(self, "model_id", eq.LEG_SPRING if leg_spring else MODEL_IDS[self.model])
        # SLIP's force does not use the knee geometry; it gets the default one so that
        # the kernels receive plain floats
        b0 = math.radians(BETA0_DEFAULT if self.beta0 is None else self.beta0)
        set_(self, "L", eq.segment_length(self.l0, b0))
        set_(
            self,
            "dbeta30",
            self.beta0_rad - eq.knee_angle((1.0 - self.j_full_compression) * self.l0, self.L),
        )
        # eq. 17-19: F(0.1 l0) = k10 * 0.1 l0 with k10 = k_tilde m g / l0
        # (stiffness is linear in k_tilde; computed as k_tilde * stiffness(k_tilde=1) so
        # that grid kernels, which scale the unit stiffness, get bit-identical values)
        target_1 = self.m * self.g / self.l0 * self.reference_compression * self.l0
        unit = eq.leg_force(self._kernel_leg(1.0), (1.0 - self.reference_compression) * self.l0)
        set_(self, "stiffness", self.k_tilde * (target_1 / unit))

    @property
    def beta0_rad(self) -> float:
        """beta0 [rad] as the geometry gives it back, 2*asin(l0/(2L)).

        Equal to radians(beta0) up to rounding, but makes dbeta(l0) exactly 0,
        so the leg force vanishes at the rest length.
        """
        return 2.0 * math.asin(self.l0 / (2.0 * self.L))

    @property
    def k10(self) -> float:
        """Reference stiffness k10% = k_tilde*m*g/l0 [N/m] (eq. 19)."""
        return self.k_tilde * self.m * self.g / self.l0

    @property
    def force_10(self) -> float:
        """Leg force at the reference compression, F10% [N] (eq. 17)."""
        return self.k10 * self.reference_compression * self.l0

    def _kernel_leg(self, stiffness: float):
        scalars = (
            self.model_id,
            float(stiffness),
            self.l0,
            self.L,
            self.dbeta30,
            self.m,
            self.g,
            math.inf if self.max_compression is None else self.max_compression,
        )
        if self.spring is None:
            return eq.KernelLeg(*scalars)
        curve = eq.curve_fields(*self.spring.pieces())
        # x per unit of elongation: of the knee's flexion (x = 1 at dbeta30) or of the leg
        x_full = self.j_full_compression * self.l0 if self.model_id == eq.LEG_SPRING else None
        x_scale = 1.0 / (self.dbeta30 if x_full is None else x_full)
        return eq.CurveLeg(*scalars, *curve, x_scale, -1)

    def kernel_leg(self):
        """The leg as the one record the compiled kernels take: an
        :class:`equations.KernelLeg`, or a :class:`equations.CurveLeg` when its spring
        is a curve given as data."""
        return self._kernel_leg(self.stiffness)

    def force(self, compression) -> np.ndarray | float:
        """Virtual-leg force F_leg [N] at compression dl/l0 in [0, 1) (vectorised).

        Raises ValueError for a compression outside [0, 1) or not finite.
        """
        x = np.asarray(compression, dtype=float)
        if not np.all(np.isfinite(x)) or np.any(x < 0.0) or np.any(x >= 1.0):
            raise ParameterError(
                "compression", f"must be finite and in [0, 1), got {compression!r}"
            )
        l = (1.0 - x.ravel()) * self.l0
        f = eq.leg_force_array(self.kernel_leg(), l).reshape(x.shape)
        return float(f) if f.ndim == 0 else f


def leg(model: str, k_tilde: float, beta0: float | None = None, spring=None, **kw) -> LegModel:
    """Build a leg model normalised at 10 % compression (eq. 17-19).

    Parameters
    ----------
    model : {"slip", "constant", "jcurve", "segmented"}
        SLIP, or the two-segment leg with a constant, "J"-curve or data-defined knee spring.
    k_tilde : float
        Dimensionless reference stiffness k~10% [1], >= 0 (eq. 19).
    beta0 : float or None
        Nominal knee angle [deg] in (0, 180) of a two-segment leg; None takes 115.
        SLIP has no knee: giving one raises ValueError.
    spring : springs.Spring, dict or None
        A spring curve as data (``{"points": [[x, y], ...], "interpolation": ...}``): the
        knee spring of "segmented", or the leg spring of "slip".
    **kw
        Other :class:`LegModel` fields: ``m`` [kg], ``g`` [m/s^2], ``l0`` [m],
        ``max_compression`` [1 of l0].

    Returns
    -------
    LegModel
        Frozen; ``force(compression)`` gives the leg force [N], ``kernel_leg()`` the
        compiled kernels' leg record.
    """
    return LegModel(model, k_tilde, beta0, spring=spring, **kw)

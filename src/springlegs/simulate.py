"""Python API over the kernels: one step, steps-to-fall for a point and a grid.

Angles are in degrees, heights in m, speeds in m/s.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass

import numpy as np

from . import _jit, kernels
from .errors import ParameterError
from .falls import Fall
from .integrators import METHODS, Rk4
from .models import LegModel, _finite, leg
from .springs import spring_of

#: defaults of the paper / spec §2-3
MAX_STEPS = 50
Y0 = 1.0
#: dtypes of the stored grids; max_steps is bounded by what ``steps`` holds
STEPS_DTYPE = np.int16
FALL_DTYPE = np.int8
MAX_STEPS_LIMIT = int(np.iinfo(STEPS_DTYPE).max)
#: bytes one (v0, k_tilde, alpha0) cell costs while a sweep is built and written: steps and
#: fall, each held up to three times (the batch result, the sweep array, the store encoding)
BYTES_PER_CELL = 3 * (np.dtype(STEPS_DTYPE).itemsize + np.dtype(FALL_DTYPE).itemsize)
#: fraction of the available memory a sweep may take
MEMORY_FRACTION = 0.5


@dataclass(frozen=True)
class Integrator:
    """Stance integrator settings: the method and its tolerances or step.

    ``method`` "dop853" (the default: DOP853, rtol/atol as scipy's), "dp54"
    (Dormand-Prince 5(4) with MATLAB ode45's error control: rtol/atol are RelTol/AbsTol)
    or "rk4" (classical fixed-step RK4 with step ``dt`` [s]; rtol/atol unused). See
    ``integrators`` for each method's error norm and step control.
    """

    rtol: float = kernels.RTOL
    atol: float = kernels.ATOL
    method: str = "dop853"
    dt: float | None = None

    def __post_init__(self):
        if self.method not in METHODS:
            raise ParameterError(
                "method", f"must be one of {', '.join(METHODS)}, got {self.method!r}"
            )
        if self.method == "rk4":
            if self.dt is None:
                raise ParameterError("dt", "must be given for method rk4 (its fixed step [s])")
            _finite("dt", self.dt, 0.0, 1.0)
        elif self.dt is not None:
            raise ParameterError(
                "dt", f"is the fixed step of rk4; method {self.method} adapts its step"
            )
        _finite("rtol", self.rtol, 0.0, 1.0)
        _finite("atol", self.atol, 0.0, 1.0)

    def kernel(self):
        """The record the compiled kernels take (``integrators.Dop853``, ``Dp54``, ``Rk4``)."""
        if self.method == "rk4":
            return Rk4(float(self.dt))
        return METHODS[self.method](float(self.rtol), float(self.atol))

    def as_dict(self) -> dict:
        """rtol and atol, plus method and dt when not the default DOP853 (so the default's
        sweep hashes are those of before the other methods existed)."""
        out = {"rtol": float(self.rtol), "atol": float(self.atol)}
        if self.method != "dop853":
            out["method"] = self.method
        if self.dt is not None:
            out["dt"] = float(self.dt)
        return out


@dataclass(frozen=True)
class Grid:
    """The (k_tilde x alpha0) grid of a steps-to-fall map (spec §3).

    ``n_k`` equidistant k_tilde from ``k_min`` to ``k_max`` and ``n_alpha``
    equidistant alpha0 [deg] from ``alpha_min`` to ``alpha_max``.
    """

    k_min: float = 0.0
    k_max: float = 50.0
    n_k: int = 64
    alpha_min: float = 30.0
    alpha_max: float = 90.0
    n_alpha: int = 64

    def __post_init__(self):
        for name in ("n_k", "n_alpha"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 2:
                raise ParameterError(name, f"must be an integer >= 2, got {v!r}")
        _finite("k_min", self.k_min, 0.0, None, low_open=False)
        _finite("k_max", self.k_max, self.k_min, None)
        _finite("alpha_min", self.alpha_min, 0.0, 90.0, high_open=False)
        _finite("alpha_max", self.alpha_max, self.alpha_min, 90.0, high_open=False)

    @property
    def k_tilde(self) -> np.ndarray:
        return np.linspace(self.k_min, self.k_max, self.n_k)

    @property
    def alpha0(self) -> np.ndarray:
        return np.linspace(self.alpha_min, self.alpha_max, self.n_alpha)

    def as_dict(self) -> dict:
        return asdict(self)


def sweep_parameters(
    model: str,
    beta0: float | None,
    grid: Grid,
    max_steps: int,
    y0: float,
    integrator: Integrator,
    max_compression: float,
    spring=None,
) -> dict:
    """The parameters that decide the values of a sweep, in one canonical form.

    Numbers are typed (floats as floats), so that ``config_hash`` of the result is the
    same whether it is built from a config file (``beta0: 115``) or from a store's attrs.
    A spring curve given as data (``springs.Spring`` or its dict) adds the key ``spring``
    (points and interpolation); the paper's legs have none, so their hash is unchanged.
    """
    out = {
        "model": str(model),
        "beta0": None if beta0 is None else float(beta0),
        "max_compression": None if max_compression is None else float(max_compression),
        "grid": {
            "k_min": float(grid.k_min),
            "k_max": float(grid.k_max),
            "n_k": int(grid.n_k),
            "alpha_min": float(grid.alpha_min),
            "alpha_max": float(grid.alpha_max),
            "n_alpha": int(grid.n_alpha),
        },
        "max_steps": int(max_steps),
        "y0": float(y0),
        "integrator": integrator.as_dict(),
    }
    curve = spring_of(spring)
    if curve is not None:
        out["spring"] = curve.as_dict()
    return out


@dataclass(frozen=True)
class StepResult:
    fall: Fall
    y_apex: float
    vx_apex: float


@dataclass(frozen=True)
class PointResult:
    steps: int
    fall: Fall
    apex_heights: np.ndarray  # [m], length steps + 1 (first = y0)


def _check_max_steps(max_steps) -> int:
    """``max_steps`` as an int in [1, MAX_STEPS_LIMIT] (what the int16 ``steps`` holds)."""
    if (
        isinstance(max_steps, bool)
        or not isinstance(max_steps, (int, np.integer))
        or not 1 <= max_steps <= MAX_STEPS_LIMIT
    ):
        raise ParameterError(
            "max_steps",
            f"must be an integer in [1, {MAX_STEPS_LIMIT}] (the stored steps are "
            f"int16), got {max_steps!r}",
        )
    return int(max_steps)


def available_memory() -> int:
    """Memory available to a new allocation [bytes] (MemAvailable, else physical memory)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_cells_fit(n_cells: int, what: str = "the sweep") -> None:
    """Raise ValueError when ``n_cells`` grid cells would not fit in memory.

    The estimate is :data:`BYTES_PER_CELL` per cell against :data:`MEMORY_FRACTION` of
    :func:`available_memory`, so a request that cannot succeed stops before any work.
    """
    need = int(n_cells) * BYTES_PER_CELL
    have = int(MEMORY_FRACTION * available_memory())
    if need > have:
        raise ParameterError(
            "grid",
            f"{what} has {int(n_cells):.3g} cells (speeds x n_k x n_alpha) and needs about "
            f"{need / 2**30:.3g} GiB, more than {have / 2**30:.3g} GiB ({MEMORY_FRACTION:.0%} "
            "of the memory available); use fewer speeds or a coarser grid",
            sep=": ",
        )


def check_speeds(v0s) -> np.ndarray:
    """Speeds v0 [m/s] as a 1-d float array: finite, > 0, not empty, no duplicates."""
    v = np.atleast_1d(np.asarray(v0s, dtype=float))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError("v0", "must be a non-empty list of speeds [m/s]")
    for x in v:
        _finite("v0", x, 0.0)
    u, counts = np.unique(v, return_counts=True)
    if (counts > 1).any():
        dup = ", ".join(f"{x:g}" for x in u[counts > 1])
        raise ParameterError("v0", f"lists a speed more than once: {dup} m/s", sep=" ")
    return np.ascontiguousarray(v)


def _check_alpha0(alpha0) -> float:
    return _finite("alpha0", alpha0, 0.0, 90.0, high_open=False)


def apex_step(
    model: LegModel, y_apex: float, vx: float, alpha0: float, integrator: Integrator = Integrator()
) -> StepResult:
    """One apex-to-apex step (spec §2). alpha0 in degrees."""
    y_apex = _finite("y_apex", y_apex, 0.0)
    vx = _finite("vx", vx, 0.0)
    a = math.radians(_check_alpha0(alpha0))
    f, y, v = kernels.apex_step(y_apex, vx, a, model.kernel_leg(), integrator.kernel())
    return StepResult(Fall(f), y, v)


def steps_to_fall(
    model: LegModel,
    v0: float,
    alpha0: float,
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    early_exit: bool = True,
) -> PointResult:
    """Steps-to-fall of one (k_tilde, alpha0) point (spec §2).

    Parameters
    ----------
    model : LegModel
        The leg (its ``k_tilde`` fixes the stiffness).
    v0 : float
        Horizontal speed at the first apex [m/s], > 0.
    alpha0 : float
        Angle of attack from the horizontal [deg], in (0, 90].
    max_steps : int
        Steps counted, in [1, 32767]; a run that completes them is stable.
    y0 : float
        Height of the first apex [m], > 0.
    integrator : Integrator
        Stance integrator tolerances.
    early_exit : bool
        Count a run whose apex height repeats (to 1e-12 m) as completing its steps.

    Returns
    -------
    PointResult
        ``steps`` (successful steps), ``fall`` (:class:`Fall`, NONE when all ran) and
        ``apex_heights`` [m], ``steps + 1`` values starting with ``y0``.
    """
    v0 = _finite("v0", v0, 0.0)
    y0 = _finite("y0", y0, 0.0)
    max_steps = _check_max_steps(max_steps)
    a = math.radians(_check_alpha0(alpha0))
    apex = np.empty(max_steps + 1)
    _jit.announce_first_compile(kernels.steps_to_fall)
    n, f, _d1, _d2 = kernels.steps_to_fall(
        y0,
        v0,
        a,
        model.kernel_leg(),
        integrator.kernel(),
        max_steps,
        early_exit,
        apex,
    )
    return PointResult(int(n), Fall(f), apex[: n + 1].copy())


def grid_at_speed(
    model_name: str,
    beta0: float | None,
    v0: float,
    grid: Grid = Grid(),
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    early_exit: bool = True,
    threads: int | None = None,
    **leg_kw,
) -> tuple[np.ndarray, np.ndarray]:
    """Steps-to-fall over the (k_tilde x alpha0) grid at one v0 [m/s], parallel over cells.

    Parameters
    ----------
    model_name : {"slip", "constant", "jcurve", "segmented"}
        ``segmented``: the two-segment leg with a knee spring given as data (``spring`` in
        ``leg_kw``); ``slip`` takes one as its leg spring.
    beta0 : float or None
        Knee angle [deg] (None for SLIP, or the default 115 for a two-segment leg).
    v0 : float
        Speed at the first apex [m/s].
    grid : Grid
        The k_tilde [1] x alpha0 [deg] values (default: the paper's 64 x 64).
    max_steps, y0, integrator, early_exit
        As in :func:`steps_to_fall`.
    threads : int or None
        numba threads (None: all cores).
    **leg_kw
        Other leg fields (e.g. ``max_compression``, ``spring``).

    Returns
    -------
    steps, fall : numpy.ndarray
        int16 successful steps and int8 fall codes (:class:`Fall`), shape (n_k, n_alpha).
    """
    steps, fall = cells_at_speeds(
        model_name,
        beta0,
        [v0],
        grid.k_tilde,
        grid.alpha0,
        max_steps,
        y0,
        integrator,
        early_exit,
        threads,
        **leg_kw,
    )
    return steps[0], fall[0]


def cells_at_speed(
    model_name: str,
    beta0: float | None,
    v0: float,
    k_tilde,
    alpha0,
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    early_exit: bool = True,
    threads: int | None = None,
    convergence: bool = False,
    **leg_kw,
) -> tuple[np.ndarray, ...]:
    """Steps-to-fall on the outer product of the values ``k_tilde`` x ``alpha0`` [deg]:
    :func:`cells_at_speeds` at one speed (its arrays without the v0 axis)."""
    out = cells_at_speeds(
        model_name,
        beta0,
        [v0],
        k_tilde,
        alpha0,
        max_steps,
        y0,
        integrator,
        early_exit,
        threads,
        convergence,
        **leg_kw,
    )
    return tuple(x[0] for x in out)


def cells_at_speeds(
    model_name: str,
    beta0: float | None,
    v0s,
    k_tilde,
    alpha0,
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    early_exit: bool = True,
    threads: int | None = None,
    convergence: bool = False,
    **leg_kw,
) -> tuple[np.ndarray, ...]:
    """Steps-to-fall on speeds [m/s] x ``k_tilde`` x ``alpha0`` [deg], one parallel call.

    Returns ``(steps, fall)``, int16 / int8 arrays of shape (n_v0, n_k, n_alpha); with
    ``convergence`` also ``conv`` (n_v0, n_k, n_alpha, 2) [m]: each cell's final apex
    distance from a period-1 and a period-2 orbit (``kernels.steps_to_fall``).
    """
    v0s = check_speeds(v0s)
    y0 = _finite("y0", y0, 0.0)
    max_steps = _check_max_steps(max_steps)
    k_tilde = np.ascontiguousarray(k_tilde, dtype=float)
    alpha0 = np.ascontiguousarray(alpha0, dtype=float)
    unit = leg(model_name, 1.0, beta0, **leg_kw)
    shape = (v0s.size, k_tilde.size, alpha0.size)
    check_cells_fit(math.prod(shape))
    if threads is not None:
        _jit.set_threads(threads)
    steps = np.empty(shape, dtype=STEPS_DTYPE)
    fall = np.empty(shape, dtype=FALL_DTYPE)
    conv = np.full(shape + (2,), np.nan) if convergence else np.empty((0, 0, 0, 2))
    args = (
        y0,
        v0s,
        np.radians(alpha0),
        unit.kernel_leg(),
        k_tilde,
        integrator.kernel(),
        max_steps,
        early_exit,
        (steps, fall, conv),
    )
    _jit.call_kernel(kernels.steps_to_fall_grid, kernels.steps_to_fall_grid_serial, *args)
    return (steps, fall, conv) if convergence else (steps, fall)


def sweep_cells(
    params: dict, v0s, integrator: Integrator | None = None, threads: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Steps-to-fall of one sweep (a :func:`sweep_parameters` dict) at the speeds [m/s].

    ``integrator`` replaces the sweep's own tolerances (e.g. to compare tolerances).
    Returns ``(steps, fall)`` as :func:`cells_at_speeds`.
    """
    g = Grid(**params["grid"])
    return cells_at_speeds(
        params["model"],
        params["beta0"],
        v0s,
        g.k_tilde,
        g.alpha0,
        params["max_steps"],
        params["y0"],
        integrator or Integrator(**params["integrator"]),
        threads=threads,
        max_compression=params["max_compression"],
        spring=params.get("spring"),
    )

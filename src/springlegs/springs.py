"""A spring curve as data: force-elongation points and an interpolation.

Units are normalised: x is the elongation over the elongation at the reference full
compression (30 % virtual-leg compression: the knee spring's l_s/l_max, eq. 14, or
dl/(0.3 l0) for a leg spring), y the force over the force at x = 1. The paper's legs are
special cases: the J curve is Table 1's five points with ``polynomial`` (eq. 7-8), the
constant knee spring and SLIP the points (0, 0), (1, 1).

A curve is a piecewise polynomial in the local coordinate x - x_i of each piece (the
compiled kernels evaluate it with Horner, ``equations.spring_curve``):

* ``polynomial``: the unique polynomial of degree n-1 through the n points, one piece;
* ``pchip``: the monotone piecewise cubic (Fritsch-Carlson, scipy's PchipInterpolator),
  for measured curves.

Extrapolation, the same rule for both: outside [x_0, x_n] the first or last piece is
continued (a polynomial stays the polynomial; pchip continues its end cubic). The leg
reaches x > 1 only beyond the 30 % compression (a fall with the default bound) and x < 0
only beyond its rest length, after lift-off.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError

INTERPOLATIONS = ("polynomial", "pchip")
#: the largest condition number of a polynomial's Vandermonde system accepted: beyond it
#: the coefficients lose more than 8 of float64's 16 digits (from about 11 points evenly
#: spaced on [0, 1]); the error suggests pchip
MAX_CONDITION = 1e8
#: slopes [y per x] below -SLOPE_TOL count as falling (rounding of a flat stretch is not)
SLOPE_TOL = 1e-9


class SpringError(ParameterError):
    """A spring curve that cannot be used; the message names the point. ``name`` is the
    library's parameter (``spring_points``, ``interpolation``, ``spring``), ``message``
    what is wrong with it."""

    def __init__(self, name: str, message: str):
        super().__init__(name, message, sep=": ")


def parse_points(text: str) -> tuple[tuple[float, float], ...]:
    """``"0,0 0.25,0.04 1,1"`` -> ((0, 0), (0.25, 0.04), (1, 1))."""
    pts = []
    for i, item in enumerate(text.split()):
        xs = item.split(",")
        try:
            if len(xs) != 2:
                raise ValueError
            pts.append((float(xs[0]), float(xs[1])))
        except ValueError:
            raise SpringError(
                "spring_points", f"point {i + 1} {item!r} is not 'x,y' (two numbers)"
            ) from None
    return tuple(pts)


@dataclass(frozen=True)
class Spring:
    """Force-elongation points (x, y) in normalised units and their interpolation."""

    points: tuple[tuple[float, float], ...]
    interpolation: str = "polynomial"

    def __post_init__(self):
        try:
            pts = tuple((float(x), float(y)) for x, y in self.points)
        except (TypeError, ValueError):
            raise SpringError(
                "spring_points", f"expected (x, y) pairs of numbers, got {self.points!r}"
            ) from None
        object.__setattr__(self, "points", pts)
        if self.interpolation not in INTERPOLATIONS:
            raise SpringError(
                "interpolation",
                f"must be one of {', '.join(INTERPOLATIONS)}, got {self.interpolation!r}",
            )
        if len(pts) < 2:
            raise SpringError("spring_points", f"at least two points are needed, got {len(pts)}")
        for i, (x, y) in enumerate(pts):
            if not (math.isfinite(x) and math.isfinite(y)):
                raise SpringError("spring_points", f"point {i + 1} ({x:g}, {y:g}) is not finite")
        if pts[0] != (0.0, 0.0):
            raise SpringError(
                "spring_points",
                f"the first point must be (0, 0) (no force at rest), "
                f"got ({pts[0][0]:g}, {pts[0][1]:g})",
            )
        for i in range(1, len(pts)):
            (xa, ya), (xb, yb) = pts[i - 1], pts[i]
            if not xb > xa:
                raise SpringError(
                    "spring_points",
                    f"point {i + 1} x = {xb:g} is not above point {i}'s {xa:g} "
                    "(x must increase strictly)",
                )
            if yb < ya:
                raise SpringError(
                    "spring_points",
                    f"point {i + 1} y = {yb:g} is below point {i}'s {ya:g} "
                    "(the force must not fall as the spring stretches)",
                )
        if (1.0, 1.0) not in pts:
            raise SpringError(
                "spring_points",
                "the curve must pass through (1, 1) (y is the force over the "
                "force at x = 1, the elongation at 30 % compression)",
            )
        if self.interpolation == "polynomial" and len(pts) > 2:
            cond = np.linalg.cond(np.vander([x for x, _ in pts]))
            if not cond <= MAX_CONDITION:
                raise SpringError(
                    "spring_points",
                    f"a polynomial through {len(pts)} points is ill-conditioned (the "
                    f"condition number of its Vandermonde system is {cond:.2g}, above "
                    f"{MAX_CONDITION:.0e}: its coefficients would lose more than 8 of 16 "
                    "digits); use interpolation pchip",
                )
        self.check_curve(1.0)

    def check_curve(self, x_max: float, reach: str = "") -> None:
        """Raise SpringError unless the curve itself (not only its points) is finite and
        non-decreasing on [0, x_max]: on each piece, the slope's minimum (at the ends or
        where the slope's own derivative vanishes) is not below -SLOPE_TOL. ``reach``
        says why the curve is checked beyond x = 1 (the compression the leg can reach)."""
        breaks, coefs = self.pieces()
        ends = [*breaks[1:], math.inf]
        for x0, x1, c in zip(breaks, ends, coefs, strict=True):
            a, b = max(x0, 0.0), min(x1, x_max)
            if not a < b:
                continue
            d, dd = np.polyder(c), np.polyder(c, 2)  # empty for a constant (np.roots: none)
            t = [a - x0, b - x0]
            t += [z.real for z in np.roots(dd) if abs(z.imag) < 1e-12 and a < z.real + x0 < b]
            t = np.array(t)
            y, slope = np.polyval(c, t), np.polyval(d, t)
            if not (np.all(np.isfinite(y)) and np.all(np.isfinite(slope))):
                raise SpringError(
                    "spring_points",
                    f"the {self.interpolation} curve is not finite on [{a:g}, {b:g}]",
                )
            i = int(np.argmin(slope))
            if slope[i] < -SLOPE_TOL:
                lo, hi = self._falling(c, d, x0, a, b, t[i])
                if lo < 1.0:
                    where, fix = "", "use interpolation pchip (monotone between the points)"
                else:  # the continuation past the last point
                    where = f" ({reach})" if reach else ""
                    fix = (
                        "give points beyond x = 1, or a compression bound that ends the "
                        f"stance before x = {lo:.4g}"
                    )
                raise SpringError(
                    "spring_points",
                    f"the {self.interpolation} curve through the points falls on x in "
                    f"[{lo:.4g}, {hi:.4g}]{where}: its slope is {slope[i]:.3g} at x = "
                    f"{t[i] + x0:.4g}, so the force would fall as the spring stretches; {fix}",
                )

    @staticmethod
    def _falling(c, d, x0, a, b, t_min) -> tuple[float, float]:
        """The interval of x around ``t_min + x0`` in [a, b] where the slope is < 0."""
        r = sorted(z.real + x0 for z in np.roots(d) if abs(z.imag) < 1e-12)
        x = t_min + x0
        lo = max([a, *[z for z in r if z <= x]])
        hi = min([b, *[z for z in r if z >= x]])
        return lo, hi

    def pieces(self) -> tuple[np.ndarray, np.ndarray]:
        """``(breaks, coefs)``: the piece starts x_i (n_pieces,) and each piece's power
        coefficients in x - x_i, highest first (n_pieces, degree + 1), float64. Computed
        once per curve (every leg built from it, and every kernel call, reuses them; do
        not modify them)."""
        return self._pieces

    @functools.cached_property
    def _pieces(self) -> tuple[np.ndarray, np.ndarray]:
        x = np.array([p[0] for p in self.points])
        y = np.array([p[1] for p in self.points])
        if self.interpolation == "polynomial":
            # Vandermonde solve in x itself: the unique interpolating polynomial
            coefs = np.linalg.solve(np.vander(x), y)[None, :]
            return np.zeros(1), np.ascontiguousarray(coefs)
        from scipy.interpolate import PchipInterpolator

        # A secant slope below ~1e-308 overflows scipy's harmonic mean of slopes to inf,
        # whose limit, slope 0, is the right one; check_curve tests the curve after.
        with np.errstate(over="ignore"):
            c = PchipInterpolator(x, y).c  # (4, n - 1), highest first, local coordinate
        return np.ascontiguousarray(x[:-1]), np.ascontiguousarray(c.T)

    def __call__(self, x) -> np.ndarray:
        """The normalised force y(x), vectorised (the kernels' rule, for plots and tests)."""
        breaks, coefs = self.pieces()
        x = np.asarray(x, dtype=float)
        i = np.clip(np.searchsorted(breaks, x, side="right") - 1, 0, len(breaks) - 1)
        t = x - breaks[i]
        out = np.zeros_like(t)
        for k in range(coefs.shape[1]):
            out = out * t + coefs[i, k]
        return out

    def as_dict(self) -> dict:
        """The spring as a config or store attribute holds it."""
        return {"points": [list(p) for p in self.points], "interpolation": self.interpolation}


def spring_of(spec) -> Spring | None:
    """A :class:`Spring` from a config/attribute mapping ``{points, interpolation}``, a
    Spring, or None."""
    if spec is None or isinstance(spec, Spring):
        return spec
    if not isinstance(spec, dict) or "points" not in spec:
        raise SpringError("spring", f"expected {{points: [[x, y], ...]}}, got {spec!r}")
    return Spring(tuple(tuple(p) for p in spec["points"]), spec.get("interpolation", "polynomial"))

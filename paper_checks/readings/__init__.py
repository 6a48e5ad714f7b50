"""The readings study: every claim recomputed under other plausible readings of the methods.

A *reading* is one value per knob (config ``readings``): the over-compression bound, the
stability criterion, the stance integrator, g and the grid resolution. The design is the
one-at-a-time set around today's reading (the study's own, which stays the default) plus a
full factorial of the knobs that move any claim in the one-at-a-time set (less those in
``factorial_exclude``: the grid is the resolution study, varied one at a time).

The default run computes readings too, in the same terms and by the same path
(:func:`group_readings`, :func:`run_group_reading`): ``readings.noise``, knob values within
numerical noise of today's, whose largest change of a quantitative claim is its tolerance,
and ``readings.explain``, the readings a deviation's finding tries.

Each reading recomputes only what its claims need (``ComputeProvider``): the claim's own
speed for the per-speed claims, one k_tilde row at every speed for the speed ranges, and
for the highest / lowest stable speed a walk from today's value to the reading's
boundary (full maps at the speeds walked). Verdicts use the tolerances of checks.json
(rounding + the noise readings' sensitivity); claims counted in grid cells are compared
in grid-free units (stable region as an area in deg x k_tilde), so that readings on
other grids are comparable.

The package, by job: :mod:`.design` (the readings of the config and their design: one at
a time, the factorial, the chunks), :mod:`.measure` (every claim under one reading, and
the jobs), :mod:`.summary` (the matrix, the per-claim summary, the resolution study) and
:mod:`.render` (the report section and the files). Values are written by
:mod:`paper_checks.values`, as in the report.
"""

from .design import KNOBS, ReadingsError, check_readings, group_readings, without_layout
from .measure import (
    Context,
    curve_inputs,
    run_factorial_chunk,
    run_group_reading,
    run_one_at_a_time,
    study_context,
)
from .render import write_matrix

__all__ = [
    "KNOBS",
    "Context",
    "ReadingsError",
    "check_readings",
    "curve_inputs",
    "group_readings",
    "run_factorial_chunk",
    "run_group_reading",
    "run_one_at_a_time",
    "study_context",
    "without_layout",
    "write_matrix",
]

"""The readings study: every claim recomputed under other plausible readings of the methods.

A *reading* is one value per knob (config ``readings``): the over-compression bound, the
stability criterion, the stance integrator, g and the grid resolution. The design is the
one-at-a-time set around today's reading (the study's own, which stays the default) plus a
full factorial of the knobs that move any claim in the one-at-a-time set (less those in
``factorial_exclude``: the grid is the resolution study, varied one at a time).

Each reading recomputes only what its claims need (``ComputeProvider``): the claim's own
speed for the per-speed claims, one k_tilde row at every speed for the speed ranges, and
for the highest / lowest stable speed a walk from today's value to the reading's
boundary (full maps at the speeds walked). Verdicts use the tolerances of checks.json
(rounding + the noise variants' sensitivity); claims counted in grid cells are compared
in grid-free units (stable region as an area in deg x k_tilde), so that readings on
other grids are comparable.

The package, by job: :mod:`.design` (the readings of the config and their design: one at
a time, the factorial, the chunks), :mod:`.measure` (every claim under one reading, and
the jobs), :mod:`.summary` (the matrix, the per-claim summary, the resolution study) and
:mod:`.render` (the report section and the files). Values are written by
:mod:`paper_checks.values`, as in the report.
"""

from .design import KNOBS, ReadingsError, check_readings
from .measure import run_factorial_chunk, run_one_at_a_time
from .render import write_matrix

__all__ = [
    "KNOBS",
    "ReadingsError",
    "check_readings",
    "run_factorial_chunk",
    "run_one_at_a_time",
    "write_matrix",
]

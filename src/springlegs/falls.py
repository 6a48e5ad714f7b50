"""Fall reasons of one apex-to-apex step (spec §2).

A fall is a result, not an exception: kernels return one of these codes, with
``NONE`` (0) meaning the step (or the whole run) succeeded.
"""

from __future__ import annotations

from enum import IntEnum


class Fall(IntEnum):
    """Why a step failed. 0 means no fall."""

    NONE = 0
    #: apex height below the touchdown height l0*sin(alpha0): the leg cannot be placed
    APEX_BELOW_TOUCHDOWN = 1
    #: virtual-leg compression beyond ``max_compression``*l0 during stance
    OVER_COMPRESSION = 2
    #: horizontal speed reached zero or reversed during stance
    HORIZONTAL_REVERSAL = 3
    #: the point mass touched the ground (height <= 0) during stance
    GROUND_CONTACT = 4
    #: the leg reached its rest length with no upward speed (no flight phase)
    NO_UPWARD_SPEED_AT_LIFTOFF = 5
    #: the stance integrator could not finish (step size underflow or too many steps)
    INTEGRATION_FAILURE = 6
    #: a return map's energy leaves no horizontal speed at this apex height (E <= m g y)
    NO_SPEED_AT_APEX = 7


#: code -> name, stored in the attrs of every sweep store
FALL_NAMES = {int(f): f.name for f in Fall}


def fall_name(code: int) -> str | None:
    """Name of a fall code, ``None`` for no fall."""
    code = int(code)
    return None if code == 0 else Fall(code).name

"""Test helper: a leg of any model at a knee angle (SLIP takes none)."""

import springlegs as sl
from springlegs.springs import Spring

#: the knee spring the model "segmented" gets in tests that run every model: a smooth
#: curve (polynomial) that is neither of the paper's laws. (A pchip curve is only C1; its
#: stances, each step on one piece, have tests of their own in test_springs.py.)
TEST_SPRING = Spring(((0, 0), (0.5, 0.3), (1, 1)), "polynomial")


def leg_for(model, k_tilde, beta0, **kw):
    """``sl.leg`` with ``beta0`` dropped for SLIP, which has no knee, and a data-defined
    knee spring (:data:`TEST_SPRING`) for "segmented"."""
    if model == "segmented":
        kw.setdefault("spring", TEST_SPRING)
    return sl.leg(model, k_tilde, None if model == "slip" else beta0, **kw)

"""Test helper: a leg of any model at a knee angle (SLIP takes none)."""

import springlegs as sl


def leg_for(model, k_tilde, beta0, **kw):
    """``sl.leg`` with ``beta0`` dropped for SLIP, which has no knee."""
    return sl.leg(model, k_tilde, None if model == "slip" else beta0, **kw)

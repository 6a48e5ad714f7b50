"""How a claim's value is written, in one place: the report, the readings study's section
and its matrix all use these."""

from __future__ import annotations

import numpy as np


def fmt(v, units: str = "") -> str:
    """A measured value for the reader: none, yes/no, whole numbers without a decimal point,
    others to 2 decimals (3 significant digits below 0.01); a speed range [m/s] as "a–b",
    other lists (alpha1, alpha2) with commas."""
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (list, tuple)):
        if units == "m/s" and len(v) == 2:
            return f"{fmt(v[0])}–{fmt(v[1])}"
        return ", ".join(fmt(x) for x in v)
    if isinstance(v, float):
        if v.is_integer():
            return str(int(v))
        return f"{v:.2f}" if abs(v) >= 0.01 else f"{v:.3g}"
    return str(v)


#: how a bounded measured value is written (:func:`paper_checks.verdicts.bound_of`)
BOUND_SIGNS = {"at least": "≥ ", "at most": "≤ "}


def fmt_measured(v, units: str = "", bound: str | None = None) -> str:
    """A measured value as :func:`fmt` writes it, "≥ 100" when it is only a lower bound
    (``bound`` "at least": a highest stable speed at the sweep's top) and "≤ 3" when only an
    upper one ("at most": a lowest at its bottom)."""
    return BOUND_SIGNS.get(bound, "") + fmt(v, units)


def fmt_printed(v, units: str = "") -> str:
    """A published value as the paper prints it (3.8, not 3.80)."""
    if isinstance(v, float) and not isinstance(v, bool):
        return f"{v:g}"
    if isinstance(v, (list, tuple)):
        if units == "m/s" and len(v) == 2:
            return f"{fmt_printed(v[0])}–{fmt_printed(v[1])}"
        return ", ".join(fmt_printed(x) for x in v)
    return fmt(v, units)


def cell(v) -> str:
    """A value in a CSV cell: empty for none, true/false, lists joined by "/", floats to 10
    significant digits."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "/".join(cell(x) for x in v)
    if isinstance(v, float):
        return f"{v:.10g}"
    return str(v)


def plain(o):
    """``json.dumps``'s default: numpy scalars as Python numbers and booleans."""
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(type(o))

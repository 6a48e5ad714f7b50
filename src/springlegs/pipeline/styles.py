"""Figure styles derived from the study's configurations (no matplotlib import).

A configuration's line style follows its model, its colour its knee angle beta0
(one colour per beta0 across every figure of a study) and its label both, so a
configuration added to the config gets a style with no code change.
"""

from __future__ import annotations

from ..models import BETA0_DEFAULT

#: line style per leg model
MODEL_LINESTYLE = {"slip": ":", "constant": "--", "jcurve": "-", "segmented": "-."}
#: legend name per leg model
MODEL_LABEL = {"slip": "SLIP", "constant": "constant", "jcurve": "J-curve"}
#: line style of a spring given as data (``spring`` in the configuration)
DATA_LINESTYLE = "-."
#: colour of a leg without a knee
SLIP_COLOR = "black"
#: colours given to the study's knee angles in increasing order (then repeated)
PALETTE = (
    "tab:red",
    "tab:green",
    "tab:purple",
    "tab:blue",
    "tab:orange",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
)
#: leg keys other than model and beta0 that a label names when a configuration sets them
_EXTRA_LABEL = {"max_compression": "max compression"}


def beta0_of(leg: dict) -> float | None:
    """A configuration's knee angle [deg]: its beta0, the default for a knee leg, None for SLIP."""
    if leg["model"] == "slip":
        return None
    return float(leg.get("beta0", BETA0_DEFAULT))


def beta0_colors(beta0s) -> dict[float, str]:
    """One colour per knee angle [deg], by increasing angle from :data:`PALETTE`."""
    return {b: PALETTE[i % len(PALETTE)] for i, b in enumerate(sorted({float(b) for b in beta0s}))}


def configuration_style(name: str, leg: dict, colors: dict[float, str]) -> dict:
    """Matplotlib ``color``, ``ls`` and ``label`` of one configuration (``leg``: its config)."""
    model = leg["model"]
    b = beta0_of(leg)
    label = MODEL_LABEL.get(model, model)
    if "spring" in leg:  # a curve given as data: named by its configuration
        where = "leg" if model == "slip" else "knee"
        interp = leg["spring"].get("interpolation", "polynomial")
        label = f"{name} ({where} spring as data, {interp})"
    if b is not None:
        label += rf", $\beta_0$ = {b:g}°"
    label += "".join(f", {text} {leg[k]:g}" for k, text in _EXTRA_LABEL.items() if k in leg)
    return {
        "color": SLIP_COLOR if b is None else colors.get(b, "gray"),
        "ls": DATA_LINESTYLE if "spring" in leg else MODEL_LINESTYLE.get(model, "-"),
        "label": label,
    }


#: markers that tell apart configurations whose colour and line style coincide (the same
#: model and knee angle, or knee angles beyond the palette)
MARKERS = ("o", "s", "^", "v", "D", "x", "+", "*", "P", "X")


def styles(configurations: dict, colors: dict[float, str]) -> dict[str, dict]:
    """:func:`configuration_style` of every configuration, name -> style; a configuration
    whose colour and line style an earlier one has also gets a marker of its own (every
    few points), so no two draw alike."""
    out, seen = {}, {}
    for n, leg in configurations.items():
        st = configuration_style(n, leg, colors)
        marker = repeat_marker(seen, st["color"], st["ls"])
        if marker:
            st.update(marker=marker, markevery=0.1, ms=3)
        out[n] = st
    return out


def repeat_marker(seen: dict, color, ls) -> str | None:
    """The marker of a curve drawn in ``color`` and line style ``ls``: None for the first
    such curve, then one of :data:`MARKERS` each; ``seen`` counts the curves drawn so far,
    (colour, line style) -> number, and is updated."""
    k = seen.get((color, ls), 0)
    seen[(color, ls)] = k + 1
    return MARKERS[(k - 1) % len(MARKERS)] if k else None

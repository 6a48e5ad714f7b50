"""The paper's figures from stored results only (Agg backend, deterministic PDFs)."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from .. import metrics  # noqa: E402
from ..store import check_store, read_store  # noqa: E402
from . import styles  # noqa: E402

STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.2,
    "figure.dpi": 150,
    "pdf.fonttype": 42,
    "axes.grid": True,
    "grid.alpha": 0.3,
}


def _save(fig, out: str | Path) -> None:
    """Save a PDF with no creation date (byte-identical reruns)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(
        out,
        format="pdf",
        metadata={
            "CreationDate": None,
            "ModDate": None,
            "Producer": "springlegs",
            "Creator": "springlegs",
        },
    )
    plt.close(fig)


#: the most entries a row of a legend below the panels holds (:func:`_legend_outside`)
LEGEND_COLUMNS = 6


def _legend_outside(
    fig, ax, where: str = "right upper", max_rows: int = 20, max_cols: int = LEGEND_COLUMNS
) -> None:
    """The axes' legend beside the panels (constrained layout), never over the data and
    never past the figure's edges: one column per ``max_rows`` entries on the right, the
    figure wider if the legend leaves the panels less than half of it; below, up to
    ``max_cols`` columns, fewer if their labels are wider than the figure, and the figure
    taller by the rows that adds and until the panels' labels fit on it
    (:func:`_taller_until_on_canvas`). (Constrained layout shrinks the panels for a legend,
    never the legend: one wider than the figure would be cut off at its edges.)"""
    handles, labels = ax.get_legend_handles_labels()
    below = where.startswith("lower")
    ncol = min(len(labels), max_cols) if below else max(1, -(-len(labels) // max_rows))

    def place(ncol):
        return fig.legend(handles, labels, loc=f"outside {where}", ncol=ncol, frameon=False)

    legend = place(ncol)
    if not below:
        need = legend.get_window_extent().width / fig.dpi  # [in]
        if need > fig.get_figwidth() / 2:
            fig.set_figwidth(need + fig.get_figwidth() / 2)
        for _ in range(8):  # and the panel as wide as its title, which is centred on it
            fig.draw_without_rendering()
            over = ax.title.get_window_extent().x1 - legend.get_window_extent().x0  # [px]
            if over < 0:
                break
            fig.set_figwidth(fig.get_figwidth() + (2 * over + 4) / fig.dpi)
        return
    rows = -(-len(labels) // ncol)
    while ncol > 1 and legend.get_window_extent().width > fig.bbox.width:  # [px]
        legend.remove()
        ncol -= 1
        legend = place(ncol)
    added = -(-len(labels) // ncol) - rows
    if added:
        row = legend.get_window_extent().height / fig.dpi / (rows + added)  # [in]
        fig.set_figheight(fig.get_figheight() + added * row)
        _taller_until_on_canvas(fig)


def plot_fig4(
    forces_csv: str, out: str, beta0s, colors: dict[float, str], extra: dict | None = None
) -> None:
    """Fig. 4: normalised force-compression curves of every model at the knee angles
    ``beta0s`` [deg] (the columns of :func:`jobs.metrics.fig4_forces`), SLIP once, and of
    every configuration of ``extra`` (name -> leg: those the model x beta0 curves do not
    draw, ``config.fig4_extra_legs``), styled as in the other figures.

    ``colors``: beta0 -> colour (:func:`styles.beta0_colors`).
    """
    plt.rcParams.update(STYLE)
    f = metrics.read_csv(forces_csv)
    x = np.array([r["compression"] for r in f])
    extra = extra or {}
    n = 1 + 2 * len(beta0s) + len(extra)
    fig, ax = plt.subplots(figsize=(6.4, max(3.2, 0.6 + 0.14 * min(n, 20))), layout="constrained")
    slip = styles.configuration_style("slip", {"model": "slip"}, colors)
    ax.plot(x, [r[f"slip-{beta0s[0]:g}"] for r in f], **slip)
    for b in beta0s:
        for model in ("jcurve", "constant"):
            st = styles.configuration_style(model, {"model": model, "beta0": b}, colors)
            ax.plot(x, [r[f"{model}-{b:g}"] for r in f], **st)
    for name, st in styles.styles(extra, colors).items():
        ax.plot(x, [r[f"config:{name}"] for r in f], **st)
    ax.axvline(0.1, color="0.5", lw=0.6)
    ax.set_xlabel(r"virtual-leg compression $\Delta l / l_0$ [1]")
    ax.set_ylabel(r"normalised leg force $F_\mathrm{leg} / F_{10\%}$ [1]")
    ax.set_title("Fig. 4  normalised force–compression relationships")
    _legend_outside(fig, ax)
    _save(fig, out)


def _lone_points(ax, x, y, style: dict) -> None:
    """Mark the points of a line that have no drawn neighbour (a value between gaps, or a
    study of one speed): a line draws nothing through a single point."""
    y = np.asarray(y, dtype=float)
    shown = np.isfinite(y)
    lone = shown & ~np.r_[False, shown[:-1]] & ~np.r_[shown[1:], False]
    if lone.any():
        x = np.asarray(x, dtype=float)
        ax.plot(x[lone], y[lone], ls="none", marker="o", ms=3, color=style["color"])


def plot_fig5(
    per_speed: dict,
    per_k: dict,
    out: str,
    style: dict[str, dict],
    max_steps: int = 50,
    grid_shape=(64, 64),
) -> None:
    """Fig. 5: (a) speed range vs k_tilde, (b) alpha1/alpha2 vs speed, (c) stable cells.

    ``style``: configuration name -> line style (:func:`styles.styles`); ``max_steps``
    and ``grid_shape`` (n_k, n_alpha) label panel (c), as the config says.
    """
    plt.rcParams.update(STYLE)
    legend_rows = -(-len(per_k) // LEGEND_COLUMNS)  # the legend below the panels
    fig, axs = plt.subplots(1, 3, figsize=(10.5, 3.4 + 0.16 * legend_rows), layout="constrained")
    for name, path in per_k.items():
        rows = metrics.read_csv(path)
        k = np.array([r["k_tilde"] for r in rows])
        lo = np.array([r["v_low"] for r in rows], dtype=float)
        hi = np.array([r["v_high"] for r in rows], dtype=float)
        st = style[name]
        axs[0].plot(k, hi, **st)
        axs[0].plot(k, lo, color=st["color"], ls=st["ls"], lw=0.8)
        axs[0].fill_between(k, lo, hi, color=st["color"], alpha=0.08)
        _lone_points(axs[0], k, hi, st)
        _lone_points(axs[0], k, lo, st)
    axs[0].set_xlabel(r"dimensionless reference stiffness $\tilde{k}_{10\%}$ [1]")
    axs[0].set_ylabel(r"stable speed range $v_0$ [m/s] (upper: thick, lower: thin)")
    axs[0].set_title("(a) speed range of stable running")
    for name, path in per_speed.items():
        rows = metrics.read_csv(path)
        v = [r["v0"] for r in rows]
        st = style[name]
        axs[1].plot(v, [r["alpha1_deg"] for r in rows], **st)
        axs[1].plot(
            v,
            [r["alpha2_deg"] for r in rows],
            color=st["color"],
            ls=st["ls"],
            lw=0.6,
            marker=".",
            ms=2,
        )
        axs[2].plot(v, [r["stable_cells"] for r in rows], **st)
        _lone_points(axs[1], v, [r["alpha1_deg"] for r in rows], st)
        _lone_points(axs[2], v, [r["stable_cells"] for r in rows], st)
    axs[1].set_xlabel(r"speed $v_0$ [m/s]")
    axs[1].set_ylabel(r"$\alpha_1$ (line), $\alpha_2$ (dots) [deg]")
    axs[1].set_title("(b) tolerated range of the angle of attack")
    axs[2].set_xlabel(r"speed $v_0$ [m/s]")
    axs[2].set_ylabel(
        f"stable cells ({max_steps} steps) of the {grid_shape[0]}×{grid_shape[1]} grid"
    )
    axs[2].set_title("(c) size of the stable region")
    _legend_outside(fig, axs[0], "lower center")
    _save(fig, out)


def plot_fig6(
    stores: dict,
    out: str,
    shown_speeds: list[float],
    style: dict[str, dict],
    expected: dict | None = None,
    speeds: list[float] | None = None,
) -> None:
    """Fig. 6: steps-to-fall maps over (alpha0, k_tilde), one row per configuration
    (``stores``: name -> store, in the config's order), one column per speed of
    ``shown_speeds`` [m/s] (the paper's: 7, 29 and 36).

    ``style`` names the rows (:func:`styles.styles`). With ``expected`` (name -> sweep
    parameters) each store is first checked against the configuration (and against
    ``speeds`` [m/s]).
    """
    plt.rcParams.update(STYLE)
    ds = {n: read_store(p) for n, p in stores.items()}
    if expected is not None:
        for n, d in ds.items():
            check_store(d, stores[n], expected[n], speeds)
    rows, cols = len(ds), len(shown_speeds)
    fig, axs = plt.subplots(
        rows,
        cols,
        figsize=(2.4 * cols + 1.6, 2.2 * rows + 0.4),
        sharex=True,
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    im = None
    for row, name in zip(axs, ds, strict=True):
        # the configuration names its row (wrapped: a data spring's label is long)
        label = "\n".join(textwrap.wrap(style[name]["label"], 30, break_on_hyphens=False))
        row[0].set_ylabel(f"{label}\n" + r"$\tilde{k}_{10\%}$ [1]")
        for ax, v in zip(row, map(float, shown_speeds), strict=True):
            ax.grid(False)
            d = ds[name]
            if v not in d.v0.values:
                ax.set_title(rf"$v_0$ = {v:g} m/s")
                ax.text(0.5, 0.5, "not swept", ha="center", va="center", transform=ax.transAxes)
                continue
            s = d.steps.sel(v0=v).values
            a, k = d.alpha0.values, d.k_tilde.values
            da, dk = (a[1] - a[0]) / 2, (k[1] - k[0]) / 2
            im = ax.imshow(
                s,
                origin="lower",
                aspect="auto",
                cmap="viridis",
                vmin=0,
                vmax=int(d.attrs["max_steps"]),
                extent=(a[0] - da, a[-1] + da, k[0] - dk, k[-1] + dk),
                interpolation="nearest",
            )
            n = int((s == int(d.attrs["max_steps"])).sum())
            ax.set_title(rf"$v_0$ = {v:g} m/s: {n} stable")
    for ax in axs[-1]:
        ax.set_xlabel(r"angle of attack $\alpha_0$ [deg]")
    if im is not None:
        fig.colorbar(im, ax=axs, shrink=min(1.0, 2.0 / rows), label="steps to fall (max = stable)")
    _save(fig, out)


_K = r"$\tilde{k}_{10\%}$"
#: how a panel's title and labels name a return map's coordinate: symbol, unit
_COORDINATES = {
    "beta0": (r"$\beta_0$", "°"),
    "alpha0": (r"$\alpha_0$", "°"),
    "v0": (r"$v_0$", " m/s"),
    "k_tilde": (_K, ""),
    "energy": ("E", " J"),
}


#: line styles of a return map's curves by their coordinates other than the labelled one
_LINESTYLES = ("-", "--", ":", "-.")


def _plot_map(ax, doc, label_key, title, colors):
    """One return-map panel: each curve of ``doc`` over its first span (labelled by
    ``label_key``, then by the other coordinates its curves vary over, which also set its
    line style, and by the height up to which it was searched when it has no fixed point),
    its fixed points, the diagonal; the legend below the panel. ``colors``: a curve's beta0 or
    alpha0 -> colour (one colour per value across panels), else the curves' order along
    viridis."""
    ys_all, others = [], {}
    also = _also(doc, label_key)
    cmap = plt.get_cmap("viridis")
    curves = doc["curves"]
    for i, c in enumerate(curves):
        y = np.array(c["y"])
        yn = np.array([np.nan if v is None else v for v in c["y_next"]])
        # a map continued in search of a fixed point is drawn over its first span, and up
        # to the fixed point it found beyond
        end = max([c["y_map_end"]] + [fp["y"] + 0.05 for fp in c["fixed_points"]])
        y, yn = y[y <= end], yn[y <= end]
        color = cmap(i / max(1, len(curves) - 1))
        if label_key in ("beta0", "alpha0") and c[label_key] is not None:
            color = colors.get(float(c[label_key]), color)
        label = ", ".join(
            f"{_COORDINATES[k][0]} = "
            + ("none" if c[k] is None else f"{c[k]:g}{_COORDINATES[k][1]}")
            for k in [label_key, *also]  # SLIP: no beta0
        )
        if not c["fixed_points"]:
            label += f" (no fixed point up to y = {c['searched_to']:.3g} m)"
        style = {}
        if also:  # curves of one colour apart by their other coordinates
            other = tuple(c[k] for k in also)
            style["ls"] = _LINESTYLES[others.setdefault(other, len(others)) % len(_LINESTYLES)]
        ax.plot(y, yn, color=color, label=label, **style)
        for fp in c["fixed_points"]:
            ax.plot(fp["y"], fp["y"], "o", ms=4, mfc=color if fp["stable"] else "white", mec=color)
        ys_all.append(y[np.isfinite(yn)])
    ys = np.concatenate(ys_all) if ys_all else np.array([0.7, 1.5])
    if ys.size:
        lo, hi = float(ys.min()), float(ys.max())
        ax.plot([lo, hi], [lo, hi], color="0.4", lw=0.7, ls="--", label=r"$y_{i+1} = y_i$")
        ax.set_xlim(lo - 0.02, hi + 0.02)
    ax.plot([], [], "o", ms=4, color="0.3", label="stable fixed point (|s| < 1)")
    ax.plot([], [], "o", ms=4, mfc="white", mec="0.3", label="unstable fixed point")
    ax.set_xlabel(r"apex height $y_{\mathrm{apex},i}$ [m]")
    ax.set_ylabel(r"next apex height $y_{\mathrm{apex},i+1}$ [m]")
    ax.set_title(title)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)


def _taller_until_on_canvas(fig) -> None:
    """The figure taller until each panel's y label and the legend below a panel
    (:func:`_plot_map`) are on it, and no such legend is taller than its panel:
    constrained layout shrinks the panels for the legends, but may leave a long legend past
    the bottom edge, or a panel shorter than its label, where the PDF cuts them off."""
    for _ in range(8):
        fig.draw_without_rendering()
        top, short = fig.bbox.height, 0.0  # [px]
        for a in fig.axes:
            panel = a.get_window_extent()
            if a.yaxis.label.get_text():  # centred on its panel: both ends move
                label = a.yaxis.label.get_window_extent()
                short = max(short, 2 * (4 - label.y0), 2 * (label.y1 - top + 4))
            if a.get_legend() is not None:
                legend = a.get_legend().get_window_extent()
                short = max(short, 4 - legend.y0, legend.height - panel.height)
        if short <= 0:
            return
        fig.set_figheight(fig.get_figheight() + (short + 4) / fig.dpi)


def plot_fig7(
    rm_a: str,
    rm_b: str,
    out: str,
    colors: dict[float, str],
    explorations_a=(),
    explorations_b=(),
) -> None:
    """Fig. 7: return maps (a) by beta0 at fixed E, (b) by speed; then a panel for each
    exploration of (a), then of (b) (return maps, as the claims registry names them).

    ``colors``: beta0 -> colour, as in every figure (:func:`styles.beta0_colors`).
    """
    plt.rcParams.update(STYLE)
    a_doc, b_doc = (json.loads(Path(p).read_text()) for p in (rm_a, rm_b))
    panels = [
        _map_panel(a_doc, "(a) ", "beta0", ("energy", "v0", "alpha0", "k_tilde")),
        _map_panel(b_doc, "(b) ", "v0", ("energy", "alpha0", "k_tilde", "beta0")),
    ]
    panels += _exploration_panels(panels[0], "a", explorations_a, len(panels))
    panels += _exploration_panels(panels[1], "b", explorations_b, len(panels))
    n = len(panels)
    fig, axs = plt.subplots(1, n, figsize=(3.8 * n, 5.2), layout="constrained")
    for ax, (doc, key, title) in zip(axs, panels, strict=True):
        _plot_map(ax, doc, key, title, colors)
    _taller_until_on_canvas(fig)
    _save(fig, out)


def plot_fig8(rm: str, out: str, explorations=()) -> None:
    """Fig. 8: return maps at several angles of attack; a curve without a fixed point is
    labelled so (Q9 needs each curve's); then a panel for each exploration (return maps,
    as the claims registry names them). One colour per angle of attack in every panel."""
    plt.rcParams.update(STYLE)
    doc = json.loads(Path(rm).read_text())
    order = ("v0", "energy", "k_tilde", "beta0")
    panels = [_map_panel(doc, "(a) " if explorations else "Fig. 8  ", "alpha0", order)]
    panels += _exploration_panels(panels[0], "a", explorations, 1)
    alpha0s = sorted({float(c["alpha0"]) for p in panels for c in p[0]["curves"]})
    cmap = plt.get_cmap("viridis")
    colors = {a: cmap(i / max(1, len(alpha0s) - 1)) for i, a in enumerate(alpha0s)}
    n = len(panels)
    fig, axs = plt.subplots(1, n, figsize=(4.6 * n, 5.6), layout="constrained")
    for ax, (d, key, t) in zip(np.atleast_1d(axs), panels, strict=True):
        _plot_map(ax, d, key, t, colors)
    _taller_until_on_canvas(fig)
    _save(fig, out)


def plot_returnmap(rm: str, out: str, colors: dict[float, str]) -> None:
    """A return map that neither Fig. 7 nor Fig. 8 draws (a study's own, config
    ``returnmaps``), as a figure of its own: one panel, each curve labelled by the
    coordinates its curves vary over (beta0, alpha0, speed or energy), titled by the map's
    name, its leg and the coordinates its curves share. ``colors``: beta0 -> colour, as in
    every figure (:func:`styles.beta0_colors`)."""
    plt.rcParams.update(STYLE)
    doc = json.loads(Path(rm).read_text())
    varied = _varied(doc) or ["alpha0"]
    order = ("k_tilde", "beta0", "alpha0", "v0", "energy")
    _, key, title = _map_panel(doc, "", varied[0], order, leg=True)
    title = "\n".join(textwrap.wrap(f"{doc['name']}: {title}", 60))
    fig, ax = plt.subplots(figsize=(4.8, 5.6), layout="constrained")
    _plot_map(ax, doc, key, title, colors)
    _taller_until_on_canvas(fig)
    _save(fig, out)


def _varied(doc: dict) -> list[str]:
    """The coordinates (config ``returnmaps``: beta0, alpha0, and v0 or energy, whichever
    fixes the energy; the other is derived) over which the curves of return map ``doc``
    take more than one value."""
    keys = ("beta0", "alpha0", "energy" if "energy" in doc["spec"] else "v0")
    return [k for k in keys if len({c[k] for c in doc["curves"]}) > 1]


def _also(doc: dict, key: str) -> list[str]:
    """The coordinates besides ``key`` that the curves of return map ``doc`` vary over:
    what their labels add (:func:`_plot_map`), and what a title leaves out."""
    return [k for k in _varied(doc) if k != key]


def _map_panel(doc: dict, prefix: str, key: str, order, leg: bool = False) -> tuple:
    """A return-map panel (doc, label key, title): the curves labelled by ``key`` and by
    any other coordinate they vary over (:func:`_plot_map`); titled
    ``prefix``, then the leg where it is not the paper's J leg (or always, ``leg``), then
    the coordinates of ``order`` the curves share, as the spec gives them, and the map's own
    compression bound."""
    spec = doc["spec"]
    varied = {key, *_also(doc, key)}
    parts = [_setting_text(k, spec[k]) for k in order if k in spec and k not in varied]
    if "max_compression" in spec:
        parts.append(_setting_text("max_compression", spec["max_compression"]))
    if leg or spec["model"] != "jcurve" or "spring" in spec:
        prefix += f"{_leg_text(spec)};\n"  # a line of its own: a panel is narrow
    return doc, key, prefix + ", ".join(parts)


def _leg_text(spec: dict) -> str:
    """A return map's leg as a title names it: its model, and its spring as data."""
    text = styles.MODEL_LABEL.get(spec["model"], spec["model"])
    return text + (f", {_spring_text(spec)}" if "spring" in spec else "")


def _spring_text(spec: dict) -> str:
    """A return map's spring as data as a title names it: which spring, its interpolation."""
    where = "leg" if spec["model"] == "slip" else "knee"
    return f"{where} spring as data ({spec['spring'].get('interpolation', 'polynomial')})"


def _exploration_panels(base, letter: str, paths, before: int) -> list[tuple]:
    """The panels of the return maps at ``paths``, explorations of panel ``base`` (doc,
    label key, title; lettered ``letter``): each curve labelled as the base's, and titled
    "(c) as (b), what differs (exploration)"; ``before`` panels precede them."""
    doc, key, _ = base
    out = []
    for i, p in enumerate(paths):
        d = json.loads(Path(p).read_text())
        t = f"({chr(ord('a') + before + i)}) as ({letter}), {_what_differs(doc, d)} (exploration)"
        t = textwrap.fill(t, 50)  # a panel is narrow
        out.append((d, key, t))
    return out


def _what_differs(base: dict, doc: dict) -> str:
    """What return map ``doc`` sets otherwise than ``base``: its spec's keys (config
    ``returnmaps``), the compression bound its curves were computed with among them, as a
    panel title says it ("max compression 0.35", "α0 = 50–58°"); its name if none."""

    def spec(d):
        bound = {"max_compression": d["curves"][0].get("max_compression")} if d["curves"] else {}
        return {**d["spec"], **bound}

    a, b = spec(base), spec(doc)
    parts = [
        _spring_text(b) if k == "spring" else _setting_text(k, v)
        for k, v in b.items()
        if k not in a or a[k] != v
    ]
    return ", ".join(parts) or doc["name"]


def _setting_text(key: str, v) -> str:
    """One setting of a return map's spec as a panel title says it."""
    if key == "max_compression":
        return "no compression bound" if v is None else f"max compression {v:g}"
    if key not in _COORDINATES:
        return f"{key} {v}"
    symbol, unit = _COORDINATES[key]
    vals = sorted(float(x) for x in (v if isinstance(v, list) else [v]))
    steps = set(np.round(np.diff(vals), 9))
    text = ", ".join(f"{x:g}" for x in vals)
    if len(vals) >= 3 and len(steps) == 1:
        text = f"{vals[0]:g}–{vals[-1]:g}"
    return f"{symbol} = {text}{unit}"


#: the marker of a value only bounded by the sweep (:func:`paper_checks.verdicts.bound_of`)
BOUND_MARKERS = {"at least": "^", "at most": "v"}


def plot_design(design_csv: str, out: str, paper_beta0s) -> None:
    """The design map: each knee spring's metrics against beta0 [deg], one curve per spring
    (``jobs.design`` table; springs beyond the palette that would draw alike get a marker of
    their own), the paper's knee angles ``paper_beta0s`` marked; a speed at the
    sweep's top (bottom) a triangle up (down), as the table's "≥" ("≤"): the leg may run
    faster (slower)."""
    plt.rcParams.update(STYLE)
    rows = metrics.read_csv(design_csv)
    legs = list(dict.fromkeys(r["leg"] for r in rows))
    r0 = rows[0]
    panels = [
        ("v_highest", "highest stable speed [m/s]"),
        ("v_lowest", "lowest stable speed [m/s]"),
        ("range", f"stable speeds at {_K} = {r0['k_tilde']:g} [m/s]"),
        ("stable_cells", f"stable cells at {r0['v0']:g} m/s"),
        ("alpha", r"$\alpha_1$ (line), $\alpha_2$ (dots)" + f" at {r0['v0']:g} m/s [deg]"),
        ("k_min", f"minimum {_K} at {r0['v0']:g} m/s [1]"),
    ]
    fig, axs = plt.subplots(2, 3, figsize=(10.5, 6.4), sharex=True, layout="constrained")
    bounded = set()

    def bounds(ax, rs, key, lower, color):
        """The speeds ``key`` of the rows ``rs`` the sweep censors (``metrics.swept_bound``;
        ``lower``: a lower end), marked as bounds, as the design table writes them."""
        for bound in ("at least", "at most"):
            at = [
                r for r in rs
                if metrics.swept_bound(r[key], r["v_swept_min"], r["v_swept_max"], lower) == bound
            ]  # fmt: skip
            if at:
                bounded.add(bound)
                ax.plot(
                    [r["beta0"] for r in at], [r[key] for r in at], BOUND_MARKERS[bound],
                    color=color, ms=6, mfc="none",
                )  # fmt: skip

    seen = {}  # (colour, line style) -> legs drawn so far: a repeat gets a marker of its own
    for i, leg in enumerate(legs):
        rs = [r for r in rows if r["leg"] == leg]
        b = np.array([r["beta0"] for r in rs])
        st = {
            "color": styles.PALETTE[i % len(styles.PALETTE)],
            "ls": styles.MODEL_LINESTYLE.get(leg, styles.DATA_LINESTYLE),
            "label": styles.MODEL_LABEL.get(leg, leg),
            "marker": ".",
            "ms": 4,
        }
        st["marker"] = styles.repeat_marker(seen, st["color"], st["ls"]) or st["marker"]
        for ax, (key, _title) in zip(axs.ravel(), panels, strict=True):
            if key == "range":
                lo = np.array([r["range_low"] for r in rs], dtype=float)
                hi = np.array([r["range_high"] for r in rs], dtype=float)
                ax.plot(b, hi, **st)
                ax.plot(b, lo, color=st["color"], ls=st["ls"], lw=0.8)
                ax.fill_between(b, lo, hi, color=st["color"], alpha=0.08)
                bounds(ax, rs, "range_high", False, st["color"])
                bounds(ax, rs, "range_low", True, st["color"])
            elif key == "alpha":
                ax.plot(b, [r["alpha1_deg"] for r in rs], **st)
                ax.plot(
                    b, [r["alpha2_deg"] for r in rs], color=st["color"], ls="", marker="o", ms=2
                )
            else:
                v = np.array([r[key] for r in rs], dtype=float)
                ax.plot(b, v, **st)
                if key in ("v_highest", "v_lowest"):
                    bounds(ax, rs, key, key == "v_lowest", st["color"])
    for ax, (_key, title) in zip(axs.ravel(), panels, strict=True):
        ax.set_title(title)
        for pb in paper_beta0s:
            ax.axvline(pb, color="0.5", lw=0.6, ls=":")
    for ax in axs[-1]:
        ax.set_xlabel(r"knee angle $\beta_0$ [deg] (dotted: the paper's)")
    fig.suptitle(r"Design map over the knee angle $\beta_0$", fontsize=9)
    for bound in sorted(bounded):
        edge = "top" if bound == "at least" else "bottom"
        axs[0, 0].plot(
            [], [], BOUND_MARKERS[bound], color="0.3", ms=6, mfc="none",
            label=f"{bound} this: the sweep's {edge}",
        )  # fmt: skip
    _legend_outside(fig, axs[0, 0], "lower center")
    _save(fig, out)


#: verdict -> colour of the readings matrix
VERDICT_COLORS = {
    "reproduced": "#1a9850",
    "reproduced within tolerance": "#a6d96a",
    "not reproduced": "#d73027",
    "not evaluated": "#bdbdbd",
}


def plot_readings(matrix_csv: str, out: str) -> None:
    """Claims x readings (matrix.csv), coloured by each claim's verdict (the worst of its
    configurations'); readings ordered by the number of claims they reproduce, each row
    labelled with its knob values."""
    import csv

    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    with open(matrix_csv, newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
        cols = list(reader.fieldnames)
    knobs = cols[cols.index("design") + 1 : cols.index("claim")]  # the matrix's knob columns
    order = list(VERDICT_COLORS)
    claims = list(dict.fromkeys(r["claim"] for r in rows))
    readings = {}
    for r in rows:
        d = readings.setdefault(r["reading"], {"row": r, "v": {}})
        prev = d["v"].get(r["claim"])
        v = r["verdict"]
        d["v"][r["claim"]] = v if prev is None else max(prev, v, key=order.index)
    good = ("reproduced", "reproduced within tolerance")
    names = sorted(readings, key=lambda n: (-sum(v in good for v in readings[n]["v"].values()), n))
    z = np.array(
        [[order.index(readings[n]["v"].get(c, "not evaluated")) for c in claims] for n in names]
    )
    labels = [
        " ".join(readings[n]["row"][k] for k in knobs)
        + f"  ({sum(v in good for v in readings[n]['v'].values())})"
        for n in names
    ]
    # a row of 7-pt labels every 0.15 in (10.8 pt), above them the claims and the title
    h = max(3.0, 1.2 + 0.15 * len(names))
    fig, ax = plt.subplots(figsize=(6.5 + 0.35 * len(claims), h), layout="constrained")
    ax.imshow(z, cmap=ListedColormap(list(VERDICT_COLORS.values())), vmin=0, vmax=3, aspect="auto")
    ax.set_xticks(range(len(claims)), claims, fontsize=9)
    ax.xaxis.tick_top()
    ax.set_yticks(range(len(names)), labels, fontsize=7, family="monospace")
    ax.set_title(
        "Claims x readings (" + ", ".join(knobs) + "; claims reproduced)", fontsize=9, pad=18
    )
    ax.legend(
        handles=[Patch(color=c, label=v) for v, c in VERDICT_COLORS.items()],
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=2,
        fontsize=8,
        frameon=False,
    )
    _save(fig, out)


def plot_resolution(summary_json: str, out: str) -> None:
    """Each quantitative claim (grid-free units) against the grid resolution at today's
    reading; dashed: the published value; hollow: a value not judged (the summary's
    ``not_judged``: the study's speeds leave it open or censor it); a triangle up (down): a
    value that is only a lower (upper) bound, at the sweep's top (bottom), the summary's
    ``bounds``."""
    res = json.loads(Path(summary_json).read_text())["resolution"]
    order = sorted(res, key=lambda cid: (cid[0], int(cid[1:])))  # C1 ... C10, as the registry
    panels = [(cid, name, x) for cid in order for name, x in res[cid].items()]
    ncol = 4
    nrow = -(-len(panels) // ncol)
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(10, 2.2 * nrow), squeeze=False, layout="constrained"
    )
    any_open, any_bound = False, set()
    for ax, (cid, name, x) in zip(axes.flat, panels, strict=False):
        ns = sorted(x["values"], key=int)
        n = list(range(len(ns)))  # evenly spaced: each grid refines the one before
        vals = [x["values"][k] for k in ns]
        open_ = [j for j, k in enumerate(ns) if k in x.get("not_judged", [])]
        unmeasured = len(open_) == len(ns) and all(v is None for v in vals)
        any_open = any_open or (bool(open_) and not unmeasured)
        width = max(
            (
                (len(v) if isinstance(v, list) else 1)
                for v in vals + [x["published"]]
                if v is not None
            ),
            default=0,
        )
        if unmeasured:
            ax.text(
                0.5,
                0.5,
                "not evaluated at any grid\n(the replication report says why)",
                ha="center",
                va="center",
                transform=ax.transAxes,
                fontsize=7,
            )
        elif width == 0:
            ax.text(
                0.5,
                0.5,
                "none at any grid\n(published: none)",
                ha="center",
                va="center",
                transform=ax.transAxes,
                fontsize=7,
            )
        for i in range(width):

            def pick(v, i=i):
                if v is None:
                    return np.nan
                return float(v[i] if isinstance(v, list) else v)

            ys = [pick(v) for v in vals]
            if not open_:
                ax.plot(n, ys, "o-", color=f"C{i}", ms=3)
            else:
                shut = [j for j in n if j not in open_]
                ax.plot(n, ys, "-", color=f"C{i}")
                ax.plot(shut, [ys[j] for j in shut], "o", color=f"C{i}", ms=3)
                ax.plot(open_, [ys[j] for j in open_], "o", color=f"C{i}", ms=3, mfc="white")
            for j, k in enumerate(ns):
                if k in x.get("bounds", {}):
                    b = x["bounds"][k]
                    any_bound.add(b)
                    mark = BOUND_MARKERS[b]
                    ax.plot([j], [ys[j]], mark, color=f"C{i}", ms=6, mfc="none")
            if x["published"] is not None:
                ax.axhline(pick(x["published"]), color=f"C{i}", ls="--", lw=0.8)
        ax.set_xticks(n, [f"{k}²" for k in ns])
        ax.set_xlim(-0.3, len(ns) - 0.7)
        ax.set_title(f"{cid} {name}", fontsize=8)
        ax.set_ylabel(x["units"], fontsize=7)
        ax.tick_params(labelsize=7)
        # values equal but for float noise: plain tick labels, no "1e-17" above the axis
        ax.ticklabel_format(axis="y", style="plain", useOffset=False)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.suptitle("Claims against grid resolution (today's reading; dashed: published)", fontsize=9)
    key = [
        Line2D([], [], color="0.3", marker="o", ms=3, label="measured on each grid"),
        Line2D([], [], color="0.3", ls="--", lw=0.8, label="published"),
        Line2D([], [], color="C0", lw=3, label=r"a claim's first number (lower speed, $\alpha_1$)"),
        Line2D([], [], color="C1", lw=3, label=r"its second (upper speed, $\alpha_2$)"),
    ]
    if any_open:
        key.append(
            Line2D(
                [],
                [],
                color="0.3",
                marker="o",
                ms=3,
                mfc="white",
                ls="none",
                label="not judged (the speeds leave it open or censor it)",
            )
        )
    for b in sorted(any_bound):
        edge = "top" if b == "at least" else "bottom"
        key.append(
            Line2D(
                [],
                [],
                color="0.3",
                marker=BOUND_MARKERS[b],
                ms=6,
                mfc="none",
                ls="none",
                label=f"{b} this: the sweep's {edge}",
            )
        )
    fig.legend(handles=key, loc="outside lower center", ncol=4, frameon=False, fontsize=7)
    _save(fig, out)


#: an objective of the spring search as an axis label
_OBJECTIVE_LABEL = {
    "speed_range": "speed range at {k} = {k_tilde:g} [m/s]",
    "highest_speed": "highest stable speed [m/s]",
    "stable_cells": "stable cells at {v0:g} m/s",
}


def plot_optimize(trials_csv, pareto_csv, references_csv, s: dict, out: str) -> None:
    """The spring search (``jobs.optimize`` tables; ``s`` the search's settings): the
    front in each pair of objectives (every trial grey, the Pareto designs coloured, the
    paper's legs marked), the Pareto designs' force-elongation curves beside Table 1's J
    curve and the linear spring, and each objective's best so far against the trial."""
    from ..equations import j_curve
    from ..springs import Spring, parse_points

    plt.rcParams.update(STYLE)
    trials, pareto = metrics.read_csv(trials_csv), metrics.read_csv(pareto_csv)
    refs = [r for r in metrics.read_csv(references_csv) if r["role"] == "configuration"]
    objs = s["objectives"]
    label = {o: _OBJECTIVE_LABEL[o].format(k=_K, k_tilde=s["k_tilde"], v0=s["v0"]) for o in objs}
    pairs = [(a, b) for i, a in enumerate(objs) for b in objs[i + 1 :]]
    top = [f"p{i}" for i in range(len(pairs)) for _ in range(2)]
    bottom = ["c"] * max(1, len(pairs)) + ["g"] * max(1, len(pairs))
    fig, ax = plt.subplot_mosaic(
        [top, bottom] if pairs else [bottom],
        figsize=(3.2 * max(2, len(pairs)), 6.0 if pairs else 3.2),
        layout="constrained",
    )
    colors = {r["trial"]: styles.PALETTE[i % len(styles.PALETTE)] for i, r in enumerate(pareto)}
    markers = "sD<>phX*"  # not BOUND_MARKERS
    bounded = False
    for i, (a, b) in enumerate(pairs):
        p = ax[f"p{i}"]
        p.scatter(
            [t[a] for t in trials],
            [t[b] for t in trials],
            s=8,
            color="0.75",
            label="trials" if i == 0 else None,
        )
        for r in pareto:
            p.scatter(
                r[a],
                r[b],
                s=22,
                color=colors[r["trial"]],
                edgecolor="k",
                lw=0.4,
                label="Pareto designs" if i == 0 and r is pareto[0] else None,
                zorder=3,
            )
        for j, r in enumerate(refs):
            p.scatter(
                r[a],
                r[b],
                s=40,
                marker=markers[j % len(markers)],
                facecolor="none",
                edgecolor="k",
                lw=1.0,
                label=r["name"] if i == 0 else None,
                zorder=4,
            )
        censored = [r for r in [*trials, *refs] if {a, b} & set(str(r["bounds"]).split())]
        if censored:
            p.scatter(
                [r[a] for r in censored],
                [r[b] for r in censored],
                s=70,
                marker=BOUND_MARKERS["at least"],
                facecolor="none",
                edgecolor="0.3",
                lw=0.6,
                label="at least this (the sweep's edge)" if not bounded else None,
                zorder=5,
            )
            bounded = True
        p.set_xlabel(label[a])
        p.set_ylabel(label[b])
    c = ax["c"]
    x = np.linspace(0, 1, 201)
    for r in pareto:
        curve = Spring(parse_points(r["spring_points"]), "pchip")
        c.plot(x, curve(x), color=colors[r["trial"]], lw=1.0)
    c.plot(x, [j_curve(v) for v in x], color="k", ls="--", lw=1.4, label="Table 1's J curve")
    c.plot(x, x, color="k", ls=":", lw=1.0, label="linear spring")
    c.set_xlabel("elongation x (1: 30 % leg compression)")
    c.set_ylabel("force y (1 at x = 1)")
    c.set_title("Pareto designs' springs")
    c.legend(loc="upper left", frameon=False)
    g = ax["g"]
    order = sorted(trials, key=lambda t: t["trial"])
    for k, o in enumerate(objs):
        best = np.maximum.accumulate([t[o] for t in order])
        top_v = best[-1] if best[-1] else 1.0
        g.step(
            range(1, len(order) + 1),
            best / top_v,
            where="post",
            color=styles.PALETTE[k % len(styles.PALETTE)],
            label=o,
        )
    g.set_xlabel("trials complete")
    g.set_ylabel("best so far / best found")
    g.set_title("search progress")
    g.legend(loc="lower right", frameon=False)
    fig.suptitle(
        f"Spring search: {len(trials)} trials, {len(pareto)} on the Pareto front", fontsize=9
    )
    if pairs:  # columns of about 1.6 in
        _legend_outside(fig, ax["p0"], "lower center", max_cols=int(fig.get_figwidth() // 1.6))
    _save(fig, out)

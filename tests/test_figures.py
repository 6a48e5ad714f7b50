"""Issue 12 §3: the figures follow the config. A configuration added to the config gets a
style and appears in the figures with no code change."""

import itertools

import matplotlib.pyplot as plt
import pytest
from matplotlib.text import Text

import springlegs as sl
from springlegs import store
from springlegs.pipeline import figures, styles
from springlegs.pipeline.config import study_beta0s

GRID = sl.Grid(0, 50, 6, 30, 90, 6)
INTEG = sl.Integrator(1e-10, 1e-12)


@pytest.fixture(autouse=True)
def _close_figures():
    """A test keeps its figures to measure them (``figures._save`` replaced): closed after."""
    yield
    plt.close("all")


@pytest.fixture
def drawn(monkeypatch):
    """The figures the plotting functions draw, in order, kept instead of saved."""
    figs = []
    monkeypatch.setattr(figures, "_save", lambda fig, out: figs.append(fig))
    return figs


def test_each_knee_angle_has_one_colour_and_each_model_one_line_style():
    configs = {
        "slip": {"model": "slip"},
        "constant-150": {"model": "constant", "beta0": 150},
        "jcurve-150": {"model": "jcurve", "beta0": 150},
        "jcurve-120-soft": {"model": "jcurve", "beta0": 120, "max_compression": 0.35},
    }
    colors = styles.beta0_colors([150, 120, 150.0])
    assert colors == {120.0: styles.PALETTE[0], 150.0: styles.PALETTE[1]}
    st = styles.styles(configs, colors)
    assert st["slip"] == {"color": "black", "ls": ":", "label": "SLIP"}
    assert st["constant-150"]["color"] == st["jcurve-150"]["color"] == styles.PALETTE[1]
    assert (st["constant-150"]["ls"], st["jcurve-150"]["ls"]) == ("--", "-")
    assert st["jcurve-150"]["label"] == "J-curve, $\\beta_0$ = 150°"
    assert st["jcurve-120-soft"]["label"] == "J-curve, $\\beta_0$ = 120°, max compression 0.35"
    assert st["jcurve-120-soft"]["color"] == styles.PALETTE[0]


def test_the_study_colours_every_knee_angle_it_draws():
    cfg = {
        "configurations": {"slip": {"model": "slip"}, "c": {"model": "constant", "beta0": 150}},
        "returnmaps": {"m": {"model": "jcurve", "beta0": [100, 150]}, "s": {"model": "slip"}},
        "figures": {"fig4_beta0": [170]},
    }
    assert study_beta0s(cfg) == [100.0, 150.0, 170.0]


def test_fig6_has_a_row_per_configuration_and_a_column_per_speed(tmp_path, drawn):
    configs = {
        "constant-150": {"model": "constant", "beta0": 150},
        "jcurve-150": {"model": "jcurve", "beta0": 150},
    }
    stores = {
        n: store.write_store(
            store.sweep(c["model"], c["beta0"], [5.0, 7.0], GRID, 4, 1.0, INTEG, progress=False),
            tmp_path / f"{n}.zarr",
        )
        for n, c in configs.items()
    }
    st = styles.styles(configs, styles.beta0_colors([150]))
    figures.plot_fig6(stores, tmp_path / "f.pdf", [7.0, 5.0, 9.0], st)
    panels = [ax for ax in drawn[0].axes if ax.get_title()]  # not the colour bar
    titles = [ax.get_title() for ax in panels]
    assert [t.split(":")[0] for t in titles] == [f"$v_0$ = {v} m/s" for v in (7, 5, 9)] * 2
    # each row is named by its configuration, in the config's order
    rows = [ax.get_ylabel().split("\n")[0] for ax in panels[::3]]
    assert rows == ["constant, $\\beta_0$ = 150°", "J-curve, $\\beta_0$ = 150°"]
    # 9 m/s was not swept: those panels say so instead of a map
    texts = [t.get_text() for ax in drawn[0].axes for t in ax.texts]
    assert texts == ["not swept", "not swept"]
    assert not panels[2].images and panels[1].images
    n_stable = int((store.read_store(stores["jcurve-150"]).steps.sel(v0=5.0) == 4).sum())
    assert titles[4] == f"$v_0$ = 5 m/s: {n_stable} stable"


@pytest.mark.parametrize("beta0s", [[115, 165], [100, 140, 175]])
def test_fig4_draws_the_configured_knee_angles(tmp_path, beta0s, drawn):
    from springlegs.pipeline.jobs.metrics import fig4_forces

    fig4_forces(str(tmp_path / "f.csv"), beta0s, n=11)
    figures.plot_fig4(str(tmp_path / "f.csv"), "x.pdf", beta0s, styles.beta0_colors(beta0s))
    labels = [ln.get_label() for ln in drawn[0].axes[0].lines if not ln.get_label()[0] == "_"]
    want = ["SLIP"]
    for b in beta0s:
        want += [f"J-curve, $\\beta_0$ = {b}°", f"constant, $\\beta_0$ = {b}°"]
    assert labels == want


def test_a_data_spring_is_named_by_its_configuration():
    colors = styles.beta0_colors([140])
    spring = {"points": [[0, 0], [1, 1]], "interpolation": "pchip"}
    st = styles.configuration_style(
        "soft", {"model": "segmented", "beta0": 140, "spring": spring}, colors
    )
    assert st == {
        "color": colors[140.0],
        "ls": "-.",
        "label": "soft (knee spring as data, pchip), $\\beta_0$ = 140°",
    }
    st = styles.configuration_style("slip-nl", {"model": "slip", "spring": spring}, colors)
    assert st["label"] == "slip-nl (leg spring as data, pchip)" and st["color"] == "black"


SOFT = {"points": [[0, 0], [0.5, 0.2], [1, 1]], "interpolation": "pchip"}


def twelve_configurations() -> dict:
    """Twelve configurations: the three models at several knee angles, two data springs,
    and two that differ only by their compression bound."""
    c = {"slip": {"model": "slip"}}
    for b in (100, 115, 130, 145, 160):
        c[f"jcurve-{b}"] = {"model": "jcurve", "beta0": b}
    for b in (115, 165):
        c[f"constant-{b}"] = {"model": "constant", "beta0": b}
    c["soft"] = {"model": "segmented", "beta0": 140, "spring": SOFT}
    c["slip-soft"] = {"model": "slip", "spring": SOFT}
    c["jcurve-115-b31"] = {"model": "jcurve", "beta0": 115, "max_compression": 0.31}
    c["jcurve-115-b32"] = {"model": "jcurve", "beta0": 115, "max_compression": 0.32}
    assert len(c) == 12
    return c


def data_spring_configurations(n: int) -> dict:
    """``n`` configurations, most of them a leg of the user's own: a data spring's label
    names it, ``soft-knee-3 (knee spring as data, pchip), β0 = 130°``, so that seven
    labels in six columns are wider than Fig. 5, and 24 in two columns than Fig. 4."""
    c = {"slip": {"model": "slip"}, "jcurve-115": {"model": "jcurve", "beta0": 115}}
    c["soft-slip"] = {"model": "slip", "spring": SOFT}
    for i in range(n - len(c)):
        c[f"soft-knee-{i}"] = {"model": "segmented", "beta0": 100 + 3 * i, "spring": SOFT}
    return c


def test_every_configuration_draws_apart_from_every_other():
    """Issue 25 §5: two configurations of one model and knee angle (or knee angles past the
    palette) drew alike; the later ones get markers."""
    cfg = twelve_configurations()
    st = styles.styles(
        cfg,
        styles.beta0_colors(
            study_beta0s({"configurations": cfg, "returnmaps": {}, "figures": {"fig4_beta0": []}})
        ),
    )
    looks = [(s["color"], s["ls"], s.get("marker")) for s in st.values()]
    assert len(set(looks)) == 12
    assert st["jcurve-115"].get("marker") is None  # the first keeps the plain line
    assert st["jcurve-115-b31"]["marker"] != st["jcurve-115-b32"]["marker"]


def test_fig4_and_its_table_hold_every_configuration_slip_once(tmp_path, drawn):
    """A data spring, and a knee leg at a beta0 the paper's curves do not show, are drawn
    (from columns of their own); SLIP and the legs at fig4_beta0 are not drawn twice."""
    from springlegs.pipeline.config import fig4_extra_legs
    from springlegs.pipeline.jobs.metrics import fig4_forces

    cfg = {"configurations": twelve_configurations(), "figures": {"fig4_beta0": [115, 165]}}
    extra = fig4_extra_legs(cfg)
    assert sorted(extra) == [
        "jcurve-100",
        "jcurve-130",
        "jcurve-145",
        "jcurve-160",
        "slip-soft",
        "soft",
    ]
    assert extra["soft"] == {"model": "segmented", "beta0": 140, "spring": SOFT}
    fig4_forces(str(tmp_path / "f.csv"), [115, 165], n=31, extra=extra)  # dl/l0 step 0.01
    rows = sl.metrics.read_csv(tmp_path / "f.csv")
    assert [k for k in rows[0] if k.startswith("config:")] == [f"config:{n}" for n in extra]
    f10 = next(r for r in rows if abs(r["compression"] - 0.1) < 1e-12)
    assert all(abs(f10[f"config:{n}"] - 1.0) < 1e-9 for n in extra)  # each is F / F10%
    colors = styles.beta0_colors([100, 115, 130, 140, 145, 160, 165])
    figures.plot_fig4(str(tmp_path / "f.csv"), "x.pdf", [115, 165], colors, extra)
    labels = [t.get_text() for t in drawn[0].legends[0].get_texts()]
    assert labels.count("SLIP") == 1 and len(labels) == 1 + 4 + len(extra)
    assert "soft (knee spring as data, pchip), $\\beta_0$ = 140°" in labels


def _overlaps(fig) -> list[str]:
    """Pairs of a figure's boxes that overlap on the canvas, by matplotlib's own extents,
    and boxes that leave it: the panels (a colour bar is one), their titles, axis labels and
    legends, the figure's legends and title. Panels may touch each other; every other pair
    must be apart, and every box on the canvas."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    boxes = {}
    for i, ax in enumerate(fig.axes):
        boxes[f"panel {i}"] = ax.get_window_extent(r)
        for part, text in (("title", ax.title), ("xlabel", ax.xaxis.label)):
            if text.get_text():
                boxes[f"{part} {i}"] = text.get_window_extent(r)
        if ax.yaxis.label.get_text():
            boxes[f"ylabel {i}"] = ax.yaxis.label.get_window_extent(r)
        # a legend inside a panel (as Fig. 4's and Fig. 5's were) lies over its data
        if ax.get_legend() is not None:
            boxes[f"legend in panel {i}"] = ax.get_legend().get_window_extent(r)
    boxes |= {f"legend {i}": lg.get_window_extent(r) for i, lg in enumerate(fig.legends)}
    if fig.get_suptitle():  # the figure's own title, found among its texts by its text
        (title,) = [
            t
            for t in fig.findobj(Text)
            if t.figure is fig and t.get_text() == fig.get_suptitle() and t.axes is None
        ]
        boxes["figure title"] = title.get_window_extent(r)
    names = sorted(boxes)
    # nothing may leave the canvas: constrained layout never shrinks a legend, so one wider
    # than the figure is cut off at its edges in the PDF (a point of rounding allowed)
    canvas = fig.bbox
    out = [
        f"{a} leaves the figure"
        for a in names
        if boxes[a].x0 < canvas.x0 - 1
        or boxes[a].x1 > canvas.x1 + 1
        or boxes[a].y0 < canvas.y0 - 1
        or boxes[a].y1 > canvas.y1 + 1
    ]
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            if a.startswith("panel") and b.startswith("panel"):
                continue
            if boxes[a].overlaps(boxes[b]):
                out.append(f"{a} / {b}")
    return out


@pytest.mark.parametrize(
    "cfg",
    [
        dict(list(twelve_configurations().items())[:1]),
        dict(list(twelve_configurations().items())[:5]),
        twelve_configurations(),
        data_spring_configurations(7),
        data_spring_configurations(24),
    ],
    ids=["1", "5", "12", "7-data-springs", "24-data-springs"],
)
def test_fig4_and_fig5_legends_and_titles_never_overlap_the_data(tmp_path, cfg, drawn):
    """Issue 25 §5, with matplotlib's own extents: the legends sit beside the panels, and
    on the figure however long their labels (a legend wider than the figure is cut off
    at its edges)."""
    from springlegs import metrics
    from springlegs.pipeline.config import fig4_extra_legs
    from springlegs.pipeline.jobs.metrics import fig4_forces

    n = len(cfg)
    study = {"configurations": cfg, "returnmaps": {}, "figures": {"fig4_beta0": [115, 165]}}
    colors = styles.beta0_colors(study_beta0s(study))
    st = styles.styles(cfg, colors)
    extra = fig4_extra_legs(study)
    fig4_forces(str(tmp_path / "f.csv"), [115, 165], n=11, extra=extra)
    figures.plot_fig4(str(tmp_path / "f.csv"), "x.pdf", [115, 165], colors, extra)
    per_speed, per_k = {}, {}
    for name, c in cfg.items():
        kw = {k: c[k] for k in ("max_compression", "spring") if k in c}
        ds = store.sweep(
            c["model"], c.get("beta0"), [5.0, 7.0], GRID, 4, 1.0, INTEG, progress=False, **kw
        )
        per_speed[name] = metrics.write_csv(metrics.per_speed(ds), tmp_path / f"{name}_s.csv")
        per_k[name] = metrics.write_csv(metrics.per_k_tilde(ds), tmp_path / f"{name}_k.csv")
    figures.plot_fig5(per_speed, per_k, "y.pdf", st, 4, (6, 6))
    fig4, fig5 = drawn
    for fig in drawn:
        assert _overlaps(fig) == []
    assert len(fig4.legends[0].get_texts()) == 1 + 2 * 2 + len(extra)  # SLIP once
    assert len(fig5.legends[0].get_texts()) == n


def test_resolution_panels_come_in_claim_order_with_a_key(tmp_path, drawn):
    import json

    def claim(v):
        # equal but for float noise, as one claim's value on three grids can be
        return {"values": {"64": v, "127": v + 1e-17, "253": v}, "published": v, "units": "m/s"}

    res = {cid: {"a": claim(0.0)} for cid in ("C10", "C2", "C1", "C9")}
    (tmp_path / "s.json").write_text(json.dumps({"resolution": res}))
    figures.plot_resolution(str(tmp_path / "s.json"), "r.pdf")
    titles = [ax.get_title() for ax in drawn[0].axes if ax.get_title()]
    assert titles == ["C1 a", "C2 a", "C9 a", "C10 a"]
    (key,) = drawn[0].legends
    assert [t.get_text() for t in key.get_texts()][:2] == ["measured on each grid", "published"]
    assert [t.get_text() for t in drawn[0].axes[0].get_xticklabels()] == ["64²", "127²", "253²"]
    # a value the same on every grid but for 1e-17 is drawn with plain tick labels
    drawn[0].canvas.draw()
    assert all(ax.yaxis.get_offset_text().get_text() == "" for ax in drawn[0].axes)


def _stores(tmp_path, cfg, speeds=(5.0, 7.0)):
    return {
        name: store.write_store(
            store.sweep(
                c["model"],
                c.get("beta0"),
                list(speeds),
                GRID,
                4,
                1.0,
                INTEG,
                progress=False,
                **{k: c[k] for k in ("max_compression", "spring") if k in c},
            ),
            tmp_path / f"{name}.zarr",
        )
        for name, c in cfg.items()
    }


@pytest.mark.parametrize("n", [1, 5, 12])
def test_fig6_titles_and_labels_never_overlap(tmp_path, n, drawn):
    """Issue 25 §5: Fig. 6's titles ran into each other (configuration, speed and count in
    each title); now the row is named once, beside it, wrapped."""
    cfg = dict(list(twelve_configurations().items())[-n:])  # the data springs' long labels
    st = styles.styles(cfg, styles.beta0_colors([100, 115, 130, 140, 145, 160, 165]))
    figures.plot_fig6(_stores(tmp_path, cfg), "f.pdf", [5.0, 7.0, 9.0], st)
    assert _overlaps(drawn[0]) == []


def _returnmaps(tmp_path):
    """The paper's return-map figures' curves, on 12 points each (real maps)."""
    from springlegs.pipeline.jobs.returnmap import returnmap_job

    specs = {
        "a": {
            "model": "jcurve",
            "beta0": [115, 140, 165],
            "k_tilde": 18.75,
            "alpha0": [50],
            "energy": 34424.8,
        },
        "b": {
            "model": "jcurve",
            "beta0": [115],
            "k_tilde": 23.8,
            "alpha0": [47],
            "v0": [25, 27, 29, 31],
        },
        "c": {
            "model": "jcurve",
            "beta0": [115],
            "k_tilde": 23.8,
            "alpha0": [47],
            "v0": [25, 27, 29, 31],
            "max_compression": 0.35,
        },
        "fig8": {
            "model": "jcurve",
            "beta0": [115],
            "k_tilde": 40,
            "alpha0": [44, 46, 48, 50, 52],
            "v0": [29],
        },
        "fig8-x": {
            "model": "jcurve",
            "beta0": [115],
            "k_tilde": 40,
            "alpha0": [50, 52, 54, 56, 58],
            "v0": [29],
        },
    }
    out = {}
    for name, spec in specs.items():
        out[name] = str(tmp_path / f"{name}.json")
        returnmap_job(name, spec, 12, 1.0, out[name])
    return out


def test_fig7_and_fig8_legends_keep_off_the_maps(tmp_path, drawn):
    """The return maps' legends sit below their panels (Fig. 7's three, Fig. 8's one), and
    a curve with no fixed point says so in its label (what Q9 needs of each curve)."""
    import json

    rm = _returnmaps(tmp_path)
    colors = styles.beta0_colors([115, 140, 165])
    figures.plot_fig7(rm["a"], rm["b"], "7.pdf", colors, explorations_b=[rm["c"]])
    figures.plot_fig8(rm["fig8"], "8.pdf")
    for fig in drawn:
        assert _overlaps(fig) == []
    titles = [ax.get_title() for ax in drawn[0].axes]
    assert titles[2] == "(c) as (b), max compression 0.35 (exploration)"
    curves = json.loads(open(rm["fig8"]).read())["curves"]
    labels = [t.get_text() for t in drawn[1].axes[0].get_legend().get_texts()]
    for c, label in zip(curves, labels, strict=False):
        assert label.startswith(f"$\\alpha_0$ = {c['alpha0']:g}°")
        lacking = f"(no fixed point up to y = {c['searched_to']:.3g} m)"
        assert label.endswith(lacking) == (not c["fixed_points"])


def test_fig8_with_its_exploration_colours_each_angle_of_attack_alike(tmp_path, drawn):
    """Fig. 8 with an exploration at other angles of attack: two panels, their legends
    below them, and an angle of attack both maps hold (50 and 52 deg) in one colour in both,
    each other angle in its own."""
    rm = _returnmaps(tmp_path)
    figures.plot_fig8(rm["fig8"], "8.pdf", [rm["fig8-x"]])
    (fig,) = drawn
    assert _overlaps(fig) == []
    assert [ax.get_title()[:3] for ax in fig.axes] == ["(a)", "(b)"]
    assert fig.axes[1].get_title() == "(b) as (a), $\\alpha_0$ = 50–58° (exploration)"
    colour = {}
    for ax in fig.axes:
        for line in ax.get_lines():
            label = line.get_label()
            if label.startswith("$\\alpha_0$"):
                alpha0 = label.split(" = ")[1].split("°")[0]
                colour.setdefault(alpha0, set()).add(line.get_color())
    assert sorted(colour, key=float) == ["44", "46", "48", "50", "52", "54", "56", "58"]
    assert all(len(c) == 1 for c in colour.values()), colour
    assert len({c.pop() for c in colour.values()}) == 8


def test_every_exploration_gets_a_panel_titled_by_what_it_changes(tmp_path, drawn):
    """Fig. 7 with an exploration of each panel and Fig. 8 with two: a panel each, in the
    order given, each titled by what its map sets otherwise than the map it explores (the
    specs' keys, the compression bound among them), read from the maps."""
    import json

    rm = _returnmaps(tmp_path)
    from springlegs.pipeline.jobs.returnmap import returnmap_job

    pchip = {"points": [[0, 0], [0.5, 0.25], [1, 1]], "interpolation": "pchip"}
    more = {
        "a-steep": {**_spec(rm["a"]), "alpha0": [53]},
        "b-free": {**_spec(rm["b"]), "max_compression": None, "k_tilde": 30},
        "fig8-y": {**_spec(rm["fig8"]), "alpha0": [50, 54]},
        "fig8-same": _spec(rm["fig8"]),
        "fig8-data": {**_spec(rm["fig8"]), "model": "segmented", "alpha0": [50], "spring": pchip},
    }
    for name, spec in more.items():
        rm[name] = str(tmp_path / f"{name}.json")
        returnmap_job(name, spec, 12, 1.0, rm[name])
    colors = styles.beta0_colors([115, 140, 165])
    figures.plot_fig7(rm["a"], rm["b"], "7.pdf", colors, [rm["a-steep"]], [rm["b-free"], rm["c"]])
    figures.plot_fig8(
        rm["fig8"], "8.pdf", [rm["fig8-x"], rm["fig8-y"], rm["fig8-same"], rm["fig8-data"]]
    )
    k, a0 = "$\\tilde{k}_{10\\%}$", "$\\alpha_0$"
    assert [ax.get_title().replace("\n", " ") for ax in drawn[0].axes][2:] == [
        f"(c) as (a), {a0} = 53° (exploration)",
        f"(d) as (b), {k} = 30, no compression bound (exploration)",
        "(e) as (b), max compression 0.35 (exploration)",
    ]
    assert [ax.get_title().replace("\n", " ") for ax in drawn[1].axes][1:] == [
        f"(b) as (a), {a0} = 50–58° (exploration)",
        f"(c) as (a), {a0} = 50, 54° (exploration)",
        "(d) as (a), fig8-same (exploration)",
        f"(e) as (a), model segmented, {a0} = 50°, knee spring as data (pchip) (exploration)",
    ]
    for fig in drawn:
        assert _overlaps(fig) == []
    # each panel draws its own map's curves, labelled as the panel it explores
    labels = [t.get_text() for t in drawn[0].axes[2].get_legend().get_texts()]
    assert labels[0].startswith("$\\beta_0$ = 115°")
    assert len(drawn[1].axes[2].get_lines()) >= len(json.loads(open(rm["fig8-y"]).read())["curves"])


def test_a_studys_own_return_map_is_drawn_with_its_leg_and_coordinates(tmp_path, drawn):
    """A return map neither Fig. 7 nor Fig. 8 draws (a knee spring as data, two angles of
    attack at two speeds): one panel, each curve labelled by both coordinates its curves
    vary over, the title naming the map, its leg and what its curves share; an energy map
    of SLIP labels by angle of attack and names its energy."""
    from springlegs.pipeline.jobs.returnmap import returnmap_job

    spring = {"points": [[0, 0], [0.5, 0.25], [1, 1]], "interpolation": "pchip"}
    own = {"model": "segmented", "beta0": [115], "k_tilde": 40, "alpha0": [50, 54],
           "v0": [27, 29], "spring": spring}  # fmt: skip
    slip = {"model": "slip", "k_tilde": 20, "alpha0": [60], "energy": 30000.0}
    for name, spec in (("knee-data", own), ("slip-e", slip)):
        returnmap_job(name, spec, 12, 1.0, tmp_path / f"{name}.json")
        figures.plot_returnmap(str(tmp_path / f"{name}.json"), f"{name}.pdf", {115.0: "tab:red"})
    k, b0, a0, v0 = "$\\tilde{k}_{10\\%}$", "$\\beta_0$", "$\\alpha_0$", "$v_0$"
    for fig in drawn:
        assert _overlaps(fig) == [] and len(fig.axes) == 1
    own_ax, slip_ax = (fig.axes[0] for fig in drawn)
    assert own_ax.get_title().replace("\n", " ") == (
        f"knee-data: segmented, knee spring as data (pchip); {k} = 40, {b0} = 115°"
    )
    labels = [t.get_text().split(" (")[0] for t in own_ax.get_legend().get_texts()][:4]
    assert labels == [f"{a0} = {a:g}°, {v0} = {v:g} m/s" for a in (50, 54) for v in (27, 29)]
    assert slip_ax.get_title().replace("\n", " ") == f"slip-e: SLIP; {k} = 20, E = 30000 J"
    assert slip_ax.get_legend().get_texts()[0].get_text().startswith(f"{a0} = 60°")


def test_fig7_and_fig8_of_a_studys_own_legs_name_them_and_every_coordinate(tmp_path, drawn):
    """A study's own Fig. 7 and Fig. 8 (config returnmaps fig7a, fig7b, fig8 of its own
    legs): a SLIP map by knee angle has curves labelled "none" (it has no knee), a map of
    a spring as data says so in its title, and a map whose curves vary over a second
    coordinate labels them by both (the title then names neither): no figure fails, no
    two curves are labelled alike."""
    from springlegs.pipeline.jobs.returnmap import returnmap_job

    spring = {"points": [[0, 0], [0.5, 0.25], [1, 1]], "interpolation": "pchip"}
    specs = {
        "a": {"model": "slip", "k_tilde": 20, "alpha0": [58, 62], "energy": 30000.0},
        "b": {"model": "segmented", "beta0": [115], "k_tilde": 40, "alpha0": [50],
              "v0": [27, 29], "spring": spring},
        "fig8": {"model": "jcurve", "beta0": [115, 140], "k_tilde": 40, "alpha0": [50, 52],
                 "v0": [29]},
    }  # fmt: skip
    rm = {}
    for name, spec in specs.items():
        rm[name] = str(tmp_path / f"{name}.json")
        returnmap_job(name, spec, 12, 1.0, rm[name])
    figures.plot_fig7(rm["a"], rm["b"], "7.pdf", styles.beta0_colors([115, 140]))
    figures.plot_fig8(rm["fig8"], "8.pdf")
    k, b0, a0, v0 = "$\\tilde{k}_{10\\%}$", "$\\beta_0$", "$\\alpha_0$", "$v_0$"
    titles = [ax.get_title() for fig in drawn for ax in fig.axes]
    assert titles == [
        f"(a) SLIP;\nE = 30000 J, {k} = 20",
        f"(b) segmented, knee spring as data (pchip);\n{a0} = 50°, {k} = 40, {b0} = 115°",
        f"Fig. 8  {v0} = 29 m/s, {k} = 40",
    ]
    labels = [
        [t.get_text().split(" (")[0] for t in ax.get_legend().get_texts()][: len(ax.lines) - 3]
        for fig in drawn
        for ax in fig.axes
    ]
    assert labels[0][:2] == [f"{b0} = none, {a0} = 58°", f"{b0} = none, {a0} = 62°"]
    assert labels[1][:2] == [f"{v0} = 27 m/s", f"{v0} = 29 m/s"]
    assert labels[2][:4] == [f"{a0} = {a}°, {b0} = {b}°" for b in (115, 140) for a in (50, 52)]
    for ax in (ax for fig in drawn for ax in fig.axes):  # no two curves drawn alike
        looks = [(ln.get_color(), ln.get_linestyle()) for ln in ax.lines if "=" in ln.get_label()]
        looks = [x for x in looks if x[1] != "--" or x[0] != "0.4"]  # the diagonal
        assert len(set(looks)) == len(looks), looks
    for fig in drawn:
        assert _overlaps(fig) == []


def _spec(path) -> dict:
    import json

    return json.loads(open(path).read())["spec"]


def test_a_return_map_of_many_curves_keeps_its_legend_on_the_figure(tmp_path, drawn):
    """A study's own Fig. 8 at 16 angles of attack: the legend below the panel (19
    entries) stays on the figure (past its bottom edge the PDF cuts it off), and the panel
    as tall as the legend: the figure grows."""
    from springlegs.pipeline.jobs.returnmap import returnmap_job

    spec = {"model": "jcurve", "beta0": [115], "k_tilde": 40, "alpha0": list(range(40, 56))}
    returnmap_job("fig8", {**spec, "v0": [29]}, 12, 1.0, tmp_path / "fig8.json")
    figures.plot_fig8(str(tmp_path / "fig8.json"), "8.pdf")
    (fig,) = drawn
    assert _overlaps(fig) == []
    ax = fig.axes[0]
    assert len(ax.get_legend().get_texts()) == 16 + 3
    assert ax.get_window_extent().height >= ax.get_legend().get_window_extent().height


def test_a_design_map_of_many_springs_draws_no_two_alike(tmp_path, drawn):
    """Eleven springs of a study's own design map (more than the palette's nine colours,
    all data springs: one line style): no two draw alike in any panel, and each keeps its
    own legend entry."""
    from springlegs import metrics
    from springlegs.pipeline.jobs.design import design_table

    ds = store.sweep("jcurve", 115, [5.0, 29.0], GRID, 4, 1.0, INTEG, progress=False)
    s = metrics.write_csv(metrics.per_speed(ds), tmp_path / "s.csv")
    k = metrics.write_csv(metrics.per_k_tilde(ds), tmp_path / "k.csv")
    legs = [f"spring-{i}" for i in range(11)]
    points = [{"leg": g, "beta0": b, "name": f"{g}-{b}"} for g in legs for b in (115.0, 140.0)]
    design_table(points, [s] * len(points), [k] * len(points), 30.0, 29.0, tmp_path / "d.csv")
    figures.plot_design(str(tmp_path / "d.csv"), "d.pdf", [115])
    (fig,) = drawn
    for ax in fig.axes:
        looks = [
            (ln.get_color(), ln.get_linestyle(), ln.get_marker())
            for ln in ax.lines
            if ln.get_label() in legs
        ]
        assert len(looks) == len(legs) and len(set(looks)) == len(legs), looks
    assert [t.get_text() for t in fig.legends[0].get_texts()][: len(legs)] == legs
    assert _overlaps(fig) == []


def test_the_design_map_legend_and_titles_keep_off_the_panels(tmp_path, drawn):
    from springlegs import metrics
    from springlegs.pipeline.jobs.design import design_table

    points, per_speed, per_k = [], [], []
    for leg in ("jcurve", "constant"):
        for b in (115, 140, 165):
            name = f"{leg}-{b}"
            ds = store.sweep(leg, b, [5.0, 7.0, 29.0], GRID, 4, 1.0, INTEG, progress=False)
            points.append({"leg": leg, "beta0": float(b), "name": name})
            per_speed.append(metrics.write_csv(metrics.per_speed(ds), tmp_path / f"{name}_s.csv"))
            per_k.append(metrics.write_csv(metrics.per_k_tilde(ds), tmp_path / f"{name}_k.csv"))
    design_table(points, per_speed, per_k, 30.0, 7.0, tmp_path / "design.csv")
    figures.plot_design(str(tmp_path / "design.csv"), "d.pdf", [115, 165])
    assert _overlaps(drawn[0]) == []
    assert [t.get_text() for t in drawn[0].legends[0].get_texts()] == [
        "J-curve",
        "constant",
        "at least this: the sweep's top",
        "at most this: the sweep's bottom",
    ]
    # each speed at the sweep's top (bottom) of the table, and no other, is a triangle
    rows = metrics.read_csv(tmp_path / "design.csv")
    for i, (key, edge, mark) in enumerate(
        [("v_highest", "v_swept_max", "^"), ("v_lowest", "v_swept_min", "v")]
    ):
        ax = drawn[0].axes[i]
        for leg in ("jcurve", "constant"):
            want = [r["beta0"] for r in rows if r["leg"] == leg and r[key] == r[edge]]
            color = ax.lines[[ln.get_label() for ln in ax.lines].index(styles.MODEL_LABEL[leg])]
            got = [
                x
                for ln in ax.lines
                if ln.get_marker() == mark and ln.get_color() == color.get_color()
                for x in ln.get_xdata()
            ]
            assert got == want, (key, leg)
    assert any(r["v_highest"] < r["v_swept_max"] for r in rows)  # a speed that is no bound


def _readings_matrix(path, n_readings: int) -> None:
    """A matrix.csv of ``n_readings`` readings of the five knobs (the columns the readings
    study writes), each judged on every claim, some verdicts of each kind."""
    import csv

    knobs = {
        "max_compression": ["0.29", "0.3", "0.31", "none"],
        "stability": ["survive", "period1-1mm", "period12-1mm"],
        "integrator": ["dop853", "ode45", "ode45-rtol1e-6", "rk4-1ms", "rk4-0.1ms"],
        "g": ["9.81", "9.8"],
        "grid": ["64", "127", "253"],
    }
    claims = [f"C{i}" for i in range(1, 11)] + [f"Q{i}" for i in range(1, 10)]
    verdicts = ["reproduced", "reproduced within tolerance", "not reproduced", "not evaluated"]
    cols = ["reading", "design", *knobs, "claim", "configuration", "verdict"]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for i, values in enumerate(
            itertools.islice(itertools.product(*knobs.values()), n_readings)
        ):
            name = ",".join(f"{k}={v}" for k, v in zip(knobs, values, strict=True))
            for j, c in enumerate(claims):
                w.writerow([name, "factorial", *values, c, "jcurve-115", verdicts[(i + j) % 4]])


@pytest.mark.parametrize("n", [17, 163])  # the one-at-a-time set; the full design
def test_the_readings_figure_labels_every_reading_readably(tmp_path, n, drawn):
    """Each reading's row label (its knob values) is at least 7 pt, apart from the next
    one, and on the figure, as are the claims, the title and the key."""
    _readings_matrix(tmp_path / "matrix.csv", n)
    figures.plot_readings(str(tmp_path / "matrix.csv"), "r.pdf")
    (fig,) = drawn
    assert _overlaps(fig) == []
    ax = fig.axes[0]
    r = fig.canvas.get_renderer()
    for ticks, least in ((ax.get_yticklabels(), 7), (ax.get_xticklabels(), 8)):
        assert all(t.get_fontsize() >= least for t in ticks)
        boxes = sorted((t.get_window_extent(r) for t in ticks), key=lambda b: (b.y0, b.x0))
        assert all(fig.bbox.contains(b.x0, b.y0) and fig.bbox.contains(b.x1, b.y1) for b in boxes)
        assert not any(a.overlaps(b) for a, b in itertools.pairwise(boxes))
    assert len(ax.get_yticklabels()) == n


def _marked(ax) -> list[tuple[float, float]]:
    """The points a panel draws as markers alone (no line through them)."""
    return [
        (float(x), float(y))
        for ln in ax.lines
        if ln.get_linestyle() == "None" and ln.get_marker() == "o"
        for x, y in zip(ln.get_xdata(), ln.get_ydata(), strict=True)
    ]


def test_a_value_with_no_neighbour_is_marked_where_a_line_would_draw_nothing():
    """A line through one point draws nothing: a value between gaps (a k~ row stable
    alone among rows that are not) or a study of one speed gets a marker, in the line's
    colour; a value with a neighbour is left to the line."""
    fig, ax = plt.subplots()
    y = [float("nan"), 3.0, float("nan"), 4.0, 5.0, float("nan"), 6.0]
    figures._lone_points(ax, [0, 1, 2, 3, 4, 5, 6], y, {"color": "C3"})
    assert _marked(ax) == [(1.0, 3.0), (6.0, 6.0)]
    assert ax.lines[0].get_color() == "C3"
    figures._lone_points(ax, [0, 1], [1.0, 2.0], {"color": "C1"})  # a line: nothing to mark
    assert len(ax.lines) == 1


def test_fig5_of_a_study_of_one_speed_shows_each_configurations_values(tmp_path, drawn):
    """A study of one speed: panels (b) and (c) mark each configuration's alpha1 and stable
    cells at that speed; in panel (a) every k~ row with a stable speed is marked or on a
    line to a neighbouring row's (at 11 m/s on this 6 x 6 grid both legs have rows stable
    alone)."""
    from springlegs import metrics

    cfg = {"slip": {"model": "slip"}, "jcurve-115": {"model": "jcurve", "beta0": 115}}
    st = styles.styles(cfg, styles.beta0_colors([115.0]))
    per_speed, per_k = {}, {}
    for name, c in cfg.items():
        ds = store.sweep(c["model"], c.get("beta0"), [11.0], GRID, 4, 1.0, INTEG, progress=False)
        per_speed[name] = metrics.write_csv(metrics.per_speed(ds), tmp_path / f"{name}_s.csv")
        per_k[name] = metrics.write_csv(metrics.per_k_tilde(ds), tmp_path / f"{name}_k.csv")
    figures.plot_fig5(per_speed, per_k, "y.pdf", st, 4, (6, 6))
    a, b, c = drawn[0].axes[:3]
    want_b, want_c = set(), set()
    for name in cfg:
        (row,) = metrics.read_csv(per_speed[name])
        want_b.add((11.0, float(row["alpha1_deg"])))
        want_c.add((11.0, float(row["stable_cells"])))
    assert any(y > 0 for _, y in want_c)  # a configuration with stable cells at 11 m/s
    assert set(_marked(b)) == want_b and set(_marked(c)) == want_c
    marked, rows_shown = set(_marked(a)), 0
    for name in cfg:
        rows = metrics.read_csv(per_k[name])
        shown = [r["v_high"] == r["v_high"] for r in rows]  # not NaN
        for i, s in enumerate(shown):
            if s:
                rows_shown += 1
                neighbour = (i > 0 and shown[i - 1]) or (i + 1 < len(shown) and shown[i + 1])
                k = float(rows[i]["k_tilde"])
                assert neighbour or (k, 11.0) in marked, (name, k)
    assert rows_shown and marked and all(y == 11.0 for _, y in marked)

"""Issue 12 §3: the figures follow the config. A configuration added to the config gets a
style and appears in the figures with no code change."""

import pytest

import springlegs as sl
from springlegs import store
from springlegs.pipeline import figures, styles
from springlegs.pipeline.config import study_beta0s

GRID = sl.Grid(0, 50, 6, 30, 90, 6)
INTEG = sl.Integrator(1e-10, 1e-12)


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
    assert st["jcurve-150"]["label"] == "J-curve, β0 = 150°"
    assert st["jcurve-120-soft"]["label"] == "J-curve, β0 = 120°, max compression 0.35"
    assert st["jcurve-120-soft"]["color"] == styles.PALETTE[0]


def test_the_study_colours_every_knee_angle_it_draws():
    cfg = {
        "configurations": {"slip": {"model": "slip"}, "c": {"model": "constant", "beta0": 150}},
        "returnmaps": {"m": {"model": "jcurve", "beta0": [100, 150]}, "s": {"model": "slip"}},
        "figures": {"fig4_beta0": [170]},
    }
    assert study_beta0s(cfg) == [100.0, 150.0, 170.0]


def test_fig6_has_a_row_per_configuration_and_a_column_per_speed(tmp_path, monkeypatch):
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
    drawn = {}
    monkeypatch.setattr(figures, "_save", lambda fig, out: drawn.setdefault("fig", fig))
    st = styles.styles(configs, styles.beta0_colors([150]))
    figures.plot_fig6(stores, tmp_path / "f.pdf", [7.0, 5.0, 9.0], st)
    titles = [ax.get_title() for ax in drawn["fig"].axes if ax.get_title()]
    assert [t.split(":")[0] for t in titles] == [
        "constant, β0 = 150°, v0 = 7 m/s",
        "constant, β0 = 150°, v0 = 5 m/s",
        "J-curve, β0 = 150°, v0 = 7 m/s",
        "J-curve, β0 = 150°, v0 = 5 m/s",
    ]
    # 9 m/s was not swept: those panels say so instead of a map
    texts = [t.get_text() for ax in drawn["fig"].axes for t in ax.texts]
    assert texts == ["constant, β0 = 150°\n9 m/s not swept", "J-curve, β0 = 150°\n9 m/s not swept"]
    n_stable = int((store.read_store(stores["jcurve-150"]).steps.sel(v0=5.0) == 4).sum())
    assert titles[3] == f"J-curve, β0 = 150°, v0 = 5 m/s: {n_stable} stable"


@pytest.mark.parametrize("beta0s", [[115, 165], [100, 140, 175]])
def test_fig4_draws_the_configured_knee_angles(tmp_path, monkeypatch, beta0s):
    from springlegs.pipeline.jobs.metrics import fig4_forces

    fig4_forces(str(tmp_path / "f.csv"), beta0s, n=11)
    drawn = {}
    monkeypatch.setattr(figures, "_save", lambda fig, out: drawn.setdefault("fig", fig))
    figures.plot_fig4(str(tmp_path / "f.csv"), "x.pdf", beta0s, styles.beta0_colors(beta0s))
    labels = [ln.get_label() for ln in drawn["fig"].axes[0].lines if not ln.get_label()[0] == "_"]
    want = ["SLIP"]
    for b in beta0s:
        want += [f"J-curve, β0 = {b}°", f"constant, β0 = {b}°"]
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
        "label": "soft (knee spring as data, pchip), β0 = 140°",
    }
    st = styles.configuration_style("slip-nl", {"model": "slip", "spring": spring}, colors)
    assert st["label"] == "slip-nl (leg spring as data, pchip)" and st["color"] == "black"

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import store_dir

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821

out = sm.output[0]
rule = sm.rule
colors = styles.beta0_colors(sm.params.beta0s)  # one colour per knee angle of the study
if rule == "plot_fig4":
    figures.plot_fig4(sm.input.forces, out, sm.params.fig4_beta0, colors)
elif rule == "plot_fig5":
    names = sm.params.names
    figures.plot_fig5(
        dict(zip(names, sm.input.per_speed, strict=True)),
        dict(zip(names, sm.input.per_k, strict=True)),
        out,
        styles.styles(dict(sm.params.configurations), colors),
        max_steps=sm.params.max_steps,
        grid_shape=tuple(sm.params.grid_shape),
    )
elif rule == "plot_fig6":
    p = sm.params
    stores = dict(zip(p.names, map(store_dir, sm.input.stores), strict=True))
    figures.plot_fig6(
        stores,
        out,
        list(p.fig6_speeds),
        styles.styles(dict(p.configurations), colors),
        expected=dict(p.sweep),
        speeds=list(p.speeds),
    )
elif rule == "plot_fig7":
    extra = list(sm.input.extra)
    figures.plot_fig7(sm.input.a[0], sm.input.b[0], out, colors, extra[0] if extra else None)
elif rule == "plot_fig8":
    figures.plot_fig8(sm.input.rm[0], out)
elif rule == "plot_design":
    figures.plot_design(sm.input.table, out, list(sm.params.paper_beta0s))
elif rule == "plot_readings":
    figures.plot_readings(sm.input.matrix, sm.output.readings)
    figures.plot_resolution(sm.input.summary, sm.output.resolution)
else:
    raise ValueError(f"plot_figure.py does not know rule {rule!r}")

"""Glue of the Snakemake rule plot_fig5 (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

p, names = sm.params, sm.params.names
colors = styles.beta0_colors(p.beta0s)  # one colour per knee angle of the study
figures.plot_fig5(
    dict(zip(names, sm.input.per_speed, strict=True)),
    dict(zip(names, sm.input.per_k, strict=True)),
    sm.output[0],
    styles.styles(dict(p.configurations), colors),
    max_steps=p.max_steps,
    grid_shape=tuple(p.grid_shape),
)

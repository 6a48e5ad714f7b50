"""Glue of the Snakemake rule plot_fig6 (workflow/rules): the work is in the library."""

from _common import start, store_dir

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

p = sm.params
colors = styles.beta0_colors(p.beta0s)  # one colour per knee angle of the study
figures.plot_fig6(
    dict(zip(p.names, map(store_dir, sm.input.stores), strict=True)),
    sm.output[0],
    list(p.fig6_speeds),
    styles.styles(dict(p.configurations), colors),
    expected=dict(p.sweep),
    speeds=list(p.speeds),
)

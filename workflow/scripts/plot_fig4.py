"""Glue of the Snakemake rule plot_fig4 (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

colors = styles.beta0_colors(sm.params.beta0s)  # one colour per knee angle of the study
figures.plot_fig4(
    sm.input.forces, sm.output[0], sm.params.fig4_beta0, colors, dict(sm.params.extra)
)

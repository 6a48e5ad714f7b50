"""Glue of the Snakemake rule plot_fig7 (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

colors = styles.beta0_colors(sm.params.beta0s)  # one colour per knee angle of the study
a, b = sm.input.a[0], sm.input.b[0]
figures.plot_fig7(a, b, sm.output[0], colors, list(sm.input.extra_a), list(sm.input.extra_b))

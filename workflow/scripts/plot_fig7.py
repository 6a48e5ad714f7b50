"""Glue of the Snakemake rule plot_fig7 (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

colors = styles.beta0_colors(sm.params.beta0s)  # one colour per knee angle of the study
extra = list(sm.input.extra)
figures.plot_fig7(sm.input.a[0], sm.input.b[0], sm.output[0], colors, extra[0] if extra else None)

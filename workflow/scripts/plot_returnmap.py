"""Glue of the Snakemake rule plot_returnmap (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures, styles

sm = snakemake  # noqa: F821
start(sm)

colors = styles.beta0_colors(sm.params.beta0s)  # one colour per knee angle of the study
figures.plot_returnmap(sm.input.rm, sm.output[0], colors)

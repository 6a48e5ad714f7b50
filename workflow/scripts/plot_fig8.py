"""Glue of the Snakemake rule plot_fig8 (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures

sm = snakemake  # noqa: F821
start(sm)

figures.plot_fig8(sm.input.rm[0], sm.output[0], list(sm.input.extra))

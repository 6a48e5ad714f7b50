"""Glue of the Snakemake rule plot_design (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures

sm = snakemake  # noqa: F821
start(sm)

figures.plot_design(sm.input.table, sm.output[0], list(sm.params.paper_beta0s))

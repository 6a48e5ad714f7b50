"""Glue of the Snakemake rule plot_optimize (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.figures import plot_optimize

sm = snakemake  # noqa: F821
start(sm)

i = sm.input
plot_optimize(i.trials, i.pareto, i.references, sm.params.search, sm.output[0])

"""Glue of the Snakemake rule plot_readings (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline import figures

sm = snakemake  # noqa: F821
start(sm)

figures.plot_readings(sm.input.matrix, sm.output.readings)
figures.plot_resolution(sm.input.summary, sm.output.resolution)

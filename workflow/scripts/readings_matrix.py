"""Glue of the Snakemake rule readings_matrix (workflow/rules): the work is in the library."""

from _common import start

from paper_checks import readings
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821
start(sm)

readings.write_matrix(
    sm.input.oat,
    list(sm.input.factorial),
    load_yaml(sm.input.registry),
    dict(sm.params.section),
    sm.output.csv,
    sm.output.summary,
    sm.output.md,
)

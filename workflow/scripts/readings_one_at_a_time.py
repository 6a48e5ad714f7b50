"""Glue of the rule readings_one_at_a_time (workflow/rules): the work is in the library."""

from _common import start

from paper_checks import readings
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821
start(sm, kernels=True)

p = sm.params
readings.run_one_at_a_time(
    dict(p.section),
    load_yaml(sm.input.registry),
    sm.input.checks,
    dict(p.sweep),
    list(p.speeds),
    dict(p.grid),
    sm.output[0],
    dict(p.study),
)

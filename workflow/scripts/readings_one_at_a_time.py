"""Glue of the rule readings_one_at_a_time (workflow/rules): the work is in the library."""

from _common import start, store_dir

from paper_checks import readings
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821
start(sm, kernels=True)

p, i = sm.params, sm.input
ctx = readings.study_context(
    load_yaml(i.registry),
    i.checks,
    dict(p.sweep),
    list(p.speeds),
    dict(p.grid),
    dict(zip(p.names, i.per_speed, strict=True)),
    dict(zip(p.names, map(store_dir, i.stores), strict=True)),
    dict(p.study),
)
readings.run_one_at_a_time(dict(p.section), ctx, sm.output[0])

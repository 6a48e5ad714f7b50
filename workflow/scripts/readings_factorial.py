"""Glue of the Snakemake rule readings_factorial (workflow/rules): the work is in the library."""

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
readings.run_factorial_chunk(
    dict(p.section), ctx, i.oat, int(sm.wildcards.share[1:]), int(p.section["chunks"]), sm.output[0]
)

"""Glue of the Snakemake rule compute_reading (workflow/rules): the work is in the library."""

from _common import start, store_dir

from paper_checks import readings
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821
start(sm, kernels=True)

p, i = sm.params, sm.input
ctx = readings.Context(
    load_yaml(i.registry),
    dict(p.sweep),
    list(p.speeds),
    dict(p.grid),
    dict(zip(p.names, i.per_speed, strict=True)),
    stores=dict(zip(p.names, map(store_dir, i.stores), strict=True)),
)
readings.run_group_reading(sm.wildcards.group, dict(p.reading), ctx, sm.output[0])

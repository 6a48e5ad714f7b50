"""Glue of the Snakemake rule compute_variant (workflow/rules): the work is in the library."""

from _common import start, store_dir

from paper_checks.variants import run_variant
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821
start(sm, kernels=True)

p, i = sm.params, sm.input
run_variant(
    sm.wildcards.variant,
    dict(p.spec),
    dict(p.sweep),
    list(p.speeds),
    load_yaml(i.registry),
    dict(zip(p.names, i.per_speed, strict=True)),
    sm.output[0],
    dict(zip(p.names, map(store_dir, i.stores), strict=True)),
)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

sm = snakemake  # noqa: F821
setup(sm)
from paper_checks.variants import run_variant  # noqa: E402
from springlegs.pipeline.config import load_yaml  # noqa: E402

p, i = sm.params, sm.input
run_variant(
    sm.wildcards.variant,
    dict(p.spec),
    dict(p.sweep),
    list(p.speeds),
    load_yaml(i.registry),
    dict(zip(p.names, i.per_speed, strict=True)),
    dict(zip(p.names, i.per_k, strict=True)),
    sm.output[0],
)

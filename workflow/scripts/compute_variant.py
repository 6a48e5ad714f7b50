"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from paper_checks.variants import run_variant  # noqa: E402
from springlegs.pipeline.config import load_yaml  # noqa: E402

sm = snakemake  # noqa: F821
run_variant(
    sm.wildcards.variant,
    dict(sm.params.spec),
    dict(sm.params.study),
    load_yaml(sm.input.registry),
    "results/metrics",
    sm.output[0],
)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from springlegs.pipeline.jobs import sweep_metrics  # noqa: E402

o = snakemake.output  # noqa: F821
sweep_metrics(snakemake.input.store, o.per_speed, o.per_k)  # noqa: F821

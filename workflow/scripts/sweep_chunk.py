"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from springlegs.pipeline.jobs import sweep_chunk  # noqa: E402

sweep_chunk(snakemake.output[0], snakemake.params.sweep, snakemake.params.speeds,  # noqa: F821
            threads=snakemake.threads)  # noqa: F821

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from springlegs.pipeline.jobs import merge_sweep  # noqa: E402

merge_sweep(list(snakemake.input), snakemake.output[0])  # noqa: F821

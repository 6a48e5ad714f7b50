"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

sm = snakemake  # noqa: F821
setup(sm)
from springlegs.pipeline.jobs.sweep import sweep_chunk  # noqa: E402

sweep_chunk(sm.output[0], sm.params.sweep, sm.params.speeds, threads=sm.threads)

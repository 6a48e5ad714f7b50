"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from springlegs.pipeline.jobs.sweep import sweep_chunk

sm = snakemake  # noqa: F821

sweep_chunk(sm.output[0], sm.params.sweep, sm.params.speeds, threads=sm.threads)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from springlegs.pipeline.jobs.sweep import sweep_batch

sm = snakemake  # noqa: F821

sweep_batch(sm.output[0], list(sm.params.parts), threads=sm.threads)

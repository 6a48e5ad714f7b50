"""Glue of the Snakemake rule sweep_chunk (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.jobs.sweep import sweep_batch

sm = snakemake  # noqa: F821
start(sm, kernels=True)

sweep_batch(sm.output[0], list(sm.params.parts), threads=sm.threads)

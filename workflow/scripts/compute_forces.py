"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from springlegs.pipeline.jobs.metrics import fig4_forces

sm = snakemake  # noqa: F821

fig4_forces(sm.output[0], sm.params.beta0s, max_compression=sm.params.max_compression)

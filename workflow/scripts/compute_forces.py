"""Glue of the Snakemake rule compute_forces (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.jobs.metrics import fig4_forces

sm = snakemake  # noqa: F821
start(sm)

fig4_forces(
    sm.output[0],
    sm.params.beta0s,
    max_compression=sm.params.max_compression,
    extra=dict(sm.params.extra),
)

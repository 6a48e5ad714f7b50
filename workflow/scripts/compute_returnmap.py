"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from springlegs.pipeline.jobs.returnmap import returnmap_job

sm = snakemake  # noqa: F821

p = sm.params
returnmap_job(
    sm.wildcards.rm,
    dict(p.spec),
    p.n_points,
    p.span,
    sm.output[0],
    dict(p.integrator),
    p.max_compression,
)

"""Glue of the Snakemake rule compute_returnmaps (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.jobs.returnmap import returnmap_job

sm = snakemake  # noqa: F821
start(sm, kernels=True)

p = sm.params
for name, out in zip(p.names, sm.output, strict=True):
    returnmap_job(
        name,
        dict(p.specs[name]),
        p.n_points,
        p.span,
        out,
        dict(p.integrator),
        p.max_compression,
    )

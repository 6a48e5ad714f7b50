"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from springlegs.pipeline.jobs import returnmap_job  # noqa: E402

p = snakemake.params  # noqa: F821
returnmap_job(snakemake.wildcards.rm, dict(p.spec), p.n_points, p.span,  # noqa: F821
              snakemake.output[0])  # noqa: F821

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from springlegs.pipeline.jobs import fig4_forces  # noqa: E402

fig4_forces(snakemake.output[0], max_compression=snakemake.params.max_compression)  # noqa: F821

"""Glue of the Snakemake rule optimize_tables (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.jobs.optimize import write_tables

sm = snakemake  # noqa: F821
start(sm, kernels=True)

out = {k: sm.output[k] for k in ("trials", "pareto", "references", "md")}
write_tables(sm.config, out, threads=sm.threads)

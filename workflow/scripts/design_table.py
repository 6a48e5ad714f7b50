"""Glue of the Snakemake rule design_table (workflow/rules): the work is in the library."""

from _common import start

from springlegs.pipeline.jobs.design import write_design

sm = snakemake  # noqa: F821
start(sm)

p = sm.params
write_design(
    list(p.points),
    list(sm.input.per_speed),
    list(sm.input.per_k),
    p.k_tilde,
    p.v0,
    list(p.paper_beta0s),
    sm.output.csv,
    sm.output.md,
)

"""Glue of the Snakemake rule compute_metrics (workflow/rules): the work is in the library."""

from _common import start, store_dir

from springlegs.pipeline.jobs.metrics import sweep_metrics

sm = snakemake  # noqa: F821
start(sm)

o = sm.output
sweep_metrics(store_dir(sm.input.store), sm.params.sweep, sm.params.speeds, o.per_speed, o.per_k)

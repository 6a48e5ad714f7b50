"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import store_dir

from springlegs.pipeline.jobs.metrics import sweep_metrics

sm = snakemake  # noqa: F821

o = sm.output
sweep_metrics(store_dir(sm.input.store), sm.params.sweep, sm.params.speeds, o.per_speed, o.per_k)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup, store_dir

sm = snakemake  # noqa: F821
setup(sm)
from springlegs.pipeline.jobs.metrics import sweep_metrics  # noqa: E402

o = sm.output
sweep_metrics(store_dir(sm.input.store), sm.params.sweep, sm.params.speeds, o.per_speed, o.per_k)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import store_dir

from springlegs.pipeline.jobs.sweep import merge_sweep

sm = snakemake  # noqa: F821

merge_sweep(list(sm.input.chunks), store_dir(sm.output[0]), sm.params.sweep, sm.params.speeds)

"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup, store_dir

sm = snakemake  # noqa: F821
setup(sm)
from springlegs.pipeline.jobs.sweep import merge_sweep  # noqa: E402

merge_sweep(list(sm.input.chunks), store_dir(sm.output[0]), sm.params.sweep, sm.params.speeds)

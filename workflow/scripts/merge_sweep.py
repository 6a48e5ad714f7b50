"""Glue of the Snakemake rule merge_sweep (workflow/rules): the work is in the library."""

from _common import start, store_dir

from springlegs.pipeline.jobs.sweep import chunk_store, merge_sweep

sm = snakemake  # noqa: F821
start(sm)

name = sm.wildcards.name
chunks = [chunk_store(d, name) for d in sm.input.chunks]
merge_sweep(chunks, store_dir(sm.output[0]), sm.params.sweep, sm.params.speeds)

"""Glue of the Snakemake rule optimize_worker (workflow/rules): the work is in the library."""

import json

from _common import start

from springlegs.pipeline.optimize import run_worker

sm = snakemake  # noqa: F821
start(sm, kernels=True)

w = sm.wildcards
record = run_worker(sm.config, int(w.round), int(w.worker), threads=sm.threads)
with open(sm.output[0], "w") as fh:
    json.dump(record, fh, indent=1, sort_keys=True)
    fh.write("\n")

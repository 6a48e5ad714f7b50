"""Glue of the Snakemake rule optimize_study (workflow/rules): the work is in the library."""

import json

from _common import start

from springlegs.pipeline.optimize import create_study

sm = snakemake  # noqa: F821
start(sm)

with open(sm.output[0], "w") as fh:
    json.dump(create_study(sm.config), fh, indent=1, sort_keys=True)
    fh.write("\n")

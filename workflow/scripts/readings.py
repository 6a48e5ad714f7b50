"""Glue of a Snakemake rule (see workflow/rules/readings.smk); the work is in the library."""

from paper_checks import readings
from springlegs.pipeline.config import load_yaml

sm = snakemake  # noqa: F821

p = sm.params
registry = load_yaml(sm.input.registry)
if sm.rule == "readings_one_at_a_time":
    readings.run_one_at_a_time(
        dict(p.section),
        registry,
        sm.input.checks,
        dict(p.sweep),
        list(p.speeds),
        dict(p.grid),
        sm.output[0],
        dict(p.study),
    )
elif sm.rule == "readings_factorial":
    i = int(sm.wildcards.share[1:])
    readings.run_factorial_chunk(
        dict(p.section),
        registry,
        sm.input.checks,
        sm.input.oat,
        i,
        int(p.section["chunks"]),
        dict(p.sweep),
        list(p.speeds),
        dict(p.grid),
        sm.output[0],
        dict(p.study),
    )
elif sm.rule == "readings_matrix":
    readings.write_matrix(
        sm.input.oat,
        list(sm.input.factorial),
        registry,
        dict(p.section),
        sm.output.csv,
        sm.output.summary,
        sm.output.md,
    )
else:
    raise ValueError(f"readings.py does not know rule {sm.rule!r}")

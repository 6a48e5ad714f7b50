"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

sm = snakemake  # noqa: F821
setup(sm)
from paper_checks.run import walltime_report  # noqa: E402

walltime_report(list(sm.input.benchmarks), sm.output.md, sm.output.html)

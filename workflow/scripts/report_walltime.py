"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from paper_checks.run import walltime_report

sm = snakemake  # noqa: F821

walltime_report(list(sm.input.benchmarks), sm.output.md, sm.output.html)

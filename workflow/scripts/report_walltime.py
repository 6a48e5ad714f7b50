"""Glue of the Snakemake rule report_walltime (workflow/rules): the work is in the library."""

from _common import start

from paper_checks.run import walltime_report

sm = snakemake  # noqa: F821
start(sm)

walltime_report(list(sm.input.benchmarks), sm.output.md, sm.output.html)

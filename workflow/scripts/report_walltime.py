"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from paper_checks.run import walltime_report  # noqa: E402

walltime_report(snakemake.params.benchmarks, snakemake.output[0])  # noqa: F821

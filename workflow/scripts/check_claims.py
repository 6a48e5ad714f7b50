"""Glue of a Snakemake rule (see workflow/rules); the work is in the library."""

from _common import setup

setup(snakemake)  # noqa: F821
from paper_checks.run import check_claims  # noqa: E402

sm = snakemake  # noqa: F821
check_claims(
    dict(sm.params.study),
    sm.input.registry,
    "results",
    list(sm.input.variants),
    list(sm.input.figures),
    list(sm.input.stores),
    sm.output.checks,
    sm.output.report,
)

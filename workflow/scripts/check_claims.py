"""Glue of the Snakemake rule check_claims (workflow/rules): the work is in the library."""

from _common import start, store_dir

from paper_checks.run import check_claims
from paper_checks.stale import stale_outputs

sm = snakemake  # noqa: F821
start(sm)

p, i, o = sm.params, sm.input, sm.output
check_claims(
    dict(p.study),
    i.registry,
    stores=dict(zip(p.names, map(store_dir, i.stores), strict=True)),
    returnmaps=dict(zip(p.returnmaps, i.returnmaps, strict=True)),
    forces=i.forces,
    reading_paths=list(i.readings),
    figures=list(p.figures),
    expected=dict(p.sweep),
    speeds=list(p.speeds),
    out_checks=o.checks,
    out_report=o.report,
    out_html=o.html,
    # the study has no design section (not a claim's input): its points are not listed
    stale=[str(x) for x in stale_outputs("results", dict(p.study), with_design=False)],
)

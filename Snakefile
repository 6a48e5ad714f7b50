# Replication of "Influence of 'J'-Curve Spring Stiffness on Running Speeds of
# Segmented Legs during High-Speed Locomotion". Run: snakemake -j2
from snakemake.utils import min_version

min_version("9.0")


# The paper's study unless a whole study is given with --configfile (e.g. config/smoke.yaml);
# a --config KEY=VALUE alone overrides keys of the default.
if "configurations" not in config:

    configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/returnmaps.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/checks.smk"


rule all:
    """Every result of the study: stores, metrics, figures, the checks and the report."""
    input:
        final_targets(),

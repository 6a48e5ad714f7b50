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
include: "workflow/rules/design.smk"
include: "workflow/rules/readings.smk"
include: "workflow/rules/optimize.smk"


# Rules that read a few files and write one, in at most a few seconds: on a cluster they run
# where Snakemake runs instead of as cluster jobs, each of which costs two Snakemake starts
# and its scheduling, more than their work; a local run is unchanged.
# The sweeps and the readings' computations are cluster jobs.
localrules:
    all,
    merge_sweep,
    compute_metrics,
    compute_forces,
    compute_returnmaps,
    compute_reading,
    plot_fig4,
    plot_fig5,
    plot_fig6,
    plot_fig7,
    plot_fig8,
    plot_returnmap,
    check_claims,
    report_walltime,
    design_table,
    plot_design,
    design,
    readings_matrix,
    plot_readings,
    readings,
    optimize_study,
    plot_optimize,
    optimize,


rule all:
    """Every result of the study: stores, metrics, figures, the checks and the report."""
    input:
        final_targets(),

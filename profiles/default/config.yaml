# The workflow's default profile: Snakemake reads it for every run from this directory
# (`snakemake -j2`), beside any --profile (e.g. profiles/slurm); `--workflow-profile none`
# skips it.
#
# Jobs are chosen greedily (by priority, then by what they unlock) instead of by Snakemake's
# default ILP, which starts the CBC solver at every round of job selection; the same jobs
# run, sooner (BENCHMARKS.md).
scheduler: greedy

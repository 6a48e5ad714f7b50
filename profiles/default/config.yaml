# The workflow's default profile: Snakemake reads it for every run from this directory
# (`snakemake -j2`), beside any --profile (e.g. profiles/slurm); `--workflow-profile none`
# skips it.
#
# Jobs are chosen greedily (by priority, then by what they unlock) instead of by Snakemake's
# default ILP, which starts the CBC solver at every round of job selection (~40 rounds in a
# run of the study): cold `snakemake -j2` 25.7-28.2 s against 26.8-29.2 s for the ILP, with
# the sweeps' priority below (three pairs back to back; every result identical).
scheduler: greedy

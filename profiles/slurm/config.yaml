# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, pinned in the
# `slurm` extra): `snakemake --profile profiles/slurm`. Keys are snakemake's long options.
# For your cluster: set slurm_partition (and slurm_account if your site needs one) below,
# and `jobs`; see the README's cluster section.
executor: slurm
jobs: 8
latency-wait: 10
max-threads: 2               # no job asks for more CPUs than a node has (here: 2)
cores: 2                     # a group job's parallel jobs stack in series beyond 2 CPUs
default-resources:
  slurm_partition: local     # the partition of tools/local_slurm.sh; change for your cluster
  runtime: 10                # [min]
  mem_mb: 1000
  cpus_per_task: 1
# Without accounting (as on the CI cluster) sacct never sees a job finish: use squeue. The
# plugin keeps squeue only while the cluster's MinJobAge is at least 3x the first delay.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
# Measured from the default study's benchmark files with tools/slurm_resources.py
# (3x the longest job, at least 2 min; 2x the largest memory, at least 500 MB).
set-resources:
  compute_metrics: {runtime: 2, mem_mb: 500}
  compute_returnmap: {runtime: 2, mem_mb: 500}
  compute_variant: {runtime: 2, mem_mb: 500}
  merge_sweep: {runtime: 2, mem_mb: 500}
  sweep_chunk: {runtime: 2, mem_mb: 500}
# A job costs 5-12 s of scheduling on SLURM against ~2 s of work for most rules here, so
# the cheap rules run together: one job per configuration for its sweep chunks, merge and
# metrics; one for the return maps and the force table; one for the figures and checks.
# (Measured on the CI cluster, smoke study: 7 jobs, 142 s against 23 s locally; one job for
# all the sweeps took 152 s. Inside a group job the plugin runs the members one srun step
# each, which is where the time goes.)
groups:
  - sweep_chunk=sweeps
  - merge_sweep=sweeps
  - compute_metrics=sweeps
  - compute_forces=maps
  - compute_returnmap=maps
  - plot_fig4=report
  - plot_fig5=report
  - plot_fig6=report
  - plot_fig7=report
  - plot_fig8=report
  - compute_variant=report
  - check_claims=report
  - report_walltime=report
group-components:
  - maps=100
  - report=100

# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, pinned in the
# `slurm` extra): `snakemake --profile profiles/slurm`. Keys are snakemake's long options.
# For your cluster: set slurm_partition (and slurm_account if your site needs one) below,
# and `jobs`; see the README's cluster section.
executor: slurm
jobs: 8
latency-wait: 10
max-threads: 2               # no job asks for more CPUs than a node has (here: 2)
cores: 2                     # for the local rules (see the Snakefile's `localrules`)
default-resources:
  slurm_partition: local     # the partition of tools/local_slurm.sh; change for your cluster
  runtime: 10                # [min]
  mem_mb: 1000
  cpus_per_task: 1
# Without accounting (as on the CI cluster) sacct never sees a job finish: use squeue. The
# plugin keeps squeue only while the cluster's MinJobAge is at least 3x the first delay.
slurm-status-command: squeue
# The plugin checks 1 s after a submission, then waits 10 s longer after each round that
# saw no job finish (reset when one does): a short first delay keeps a finished job from
# waiting long to be seen (BENCHMARKS.md).
slurm-init-seconds-before-status-checks: 1
seconds-between-status-checks: 2
# Only the sweeps and the readings' computations are cluster jobs: the Snakefile's
# `localrules` (merge, metrics, return maps, the default run's readings, figures, checks; a
# few seconds of work each) run where Snakemake runs, since a cluster job costs two Snakemake starts (the sbatch
# step and the srun step) and its scheduling, more than their work. For the same reason one
# sweep job computes every five configurations at all their speeds (the paper's study is
# then one job). The job layout changes no result (it is in no hash, and CI compares every
# store with a local run's). For finer grids or a cluster with many free cores, lower both,
# so that the work is spread over jobs that each compute for a minute or more.
config: ["speeds_per_job=100", "configurations_per_job=5"]
# Resources measured from the default study's benchmark files with tools/slurm_resources.py
# (3x the longest job, at least 2 min; 2x the largest memory, at least 500 MB), the study run
# with this job layout.
set-resources:
  sweep_chunk: {runtime: 2, mem_mb: 600}
  # the readings study (`snakemake --profile profiles/slurm readings`)
  readings_one_at_a_time: {runtime: 3, mem_mb: 700, cpus_per_task: 2}
  readings_factorial: {runtime: 3, mem_mb: 500}
  # the spring search (`snakemake --profile profiles/slurm optimize`): each worker of each
  # round is a cluster job of two CPUs (rule threads); the default search's one worker ran
  # its 200 trials in 3-10 min on two cores, so a round of 50 takes a quarter of that
  optimize_worker: {runtime: 15, mem_mb: 1000}
  optimize_tables: {runtime: 3, mem_mb: 700, cpus_per_task: 2}

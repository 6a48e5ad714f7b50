# The workflow's default profile: Snakemake reads it for every run from this directory
# (`snakemake -j2`), beside any --profile (e.g. profiles/slurm); `--workflow-profile none`
# skips it.
#
# The rules' jobs (run: blocks calling workflow/scripts/_common.run_script) run in threads
# of the Snakemake process instead of one Python process each: the packages are imported
# and the compiled kernels loaded once per run, not once per job (~1 s each), and a fresh
# machine compiles the kernels once. The kernels release the GIL, so two jobs compute on
# two cores. Without it every job is a Snakemake process of its own (slower, same results).
force-use-threads: true

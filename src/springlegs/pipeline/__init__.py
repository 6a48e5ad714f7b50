"""Pipeline helpers called by the Snakemake rules (config, jobs, figures)."""

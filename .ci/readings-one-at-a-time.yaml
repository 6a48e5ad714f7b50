# CI's readings study: the one-at-a-time set only (the full design runs ~15 min on 2 cores;
# `snakemake -j2 readings` without this file). Merged over config/config.yaml.
readings:
  chunks: 0

# Stage 1: steps-to-fall sweeps, a few speeds (of one or a few configurations) per job, merged
# per configuration.


rule sweep_chunk:
    """Steps-to-fall grids of a batch of configurations (configurations_per_job, default one) at a chunk of the speeds: a temporary store per configuration."""
    input:
        code=code_of("sweep_chunk.py"),
    output:
        temp(directory(PATHS["chunk"])),
    log:
        "results/logs/sweep_chunk/{batch}/{chunk}.log",
    benchmark:
        "results/benchmarks/rules/sweep_chunk/{batch}/{chunk}.tsv"
    # after the return maps (priority 2): on a fresh machine the first sweep compiles the
    # grid kernel while they compile theirs, and the sweeps after it load it from the cache
    priority: 1
    threads: 1
    params:
        parts=chunk_parts,
    script:
        "../scripts/sweep_chunk.py"


rule merge_sweep:
    """One store per configuration: the chunks, each checked against the config, merged along v0."""
    input:
        code=code_of("merge_sweep.py"),
        chunks=chunks_of,
    output:
        PATHS["sweep_root"],
    log:
        "results/logs/merge_sweep/{name}.log",
    benchmark:
        "results/benchmarks/rules/merge_sweep/{name}.tsv"
    params:
        sweep=sweep_params,
        speeds=SPEEDS,
    script:
        "../scripts/merge_sweep.py"

# Stage 1: steps-to-fall sweeps, a few speeds per job, merged per configuration.


rule sweep_chunk:
    input:
        code=code_of("sweep_chunk.py"),
    output:
        directory(PATHS["chunk"]),
    params:
        sweep=sweep_params,
        speeds=chunk_speeds,
    threads: 1
    log:
        "results/logs/sweep_chunk/{name}/{chunk}.log",
    benchmark:
        "results/benchmarks/rules/sweep_chunk/{name}/{chunk}.tsv"
    script:
        "../scripts/sweep_chunk.py"


rule merge_sweep:
    input:
        code=code_of("merge_sweep.py"),
        chunks=chunks_of,
    output:
        directory(PATHS["sweep"]),
    params:
        sweep=sweep_params,
        speeds=SPEEDS,
    log:
        "results/logs/merge_sweep/{name}.log",
    benchmark:
        "results/benchmarks/rules/merge_sweep/{name}.tsv"
    script:
        "../scripts/merge_sweep.py"

# Stage 2: metrics of each sweep (spec §4) and the Fig. 4 force table.


rule compute_metrics:
    """Per-speed (stable cells, alpha1/alpha2, minimum k~) and per-k~ (speed range) metrics of one store."""
    input:
        code=code_of("compute_metrics.py"),
        store=PATHS["sweep_root"],
    output:
        per_speed=PATHS["per_speed"],
        per_k=PATHS["per_k"],
    log:
        "results/logs/compute_metrics/{name}.log",
    benchmark:
        "results/benchmarks/rules/compute_metrics/{name}.tsv"
    params:
        sweep=sweep_params,
        speeds=SPEEDS,
    script:
        "../scripts/compute_metrics.py"


rule compute_forces:
    """Fig. 4 table: normalised leg force against compression for every model and beta0."""
    input:
        code=code_of("compute_forces.py"),
    output:
        PATHS["forces"],
    log:
        "results/logs/compute_forces.log",
    params:
        beta0s=config["figures"]["fig4_beta0"],
        max_compression=config["max_compression"],
        extra=study.fig4_extra_legs(config),
    script:
        "../scripts/compute_forces.py"

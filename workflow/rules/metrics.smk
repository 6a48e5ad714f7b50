# Stage 2: metrics of each sweep (spec §4) and the Fig. 4 force table.


rule compute_metrics:
    input:
        code=code_of("compute_metrics.py"),
        store=PATHS["sweep"],
    output:
        per_speed=PATHS["per_speed"],
        per_k=PATHS["per_k"],
    params:
        sweep=sweep_params,
        speeds=SPEEDS,
    log:
        "results/logs/compute_metrics/{name}.log",
    benchmark:
        "results/benchmarks/rules/compute_metrics/{name}.tsv"
    script:
        "../scripts/compute_metrics.py"


rule compute_forces:
    input:
        code=code_of("compute_forces.py"),
    output:
        PATHS["forces"],
    params:
        max_compression=config["max_compression"],
    log:
        "results/logs/compute_forces.log",
    script:
        "../scripts/compute_forces.py"

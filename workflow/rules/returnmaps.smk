# Stage 3: apex return maps of Fig. 7 and 8.


rule compute_returnmaps:
    """Every apex return map of the config at fixed energy, with fixed points and their slopes: one JSON per map."""
    input:
        code=code_of("compute_returnmaps.py"),
    output:
        all_of("returnmap", rm=RETURNMAPS),
    log:
        "results/logs/compute_returnmaps.log",
    benchmark:
        "results/benchmarks/rules/compute_returnmaps.tsv"
    # first, beside the first sweep: each compiles its own kernel on a fresh machine, side
    # by side, and the jobs after them load both from the cache
    priority: 2
    threads: 1
    params:
        names=RETURNMAPS,
        specs=config["returnmaps"],
        n_points=config["returnmap_points"],
        span=config["returnmap_span"],
        integrator=config["integrator"],
        max_compression=config["max_compression"],
    script:
        "../scripts/compute_returnmaps.py"

# Stage 3: apex return maps of Fig. 7 and 8.


rule compute_returnmap:
    """Apex return map(s) of one figure at fixed energy, with fixed points and their slopes."""
    input:
        code=code_of("compute_returnmap.py"),
    output:
        PATHS["returnmap"],
    params:
        spec=returnmap_spec,
        n_points=config["returnmap_points"],
        span=config["returnmap_span"],
        integrator=config["integrator"],
        max_compression=config["max_compression"],
    log:
        "results/logs/compute_returnmap/{rm}.log",
    benchmark:
        "results/benchmarks/rules/compute_returnmap/{rm}.tsv"
    run:
        run_script("compute_returnmap.py", rule, input, output, params, wildcards, threads, log)

# Stage 5: the claims re-measured under knob variants, then checked and reported.


rule compute_variant:
    input:
        code=code_of("compute_variant.py"),
        per_speed=all_of("per_speed", name=NAMES),
        per_k=all_of("per_k", name=NAMES),
        registry=REGISTRY_PATH,
    output:
        PATHS["variant"],
    params:
        spec=variant_spec,
        names=NAMES,
        sweep=SWEEP_PARAMS,
        speeds=SPEEDS,
    threads: 1
    log:
        "results/logs/compute_variant/{variant}.log",
    benchmark:
        "results/benchmarks/rules/compute_variant/{variant}.tsv"
    script:
        "../scripts/compute_variant.py"


rule check_claims:
    input:
        code=code_of("check_claims.py"),
        stores=all_of("sweep", name=NAMES),
        returnmaps=all_of("returnmap", rm=RETURNMAPS),
        forces=PATHS["forces"],
        variants=all_of("variant", variant=VARIANTS),
        registry=REGISTRY_PATH,
    output:
        checks=PATHS["checks"],
        provenance=PATHS["provenance"],
        report=PATHS["report"],
    params:
        names=NAMES,
        returnmaps=RETURNMAPS,
        figures=all_of("figure", fig=FIGURES),
        sweep=SWEEP_PARAMS,
        speeds=SPEEDS,
        study=STUDY,
    log:
        "results/logs/check_claims.log",
    script:
        "../scripts/check_claims.py"


rule report_walltime:
    input:
        code=code_of("report_walltime.py"),
        checks=PATHS["checks"],
        benchmarks=benchmark_files(),
    output:
        PATHS["walltime"],
    log:
        "results/logs/report_walltime.log",
    script:
        "../scripts/report_walltime.py"

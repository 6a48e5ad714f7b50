# Stage 5: the claims re-measured under knob variants, then checked and reported.


rule compute_variant:
    input:
        CORE_SOURCES,
        per_speed=all_of("per_speed", name=NAMES),
        per_k=all_of("per_k", name=NAMES),
        registry=REGISTRY_PATH,
    output:
        PATHS["variant"],
    params:
        spec=variant_spec,
        study=config,
    threads: 1
    log:
        "results/logs/compute_variant/{variant}.log",
    benchmark:
        "results/benchmarks/rules/compute_variant/{variant}.tsv"
    script:
        "../scripts/compute_variant.py"


rule check_claims:
    input:
        stores=all_of("sweep", name=NAMES),
        returnmaps=all_of("returnmap", rm=RETURNMAPS),
        forces=PATHS["forces"],
        variants=all_of("variant", variant=VARIANTS),
        figures=all_of("figure", fig=FIGURES),
        registry=REGISTRY_PATH,
    output:
        checks=PATHS["checks"],
        provenance=PATHS["provenance"],
        report=PATHS["report"],
    params:
        study=config,
    log:
        "results/logs/check_claims.log",
    script:
        "../scripts/check_claims.py"


rule report_walltime:
    input:
        PATHS["checks"],
    output:
        PATHS["walltime"],
    params:
        benchmarks=benchmark_files(),
    script:
        "../scripts/report_walltime.py"

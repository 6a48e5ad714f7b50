# Stage 5: the claims re-measured under knob variants, then checked and reported.


rule compute_variant:
    """The quantitative claims recomputed with one knob moved, on the speeds that decide them."""
    input:
        code=code_of("compute_variant.py"),
        stores=all_of("sweep_root", name=NAMES),
        per_speed=all_of("per_speed", name=NAMES),
        registry=REGISTRY_PATH,
    output:
        PATHS["variant"],
    log:
        "results/logs/compute_variant/{variant}.log",
    benchmark:
        "results/benchmarks/rules/compute_variant/{variant}.tsv"
    threads: 1
    params:
        spec=variant_spec,
        names=NAMES,
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
    script:
        "../scripts/compute_variant.py"


rule check_claims:
    """Every claim measured from the results and given a verdict: checks.json and the report."""
    input:
        code=code_of("check_claims.py"),
        stores=all_of("sweep_root", name=NAMES),
        returnmaps=all_of("returnmap", rm=RETURNMAPS),
        forces=PATHS["forces"],
        variants=all_of("variant", variant=VARIANTS),
        registry=REGISTRY_PATH,
    output:
        checks=PATHS["checks"],
        provenance=PATHS["provenance"],
        report=PATHS["report"],
        html=report(
            PATHS["report_html"], caption="../report/replication.rst", category="Replication"
        ),
    log:
        "results/logs/check_claims.log",
    params:
        names=NAMES,
        returnmaps=RETURNMAPS,
        figures=all_of("figure", fig=FIGURES),
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
        study=STUDY,
    script:
        "../scripts/check_claims.py"


rule report_walltime:
    """Wall time per rule from the benchmark files (not byte-stable, so kept apart)."""
    input:
        code=code_of("report_walltime.py"),
        checks=PATHS["checks"],
        benchmarks=benchmark_files(),
    output:
        md=PATHS["walltime"],
        html=report(
            PATHS["walltime_html"], caption="../report/walltime.rst", category="Replication"
        ),
    log:
        "results/logs/report_walltime.log",
    script:
        "../scripts/report_walltime.py"

# Stage 5: the quantitative claims re-measured under the readings of readings.noise and
# readings.explain, then every claim checked and reported.


rule compute_reading:
    """The quantitative claims under one reading of readings.noise or readings.explain, on
    the speeds that decide them."""
    input:
        code=code_of("compute_reading.py"),
        stores=all_of("sweep_root", name=NAMES),
        per_speed=all_of("per_speed", name=NAMES),
        registry=registry,
    output:
        PATHS["reading"],
    log:
        "results/logs/compute_reading/{group}/{reading}.log",
    benchmark:
        "results/benchmarks/rules/compute_reading/{group}/{reading}.tsv"
    threads: 1
    params:
        names=NAMES,
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
        grid=config["grid"],
        reading=run_reading,
    script:
        "../scripts/compute_reading.py"


rule check_claims:
    """Every claim measured from the results and given a verdict: checks.json and the report."""
    input:
        code=code_of("check_claims.py"),
        stores=all_of("sweep_root", name=NAMES),
        returnmaps=all_of("returnmap", rm=RETURNMAPS),
        forces=PATHS["forces"],
        readings=RUN_READING_FILES,
        registry=registry,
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
        checks=checks_of_the_run,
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

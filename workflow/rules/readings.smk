# The readings study (`snakemake -j2 readings`; docs/methods.md §8): the claims recomputed
# under every reading of config `readings`, one at a time and then the factorial of the
# knobs that moved a claim. Tolerances come from checks.json, the walks' starting speeds
# from the study's per-speed metrics, and a looser compression bound reuses the study's cells.

READING_CHUNKS = [f"f{i}" for i in range(config.get("readings", {}).get("chunks", 0))]
#: what the curve claims (Q1, Q7-Q9) are recomputed from
READING_STUDY = curve_inputs(config)


rule readings_one_at_a_time:
    """Every claim under each reading one knob away from today's (and today's)."""
    input:
        code=code_of("readings_one_at_a_time.py"),
        checks=PATHS["checks"],
        registry=registry,
        stores=all_of("sweep_root", name=NAMES),
        per_speed=all_of("per_speed", name=NAMES),
    output:
        READING_PATHS["oat"],
    log:
        "results/logs/readings/one-at-a-time.log",
    benchmark:
        "results/benchmarks/rules/readings_one_at_a_time/one-at-a-time.tsv"
    threads: 2  # runs alone: the factorial's shares wait for it
    params:
        section=readings_section_unsplit,
        names=NAMES,
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
        grid=config["grid"],
        study=READING_STUDY,
    script:
        "../scripts/readings_one_at_a_time.py"


rule readings_factorial:
    """One share of the factorial readings (the knobs that moved a claim one at a time)."""
    input:
        code=code_of("readings_factorial.py"),
        checks=PATHS["checks"],
        registry=registry,
        stores=all_of("sweep_root", name=NAMES),
        per_speed=all_of("per_speed", name=NAMES),
        oat=READING_PATHS["oat"],
    output:
        READING_PATHS["factorial"],
    log:
        "results/logs/readings/{share}.log",
    benchmark:
        "results/benchmarks/rules/readings_factorial/{share}.tsv"
    wildcard_constraints:
        share="f[0-9]+",
    threads: 1
    params:
        section=readings_section,
        names=NAMES,
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
        grid=config["grid"],
        study=READING_STUDY,
    script:
        "../scripts/readings_factorial.py"


rule readings_matrix:
    """The claims x readings matrix, its summary and the report section."""
    input:
        code=code_of("readings_matrix.py"),
        registry=registry,
        oat=READING_PATHS["oat"],
        factorial=expand(READING_PATHS["factorial"], share=READING_CHUNKS),
    output:
        csv=report(READING_PATHS["matrix"], caption="../report/readings.rst", category="Readings"),
        summary=READING_PATHS["summary"],
        md=report(READING_PATHS["md"], caption="../report/readings.rst", category="Readings"),
    log:
        "results/logs/readings/matrix.log",
    params:
        section=readings_section,
    script:
        "../scripts/readings_matrix.py"


rule plot_readings:
    """Claims x readings coloured by verdict; each claim against the grid resolution."""
    input:
        code=code_of("plot_readings.py"),
        matrix=READING_PATHS["matrix"],
        summary=READING_PATHS["summary"],
    output:
        readings=report(
            PATHS["figure"].format(fig="readings"),
            caption="../report/readings.rst",
            category="Readings",
        ),
        resolution=report(
            PATHS["figure"].format(fig="resolution"),
            caption="../report/readings.rst",
            category="Readings",
        ),
    log:
        "results/logs/plot_readings.log",
    params:
        beta0s=BETA0S,
    script:
        "../scripts/plot_readings.py"


rule readings:
    """The readings study: matrix, summary, report section and figures."""
    input:
        readings_targets,

# The spring search (`snakemake -j2 optimize`; docs/methods.md §9): in rounds of
# optimize.round_size trials, optimize.workers Snakemake jobs a round, each round's jobs
# after the round before, run trials against one Optuna storage; the tables, the findings
# and the figure are made from the storage once every trial is complete.


rule optimize_study:
    """The search's Optuna study in its storage, made once before its workers start (a rerun loads it)."""
    input:
        code=code_of("optimize_study.py"),
    output:
        PATHS["optimize_study"],
    log:
        "results/logs/optimize_study.log",
    params:
        study=optimize_study_of,
    script:
        "../scripts/optimize_study.py"


rule optimize_worker:
    """One worker of one round of the spring search: the trials of its slots that have none complete, each drawn from the trials of the rounds before and its own (a rerun continues)."""
    input:
        code=code_of("optimize_worker.py"),
        study=PATHS["optimize_study"],
        before=optimize_round_before,
    output:
        PATHS["optimize_worker"],
    log:
        "results/logs/optimize_worker/{round}-{worker}.log",
    wildcard_constraints:
        round=r"\d+",
        worker=r"\d+",
    # both cores for one worker's maps (the default, optimize.workers 1); more workers
    # run side by side only where there are cores for each
    threads: 2
    params:
        # the search as the job runs it, with its own slots: another space or storage, or
        # slots added to its round, reruns it
        search=optimize_job,
    script:
        "../scripts/optimize_worker.py"


rule optimize_tables:
    """The search's trials, Pareto designs (as configurations) and the paper's legs by the same objectives; and its report section."""
    input:
        code=code_of("optimize_tables.py"),
        workers=optimize_workers,
    output:
        trials=PATHS["optimize_trials"],
        pareto=report(PATHS["optimize_pareto"], caption="../report/optimize.rst", category="Design"),
        references=PATHS["optimize_references"],
        md=report(PATHS["optimize_md"], caption="../report/optimize.rst", category="Design"),
    log:
        "results/logs/optimize_tables.log",
    threads: 2
    params:
        search=optimize_search,
    script:
        "../scripts/optimize_tables.py"


rule plot_optimize:
    """The search's figure: the front with the paper's legs, the Pareto designs' springs beside Table 1's J, the progress."""
    input:
        code=code_of("plot_optimize.py"),
        trials=PATHS["optimize_trials"],
        pareto=PATHS["optimize_pareto"],
        references=PATHS["optimize_references"],
    output:
        report(
            PATHS["figure"].format(fig="optimize"),
            caption="../report/optimize.rst",
            category="Design",
        ),
    log:
        "results/logs/plot_optimize.log",
    params:
        search=optimize_search,
    script:
        "../scripts/plot_optimize.py"


rule optimize:
    """The spring search: its tables, figure and report section."""
    input:
        optimize_targets,

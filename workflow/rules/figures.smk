# Stage 4: the figures, as PDFs, from stored results only.


rule plot_fig4:
    input:
        code=code_of("plot_figure.py"),
        forces=PATHS["forces"],
    output:
        expand(PATHS["figure"], fig="fig4"),
    log:
        "results/logs/plot_fig4.log",
    script:
        "../scripts/plot_figure.py"


rule plot_fig5:
    input:
        code=code_of("plot_figure.py"),
        per_speed=all_of("per_speed", name=NAMES),
        per_k=all_of("per_k", name=NAMES),
    output:
        expand(PATHS["figure"], fig="fig5"),
    params:
        names=NAMES,
    log:
        "results/logs/plot_fig5.log",
    script:
        "../scripts/plot_figure.py"


rule plot_fig6:
    input:
        code=code_of("plot_figure.py"),
        stores=all_of("sweep", name=NAMES),
    output:
        expand(PATHS["figure"], fig="fig6"),
    params:
        names=NAMES,
        sweep=SWEEP_PARAMS,
        speeds=SPEEDS,
    log:
        "results/logs/plot_fig6.log",
    script:
        "../scripts/plot_figure.py"


rule plot_fig7:
    input:
        code=code_of("plot_figure.py"),
        a=expand(PATHS["returnmap"], rm="fig7a"),
        b=expand(PATHS["returnmap"], rm="fig7b"),
        extra=all_of("returnmap", rm=[r for r in RETURNMAPS if r.startswith("fig7b-")]),
    output:
        expand(PATHS["figure"], fig="fig7"),
    log:
        "results/logs/plot_fig7.log",
    script:
        "../scripts/plot_figure.py"


rule plot_fig8:
    input:
        code=code_of("plot_figure.py"),
        rm=expand(PATHS["returnmap"], rm="fig8"),
    output:
        expand(PATHS["figure"], fig="fig8"),
    log:
        "results/logs/plot_fig8.log",
    script:
        "../scripts/plot_figure.py"

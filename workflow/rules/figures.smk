# Stage 4: the figures, as PDFs, from stored results only.


rule plot_fig4:
    """Fig. 4: normalised force-compression curves."""
    input:
        code=code_of("plot_fig4.py"),
        forces=PATHS["forces"],
    output:
        report(
            PATHS["figure"].format(fig="fig4"),
            caption="../report/fig4.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_fig4.log",
    params:
        beta0s=BETA0S,
        fig4_beta0=config["figures"]["fig4_beta0"],
        extra=study.fig4_extra_legs(config),
    script:
        "../scripts/plot_fig4.py"


rule plot_fig5:
    """Fig. 5: speed range, alpha1/alpha2 and stable cells against stiffness and speed."""
    input:
        code=code_of("plot_fig5.py"),
        per_speed=all_of("per_speed", name=NAMES),
        per_k=all_of("per_k", name=NAMES),
    output:
        report(
            PATHS["figure"].format(fig="fig5"),
            caption="../report/fig5.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_fig5.log",
    params:
        names=NAMES,
        beta0s=BETA0S,
        configurations=config["configurations"],
        max_steps=config["max_steps"],
        grid_shape=[config["grid"]["n_k"], config["grid"]["n_alpha"]],
    script:
        "../scripts/plot_fig5.py"


rule plot_fig6:
    """Fig. 6: steps-to-fall maps, a row per configuration, a column per figures.fig6_speeds."""
    input:
        code=code_of("plot_fig6.py"),
        stores=all_of("sweep_root", name=NAMES),
    output:
        report(
            PATHS["figure"].format(fig="fig6"),
            caption="../report/fig6.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_fig6.log",
    params:
        names=NAMES,
        beta0s=BETA0S,
        configurations=config["configurations"],
        fig6_speeds=config["figures"]["fig6_speeds"],
        sweep=STUDY_SWEEPS,
        speeds=SPEEDS,
    script:
        "../scripts/plot_fig6.py"


rule plot_fig7:
    """Fig. 7: return maps by beta0 and by speed, with fixed points; the registry's
    explorations of either beside them."""
    input:
        code=code_of("plot_fig7.py"),
        a=expand(PATHS["returnmap"], rm="fig7a"),
        b=expand(PATHS["returnmap"], rm="fig7b"),
        extra_a=explorations("fig7a"),
        extra_b=explorations("fig7b"),
    output:
        report(
            PATHS["figure"].format(fig="fig7"),
            caption="../report/fig7.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_fig7.log",
    params:
        beta0s=BETA0S,
    script:
        "../scripts/plot_fig7.py"


rule plot_fig8:
    """Fig. 8: return maps by angle of attack; the registry's explorations of it beside."""
    input:
        code=code_of("plot_fig8.py"),
        rm=expand(PATHS["returnmap"], rm="fig8"),
        extra=explorations("fig8"),
    output:
        report(
            PATHS["figure"].format(fig="fig8"),
            caption="../report/fig8.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_fig8.log",
    params:
        beta0s=BETA0S,
    script:
        "../scripts/plot_fig8.py"


rule plot_returnmap:
    """A return map neither Fig. 7 nor Fig. 8 draws, in a figure of its own."""
    input:
        code=code_of("plot_returnmap.py"),
        rm=PATHS["returnmap"],
    output:
        report(
            PATHS["returnmap_figure"],
            caption="../report/returnmap.rst",
            category="Figures",
        ),
    log:
        "results/logs/plot_returnmap/{rm}.log",
    params:
        beta0s=BETA0S,
    script:
        "../scripts/plot_returnmap.py"

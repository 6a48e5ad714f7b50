# The design map (`snakemake -j2 design`): each knee spring of config `design` over knee
# angles the paper did not sample. Its sweeps are ordinary configurations of the sweep and
# metrics rules (named design-<spring>-<beta0>; a point equal to a configuration of the
# study reuses that one).


rule design_table:
    """Design map table: per knee spring and beta0 the stable speeds, the speed range at one k~, and stable cells, alpha1/alpha2 and minimum k~ at one speed; and its report section."""
    input:
        code=code_of("design_table.py"),
        per_speed=[PATHS["per_speed"].format(name=p["name"]) for p in DESIGN],
        per_k=[PATHS["per_k"].format(name=p["name"]) for p in DESIGN],
    output:
        csv=report(PATHS["design_csv"], caption="../report/design.rst", category="Design"),
        md=report(PATHS["design_md"], caption="../report/design.rst", category="Design"),
    log:
        "results/logs/design_table.log",
    params:
        points=[{k: p[k] for k in ("leg", "beta0", "name")} for p in DESIGN],
        k_tilde=config.get("design", {}).get("k_tilde"),
        v0=config.get("design", {}).get("v0"),
        paper_beta0s=PAPER_BETA0S,
    script:
        "../scripts/design_table.py"


rule plot_design:
    """Design map figure: the table's quantities against beta0, one curve per knee spring."""
    input:
        code=code_of("plot_design.py"),
        table=PATHS["design_csv"],
    output:
        report(
            PATHS["figure"].format(fig="design"),
            caption="../report/design.rst",
            category="Design",
        ),
    log:
        "results/logs/plot_design.log",
    params:
        beta0s=BETA0S,
        paper_beta0s=PAPER_BETA0S,
    script:
        "../scripts/plot_design.py"


rule design:
    """The design map: its table, figure and report section."""
    input:
        design_targets,

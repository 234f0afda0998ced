rule paper:
    """Reproduce the paper's figures, the checks table and the computed Figure 20 envelope."""
    input:
        envelope=FIG20,
    output:
        checks="results/paper/checks.csv",
        checks_html=report(
            "results/paper/checks.html",
            caption="../report/paper_checks.rst",
            category="Paper reproduction",
        ),
        figures=report(
            directory("results/paper/figures"),
            patterns=["{name}.png"],
            caption="../report/paper.rst",
            category="Paper reproduction",
        ),
    log:
        "logs/paper.log",
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
        quick="--quick" if config.get("paper_quick", False) else "",
    shell:
        "boomrisk paper --out-dir results/paper {params.quick} > {log:q} 2>&1"

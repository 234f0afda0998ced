rule campaign:
    """Campaigns on fixed panes: nested design, exact integral over strength, bounds, one-at-a-time table."""
    input:
        scenario=scenario_json,
    output:
        tables=expand(
            "results/{{scenario}}/tables/{table}.parquet", table=CAMPAIGN_TABLES
        ),
        summary="results/{scenario}/campaign.json",
        figure=report(
            "results/{scenario}/figures/campaign.png",
            caption="../report/campaign.rst",
            category="{scenario}",
            labels={"scenario": "{scenario}", "figure": "campaign"},
        ),
        assumptions=report(
            "results/{scenario}/figures/assumptions.png",
            caption="../report/assumptions.rst",
            category="{scenario}",
            labels={"scenario": "{scenario}", "figure": "assumptions"},
        ),
    log:
        "logs/{scenario}/campaign.log",
    benchmark:
        "results/{scenario}/benchmarks/campaign.tsv"
    # the longest jobs of a run: started first, so that the short ones fill the cores around them
    priority: 10
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
        tables=tables_folder,
    shell:
        "boomrisk campaign {input.scenario:q} --tables {params.tables:q} --summary {output.summary:q} "
        "--figure {output.figure:q} --assumptions {output.assumptions:q} > {log:q} 2>&1"


rule plot_breakage:
    """The fragility curves and the shares of P_b of a study with breakage."""
    input:
        scenario=scenario_json,
        tables=expand(
            "results/{{scenario}}/tables/{table}.parquet", table=BREAKAGE_TABLES
        ),
        summary="results/{scenario}/summary.json",
    output:
        **{
            fig: report(
                f"results/{{scenario}}/figures/{fig}.png",
                caption=f"../report/{fig}.rst",
                category="{scenario}",
                labels={"scenario": "{scenario}", "figure": fig},
            )
            for fig in BREAKAGE_FIGURES
        },
    log:
        "logs/{scenario}/plot_breakage.log",
    benchmark:
        "results/{scenario}/benchmarks/plot_breakage.tsv"
    wildcard_constraints:
        scenario=GLASS_SCENARIOS,
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        tables=input_tables_folder,
        figures=figures_folder,
    shell:
        "boomrisk plot {input.scenario:q} --breakage --tables {params.tables:q} "
        "--figures {params.figures:q} > {log:q} 2>&1"

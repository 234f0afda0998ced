rule plot:
    """The figures of one study."""
    input:
        scenario=scenario_json,
        tables=expand("results/{{scenario}}/tables/{table}.parquet", table=STUDY_TABLES),
        summary="results/{scenario}/summary.json",
    output:
        **{
            fig: (
                f"results/{{scenario}}/figures/{fig}.png"
                if fig in NOT_IN_REPORT
                else report(
                    f"results/{{scenario}}/figures/{fig}.png",
                    caption=f"../report/{fig}.rst",
                    category="{scenario}",
                    labels={"scenario": "{scenario}", "figure": fig},
                )
            )
            for fig in STUDY_FIGURES
        },
        precision="results/{scenario}/precision.csv",
        precision_html=report(
            "results/{scenario}/precision.html",
            caption="../report/precision.rst",
            category="{scenario}",
            labels={"scenario": "{scenario}", "figure": "precision"},
        ),
    log:
        "logs/{scenario}/plot.log",
    benchmark:
        "results/{scenario}/benchmarks/plot.tsv"
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        tables=input_tables_folder,
        figures=figures_folder,
    shell:
        "boomrisk plot {input.scenario:q} --tables {params.tables:q} "
        "--figures {params.figures:q} --precision {output.precision:q} > {log:q} 2>&1"


rule plot_flight:
    """The carpet figure of a study that starts from a flight (its nominal flight, track to cutoff)."""
    input:
        scenario=scenario_json,
        summary="results/{scenario}/summary.json",
    output:
        report(
            "results/{scenario}/figures/carpet.png",
            caption="../report/carpet.rst",
            category="{scenario}",
            labels={"scenario": "{scenario}", "figure": "carpet"},
        ),
    log:
        "logs/{scenario}/plot_flight.log",
    wildcard_constraints:
        scenario=FLIGHT_SCENARIOS,
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        figures=figures_folder,
    shell:
        "boomrisk plot {input.scenario:q} --flight "
        "--figures {params.figures:q} > {log:q} 2>&1"

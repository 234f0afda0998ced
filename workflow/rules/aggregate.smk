rule aggregate:
    """Exceedance probabilities with intervals, curves, quantiles, drivers, convergence, summary."""
    input:
        scenario=scenario_json,
        shards=shard_files,
        merge=merged_summaries,
    output:
        tables=expand("results/{{scenario}}/tables/{table}.parquet", table=STUDY_TABLES),
        summary="results/{scenario}/summary.json",
    log:
        "logs/{scenario}/aggregate.log",
    benchmark:
        "results/{scenario}/benchmarks/aggregate.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
        tables=tables_folder,
    shell:
        "boomrisk aggregate {input.scenario:q} {input.shards:q} --tables {params.tables:q} "
        "--summary {output.summary:q} --merge {input.merge:q} --remove-stale > {log:q} 2>&1"


rule compare:
    """One table and figure comparing the headline probabilities of every configured scenario."""
    input:
        expand("results/{scenario}/summary.json", scenario=list(SCENARIOS)),
    output:
        table="results/comparison/comparison.csv",
        figure=report(
            "results/comparison/comparison.png",
            caption="../report/comparison.rst",
            category="Scenario comparison",
        ),
        field=report(
            "results/comparison/field_comparison.csv",
            caption="../report/field_comparison.rst",
            category="Field comparison",
        ),
    log:
        "logs/comparison.log",
    shell:
        "boomrisk compare {input:q} --table {output.table:q} --figure {output.figure:q} "
        "--field {output.field:q} > {log:q} 2>&1"

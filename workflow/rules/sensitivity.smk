rule sensitivity_shard:
    """Solve one shard of the Saltelli design (the study's own solver code, rows A, B, AB_i)."""
    input:
        scenario=scenario_json,
    output:
        "results/{scenario}/sensitivity/shard-{shard}.parquet",
    log:
        "logs/{scenario}/sensitivity/shard-{shard}.log",
    benchmark:
        "results/{scenario}/benchmarks/sensitivity-{shard}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
    shell:
        "NUMBA_NUM_THREADS={threads} boomrisk sensitivity-shard {input.scenario:q} "
        "--shard {wildcards.shard} -o {output:q} > {log:q} 2>&1"


rule sensitivity:
    """First-order and total Sobol indices with bootstrap intervals, their figure and summary entries."""
    input:
        scenario=scenario_json,
        shards=sensitivity_shard_files,
    output:
        table="results/{scenario}/tables/sensitivity.parquet",
        summary="results/{scenario}/sensitivity.json",
        figure=report(
            "results/{scenario}/figures/sensitivity.png",
            caption="../report/sensitivity.rst",
            category="{scenario}",
            labels={"scenario": "{scenario}", "figure": "sensitivity"},
        ),
    log:
        "logs/{scenario}/sensitivity.log",
    benchmark:
        "results/{scenario}/benchmarks/sensitivity.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
    shell:
        "boomrisk sensitivity {input.scenario:q} {input.shards:q} --table {output.table:q} "
        "--summary {output.summary:q} --figure {output.figure:q} > {log:q} 2>&1"

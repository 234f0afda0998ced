rule sample:
    """Sample the design rows of one shard (random, LHS or scrambled Sobol; seeded by sample id)."""
    input:
        scenario=scenario_file,
    output:
        "results/{scenario}/design/shard-{shard}.parquet",
    log:
        "logs/{scenario}/sample/shard-{shard}.log",
    benchmark:
        "results/{scenario}/benchmarks/sample-{shard}.tsv"
    params:
        version=VERSION,
        scenario_hash=scenario_hash,
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        "boomrisk sample {input.scenario:q} --shard {wildcards.shard} -o {output:q} > {log:q} 2>&1"

rule solve:
    """Exact DMF of every design row (spectrum mode: at every grid nu), with the envelope test."""
    input:
        scenario=scenario_file,
        design="results/{scenario}/design/shard-{shard}.parquet",
        envelope=scenario_envelope,
    output:
        "results/{scenario}/samples/shard-{shard}.parquet",
    log:
        "logs/{scenario}/solve/shard-{shard}.log",
    benchmark:
        "results/{scenario}/benchmarks/solve-{shard}.tsv"
    params:
        version=VERSION,
        scenario_hash=scenario_hash,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    shell:
        "NUMBA_NUM_THREADS={threads} boomrisk solve {input.scenario:q} {input.design:q} -o {output:q} > {log:q} 2>&1"

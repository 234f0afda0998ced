rule simulate:
    """Sample and solve one shard: every input, nu, the exact DMFs and the envelope test per sample."""
    input:
        scenario=scenario_json,
    output:
        "results/{scenario}/samples/shard-{shard}.parquet",
    log:
        "logs/{scenario}/simulate/shard-{shard}.log",
    benchmark:
        "results/{scenario}/benchmarks/simulate-{shard}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        version=VERSION,
    shell:
        "NUMBA_NUM_THREADS={threads} boomrisk simulate {input.scenario:q} --shard {wildcards.shard} "
        "-o {output:q} > {log:q} 2>&1"

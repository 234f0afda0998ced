# SLURM cluster: snakemake --workflow-profile profiles/slurm
# Needs snakemake-executor-plugin-slurm (installed by `make install`). Each rule is a job;
# scale a study by its `shards` (auto: 2.5M rows a shard; or e.g. 1000 shards of 100,000 samples for 1e8).
# Edit the partition/account for your site.
executor: slurm
jobs: 200                  # jobs in the queue at once
max-jobs-per-second: 10
rerun-incomplete: true
latency-wait: 60           # shared file systems can show outputs late
retries: 1
default-resources:
  slurm_partition: "normal"   # <- your partition
  # slurm_account: "myproject" # <- your account, if the site needs one
  mem_mb: 1000
  runtime: 30                 # minutes
  cpus_per_task: 1
set-threads:
  simulate: 2
set-resources:
  simulate:                   # samples and solves one shard (shards: auto caps it at 2.5M rows)
    mem_mb: 1500              # LHS keeps one permutation of all samples per dimension
    runtime: 60
    cpus_per_task: 2
  aggregate:
    mem_mb: 16000             # reads whole columns: about 8 bytes x samples x 4 at its peak
    runtime: 120
  plot:                       # reads only the tables
    mem_mb: 1000
    runtime: 20

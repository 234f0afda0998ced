# Local execution (auto-loaded: the workflow profile next to the root Snakefile).
# Runtime settings live here, not in config/ (Snakemake best practice).
cores: 2                  # this machine; raise it on a bigger one (results do not depend on it)
rerun-incomplete: true    # an interrupted run resumes; finished shards are not recomputed
printshellcmds: false
show-failed-logs: true
default-resources:
  mem_mb: 1000
  runtime: 30

# boomrisk workflow: scenario files -> sampled designs -> exact DMF per shard -> exceedance
# probabilities, curves and drivers -> figures and report. The science lives in the
# boomrisk package; these rules only call its command line.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/sample.smk"
include: "workflow/rules/solve.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/paper.smk"


rule all:
    """Every configured scenario's tables, summary and figures, the comparison, the paper."""
    default_target: True
    input:
        final_targets(),

# The workflow lives in workflow/Snakefile (the Snakemake workflow catalog's layout); run either
# file. An included file's default target does not carry over, so it is named again here.
include: "workflow/Snakefile"


rule default:
    """Everything rule all of workflow/Snakefile builds."""
    default_target: True
    input:
        rules.all.input,

# A tiny configuration that runs the whole workflow in a few seconds (the Snakemake catalog's .test/):
#   .venv/bin/snakemake --directory .test --cores 2
# CI runs it (tests/test_workflow.py::test_dot_test_config_runs_the_whole_workflow).
scenarios:
  - config/scenarios/tiny.yaml
  - config/scenarios/tiny-spectrum.yaml
  - config/scenarios/tiny-breakage.yaml
  - config/scenarios/tiny-flight.yaml
paper: true
paper_quick: true

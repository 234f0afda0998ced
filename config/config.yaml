# Scenarios that `make run` runs (paths relative to the repository root).
# Run any other scenario file with: make run SCENARIO=path/to/file.yaml
scenarios:
  - config/scenarios/sst-residential.yaml      # the default study (issue example, as written)
  - config/scenarios/fighter-short-boom.yaml
  - config/scenarios/peaked-booms.yaml
  - config/scenarios/repeated-booms.yaml
  - config/scenarios/treated-windows.yaml
  - config/scenarios/spectrum-study.yaml
paper: true          # also reproduce the paper (results/paper/)

# Scenarios that `make run` runs (paths relative to the repository root).
# Run any other scenario file with: make run SCENARIO=path/to/file.yaml
scenarios:
  - config/scenarios/sst-residential.yaml      # the default study (issue example, as written)
  - config/scenarios/fighter-short-boom.yaml
  - config/scenarios/peaked-booms.yaml
  - config/scenarios/repeated-booms.yaml
  - config/scenarios/treated-windows.yaml
  - config/scenarios/spectrum-study.yaml
  - config/scenarios/residential-breakage.yaml  # breakage: P_b per boom, fragility, campaign
  - config/scenarios/okc-1964.yaml             # field comparison: Oklahoma City 1964
  - config/scenarios/uk-1967.yaml              # field comparison: UK 1967
  - config/scenarios/fighter-overflight-breakage.yaml  # a flight: Carlson boom over the carpet, breakage
paper: true          # also reproduce the paper (results/paper/)

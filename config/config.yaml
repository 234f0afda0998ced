# Scenarios that `make run` runs (paths relative to the repository root): one study of each kind, with the paper
# reproduction. `make run-all` runs every shipped scenario (config/all.yaml: these and the boom-signature
# variants); `make run SCENARIO=path/to/file.yaml` runs one scenario.
# The first is the default study: the report's start-here table shows it first, marked.
scenarios:
  - config/scenarios/residential-breakage.yaml  # the default study: P_b per boom, fragility, a campaign, sensitivity
  - config/scenarios/sst-residential.yaml      # the envelope study: P(DMF > Figure 20 envelope)
  - config/scenarios/okc-1964.yaml             # field comparison: Oklahoma City 1964
  - config/scenarios/uk-1967.yaml              # field comparison: UK 1967
  - config/scenarios/fighter-overflight-breakage.yaml  # a flight: Carlson boom over the carpet, breakage
paper: true          # also reproduce the paper (results/paper/)
# calibration: config/field/records.yaml  # the calibrate rule (results/calibration/): off until its samplers meet
#   their limits on the shipped records in make run's time (`make calibrate` runs it alone; docs, Calibration)

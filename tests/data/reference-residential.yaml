# The reference breakage study of tests/test_reference_results.py: the default breakage study
# (config/scenarios/residential-breakage.yaml) reduced to 8,192 samples, with a second phase, a one-at-a-time
# table and a small sensitivity design, so that every breakage table is made. Its results are recorded in
# tests/data/reference_results.json; a change of this file changes them.
name: reference-residential
description: The default breakage study reduced (reference results of the test suite)
samples: 8192
seed: 20261214
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
  overpressure_psf: {dist: lognorm, s: 0.3, scale: 1.5}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
glass:
  panes:
    - {name: small-3mm, share: 0.5, width_m: 0.9, height_m: 0.6, thickness_mm: 3, type: annealed}
    - {name: medium-4mm, share: 0.35, width_m: 1.2, height_m: 0.9, thickness_mm: 4, type: annealed}
    - {name: picture-6mm, share: 0.15, width_m: 2.4, height_m: 1.5, thickness_mm: 6, type: annealed}
  load_duration: positive_phase
  weakened: {share: 0.01, strength_factor: 0.3}
campaigns:
  - name: town-year
    one_at_a_time: true
    regions:
      - {name: town, panes: 100000, phases: [{booms: 700}, {booms: 30, overpressure_scale: 1.5}]}
analysis:
  campaign_design: {panes: 128, booms: 64, bootstrap: 50}
  target_relative_error: 0.1
  sensitivity: {n: 256, bootstrap: 50}
envelope: ../config/envelopes/crocker_hudson_1969_fig20.csv

# Breakage at 4,096 samples with a small campaign (workflow test): the default breakage study's inputs, one
# class on the default strength (the GFPM) and one on the plate preset (a user model).
name: tiny-breakage
description: Breakage per boom, fragility and a campaign, 4,096 samples (workflow test)
samples: 4096
seed: 20261214
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
  overpressure_psf: {dist: lognorm, s: 0.3, scale: 1.5}
window:
  damping: {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
glass:
  panes:
    - {name: small-3mm, share: 0.6, width_m: 0.9, height_m: 0.6, thickness_mm: 3, type: annealed}
    - {name: picture-6mm, share: 0.4, width_m: 2.4, height_m: 1.5, thickness_mm: 6, type: annealed,
       strength: {model: plate}}
  weakened: {share: 0.01, strength_factor: 0.3}
campaigns:
  - name: week
    one_at_a_time: true
    regions:
      - {name: town, panes: 1000, phases: [{booms: 10}, {booms: 4, overpressure_scale: 1.5}]}
analysis:
  campaign_design: {panes: 64, booms: 32, bootstrap: 50}
  target_relative_error: 0.2
  sensitivity: {n: 128, bootstrap: 50}
envelope: ../config/envelopes/crocker_hudson_1969_fig20.csv

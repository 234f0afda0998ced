# A study that starts from a flight: a fighter-class aircraft in level flight at M 1.4 over a residential
# area, Carlson's simplified prediction (NASA TP-1122) giving each sample's nominal ground boom, and the
# default breakage study's panes. Labels and sources as in docs/sources.md (Boom prediction; Defaults and
# their labels):
#   aircraft: ILLUSTRATIVE inputs of a large-fighter-class aircraft (the second worked example of
#     docs/sources.md, Boom prediction: length 17.1 m, 15 t), not a particular aircraft's data; M 1.4 at
#     9,754 m (32,000 ft) over ground at sea level
#   reflection factor 1.9 [uncertain: common practice, not verified; 2.0 for rigid ground]
#   lateral offset: uniform over the chart-valid carpet (M_e >= 1.2) on both sides [assumed: houses
#     spread evenly across the carpet]
#   overpressure scatter about nominal: log-normal, median 1, sigma_ln 0.25 [uncertain; the default]
#   duration scatter: log-normal, median 1, sigma_ln 0.05 [uncertain; the default]
#   s, r, u, delay, amp, damping, frequency: as in the envelope study (sst-residential.yaml)
#   panes: the default breakage study's residential mix [uncertain: shares, sizes]
name: fighter-overflight-breakage
description: Fighter-class flight at M 1.4 over a residential area, boom from Carlson's method (illustrative aircraft)
samples: 262144
seed: 20261215
design: sobol
flight:
  mach: 1.4
  altitude_m: 9754
  ground_elevation_m: 0
  aircraft: {length_m: 17.1, weight_kg: 15000, class: large-fighter}
  reflection_factor: 1.9
  lateral_offset_m: carpet
  beyond_chart: flag
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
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
analysis:
  target_relative_error: 0.1
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

# Default breakage study: the SST default (sst-residential.yaml, the same boom and window inputs and
# seed) plus an overpressure at the pane and a residential pane mix. Labels as in docs/sources.md (the
# sources of each value: Defaults and their labels): [stated], [derived], [uncertain] (an assumption).
#   overpressure: SST-type boom in normal operation 1-3 psf (C&H's examples 2-3 psf [stated]);
#     log-normal, median 1.5 psf, sigma_ln 0.3 [uncertain: skewed per Willshire 1992, no sourced sigma]
#   panes: a residential mix of three annealed classes [uncertain: shares, sizes]; thicknesses are
#     E1300 nominal ones [stated table]
#   frequency: window.frequency_hz as in the default (so every DMF column equals sst-residential's);
#     glass: then sets the strength only
#   load duration: the positive phase tau' [uncertain; conservative]
#   strength: the glass failure prediction model on a large-deflection plate (the default: ASTM E1300 /
#     Beason & Morgan 1984; m = 7, k = 2.86e-53 [stated]), with the first mode's stress factor
#   weakened share 1% at strength factor 0.3: panes damaged beyond the weathering E1300 already describes
#     [uncertain: an assumption; it carries most of P_b]
#   campaign: a year of two booms a day over a town of 100,000 panes [uncertain; illustrative]
#   design: 16 independent scrambled Sobol replicates of 16,384 points (the default), so that every
#     mean-type estimate carries a Student-t interval over the replicates
name: residential-breakage
description: SST-type overflight over a residential pane mix (assumed distributions; breakage on)
samples: 262144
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
    description: two booms a day for a year over a town of 100,000 panes (illustrative)
    one_at_a_time: true   # tables/one_at_a_time.parquet and figures/assumptions.png: what the count rests on
    regions:
      - {name: town, panes: 100000, phases: [{booms: 730}]}
analysis:
  target_relative_error: 0.1   # every probability says whether it reaches a 10% half-width
  sensitivity: {n: 8192}       # Sobol indices from 8192 x 12 solver runs
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

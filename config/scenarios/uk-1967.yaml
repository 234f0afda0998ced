# UK Lightning tests, 6-21 July 1967: the model's expected broken panes beside the stated claims
# (Hansard, 17 Dec 1968; docs/sources.md, Field records). Claims are not broken panes and the overpressures are
# in no reachable source.
#   exposure [stated]: 11 booms: 2 over Dorset (250,000 people), 5 over the Bristol Channel area (1.5 M),
#     4 over the London area (11 M); a Lightning in level flight at 30,000 ft "would not normally exceed 2 psf"
#   overpressure: log-normal, median 1.2 psf, sigma_ln 0.3 (its 97.5% point 2.2 psf) [uncertain]
#   panes: the residential mix of residential-breakage.yaml [uncertain]; 8 panes per person [uncertain]
#   durations: fighter/bomber booms, tau' log-normal median 0.06 s, sigma_ln 0.3 [uncertain; C&H fighter
#     total durations ~0.1 s stated]; window frequency and damping as the default [see sst-residential.yaml]
#   strength: the glass failure prediction model on a large-deflection plate (the default: ASTM E1300 /
#     Beason & Morgan 1984; m = 7, k = 2.86e-53 [stated]), with the first mode's stress factor
#   weakened share 1% at strength factor 0.3: panes damaged beyond the weathering E1300 already describes
#     [uncertain: an assumption; it carries most of P_b]
#   one-at-a-time table (tables/one_at_a_time.parquet): panes per person, overpressure spread, pre-stressed
#     share and factor, the GFPM's m, facade factor, dynamic-stress factor, load duration, each over a
#     stated range. Not tuned to the counts.
name: uk-1967
description: UK 1967 Lightning tests field comparison (stated exposure; assumed panes, spread, strength)
samples: 65536
seed: 20261214
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.3, scale: 0.06}
  overpressure_psf: {dist: lognorm, s: 0.3, scale: 1.2}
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
  - name: uk-1967
    one_at_a_time: true
    description: 11 booms over three regions (stated); 8 panes per person (assumed)
    regions:
      - {name: dorset, panes: 2000000, phases: [{booms: 2}]}          # 250,000 people [stated] x 8
      - {name: bristol-channel, panes: 12000000, phases: [{booms: 5}]} # 1.5 M [stated] x 8
      - {name: london, panes: 88000000, phases: [{booms: 4}]}          # 11 M [stated] x 8
    observed:
      counts: {claims: 788, glass claims: 338, paid glass claims: 246}
      source: "Hansard written answer, HC Deb 17 Dec 1968 vol 775 cc370-3W [stated]; docs/sources.md, Field records"
      caveat: claims are not broken panes; not every person was under every boom
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

# Oklahoma City sonic-boom tests, 3 Feb - 29 Jul 1964 (F-104, B-58): the model's expected broken panes
# beside the stated counts (Time, 1965; docs/sources.md, Field records). Claims are not broken panes, not
# every person was under every boom, and the overpressure distributions are in no reachable source: an
# order-of-magnitude comparison.
#   exposure [stated]: 1,253 booms, 8 a day; nominal 1.0-1.5 psf for 12 weeks, then 1.5-2.0 psf for 14 weeks;
#     750,000 inhabitants. Booms per phase in proportion to the weeks: 578 and 675 [derived]
#   overpressure in each phase: log-normal about the middle of its stated range (1.25, 1.75 psf),
#     sigma_ln 0.3 [uncertain]; the study's own (P_b per boom, fragility): median 1.5 psf [derived]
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
name: okc-1964
description: Oklahoma City 1964 field comparison (stated exposure; assumed panes, spread, strength)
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
  - name: okc-1964
    one_at_a_time: true
    description: 1,253 booms over Oklahoma City in two phases (stated); 6 million panes (assumed)
    regions:
      - name: oklahoma-city
        panes: 6000000          # 750,000 inhabitants [stated] x 8 panes per person [uncertain]
        phases:
          - {name: 1.0-1.5 psf, booms: 578, overpressure_psf: {dist: lognorm, s: 0.3, scale: 1.25}}
          - {name: 1.5-2.0 psf, booms: 675, overpressure_psf: {dist: lognorm, s: 0.3, scale: 1.75}}
    observed:
      counts: {damage complaints: 9594, formal claims: 4629, paid claims: 229}
      source: "final tally (Time magazine, 1965) [stated]; docs/sources.md, Field records"
      caveat: claims are not broken panes; paid claims were mostly for broken glass and cracked plaster
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

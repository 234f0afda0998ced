# Every boom carries reflection spikes (C&H section 6, Figure 1c): u up to C&H's upper value 0.2.
# The incidence of peaked booms is unknown (no source found: docs/sources.md, Not available); this scenario
# is the all-peaked bound. Other inputs as the envelope study (sst-residential.yaml).
name: peaked-booms
description: SST-type boom, every boom peaked by reflection spikes (u in [0.05, 0.2], h = 0.5)
samples: 131072
seed: 20261216
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15}
  h:     {value: 0.5}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

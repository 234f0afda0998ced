# Every boom is followed by a second one (C&H section 7: ground reflection, acceleration, a boom
# diffracted through a doorway onto the inside face). No incidence, delay or amplitude statistics
# were found (docs/sources.md, Not available): delay uniform over 0-4 tau, amplitude 0.2-1.0 [uncertain].
name: repeated-booms
description: SST-type boom, always followed by a second wave (delay 0-4 tau, amplitude 0.2-1)
samples: 131072
seed: 20261217
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.0, scale: 4.0}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

# C&H p.467: raising window damping to 0.05-0.10 (lamination, damping tape) "would seem very
# worthwhile" [stated]. Booms as in the envelope study (sst-residential.yaml); damping uniform over 0.05-0.10.
name: treated-windows
description: Default SST-type booms over windows with added damping (0.05-0.10)
samples: 131072
seed: 20261218
design: sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
window:
  damping:      {dist: uniform, loc: 0.05, scale: 0.05}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

# Spectrum mode: each sampled boom and window damping over a whole grid of nu, giving a
# distribution of DMF curves to set against Figure 20 (its axis runs to f tau = 2.5; here 3).
# Boom and damping distributions as the envelope study (sst-residential.yaml).
name: spectrum-study
description: Distribution of DMF curves over nu in [0.02, 3] for default SST-type booms and windows
samples: 4096
seed: 20261219
design: sobol
nu_grid: {start: 0.02, stop: 3.0, num: 150}
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
window:
  damping: {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

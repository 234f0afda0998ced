# The envelope study (sst-residential.yaml) at 10 million samples (random design), for the size test in the README:
#   make run SCENARIO=config/scenarios/large-10M.yaml
name: large-10M
description: Default SST-type study with 10 million samples (random design)
samples: 10000000
seed: 20261220
design: random
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

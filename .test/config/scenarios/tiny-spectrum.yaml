# Spectrum mode at 64 booms x 20 frequencies (workflow test).
name: tiny-spectrum
description: Spectrum mode, 64 booms over 20 nu values (workflow test)
samples: 64
seed: 7
design: lhs
analysis: {replicates: 4}   # 16 points per replicate
nu_grid: {start: 0.05, stop: 3.0, num: 20}
boom:
  s:     {dist: uniform, loc: 1.6, scale: 0.6}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
window:
  damping: {dist: uniform, loc: 0.01, scale: 0.04}
envelope: ../config/envelopes/crocker_hudson_1969_fig20.csv

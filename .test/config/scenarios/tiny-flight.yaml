name: tiny-flight
description: A fighter-class flight, offsets reaching past the carpet's cutoff, breakage (workflow test)
samples: 1024
seed: 5
design: sobol
flight:
  mach: 1.4
  altitude_m: {dist: uniform, loc: 9000, scale: 1500}
  aircraft: {length_m: 17.1, weight_kg: 15000, class: large-fighter}
  lateral_offset_m: {dist: uniform, loc: -12000, scale: 24000}
boom:
  s: {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r: {dist: uniform, loc: 0.0, scale: 0.1}
window:
  damping: {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
glass:
  panes:
    - {name: medium-4mm, share: 1.0, width_m: 1.2, height_m: 0.9, thickness_mm: 4, type: annealed,
       strength: {model: weibull, load_resistance_pa: 2000}}
envelope: ../config/envelopes/crocker_hudson_1969_fig20.csv

# Fighter-type boom: total duration about 0.1 s (C&H p.454, small aircraft; USAF ~100 ms for
# fighters, at second hand), so tau' ~ 0.05 s [stated, typical]; its spread is assumed.
# Windows as in the envelope study (sst-residential.yaml). Sources: docs/sources.md, Defaults and their labels.
name: fighter-short-boom
description: Fighter-type short boom (tau' ~ 0.05 s) over annealed residential windows
samples: 131072
seed: 20261215
design: lhs
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}     # C&H: usually 1.6 < s < 2.2, most <= 2.0 [stated]
  r:     {dist: uniform, loc: 0.0, scale: 0.1}               # [uncertain, assumed]
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}   # incidence [uncertain]
  h:     {value: 0.5}                                          # C&H eq 23 [stated]
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}   # [uncertain]
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}               # [uncertain]
  positive_duration_s: {dist: lognorm, s: 0.15, scale: 0.05}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}   # C&H representative 0.02 [stated]; spread [uncertain]
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}     # plate estimates 9-30 Hz [derived]
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

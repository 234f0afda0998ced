# Default study (the example of issue #4, as written). Sources of each default:
#   s: C&H p.458 "usually 1.6 < s < 2.2, most s <= 2.0" [stated] -> triangular, mode 2.0
#   r: small against tau; uniform(0, 0.1) [uncertain, assumed] (C&H treat 0.5 as an extreme)
#   u: C&H upper value 0.2 [stated]; incidence 30% [uncertain]
#   delay/amp: C&H section 7 mechanisms; incidence 5%, ranges [uncertain]
#   positive_duration_s: SST, C&H total durations 0.1-0.3 s [stated]; median 0.15 s, spread [uncertain]
#   damping: C&H representative 0.02 [stated]; log-normal spread [uncertain]
#   frequency_hz: plate estimates 9-30 Hz [derived], window band 15-30 Hz (Lovholt 2017) [stated]
# (sources: docs/sources.md, "Defaults and their labels")
name: sst-residential
description: SST-type overflight over annealed residential windows (assumed distributions)
samples: 262144
seed: 20261214
design: sobol            # random | lhs | sobol
boom:
  s:     {dist: triang, c: 0.6667, loc: 1.6, scale: 0.6}
  r:     {dist: uniform, loc: 0.0, scale: 0.1}
  u:     {dist: uniform, loc: 0.05, scale: 0.15, probability: 0.3}
  h:     {value: 0.5}
  delay: {dist: uniform, loc: 0.2, scale: 3.8, probability: 0.05}   # in units of tau
  amp:   {dist: uniform, loc: 0.2, scale: 0.8}
  positive_duration_s: {dist: lognorm, s: 0.1, scale: 0.15}
window:
  damping:      {dist: lognorm, s: 0.5, scale: 0.02, bounds: [0.005, 0.10]}
  frequency_hz: {dist: lognorm, s: 0.4, scale: 15.0, bounds: [4.0, 60.0]}
envelope: config/envelopes/crocker_hudson_1969_fig20.csv

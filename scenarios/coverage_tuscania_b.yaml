# The whole of tuscania_b, corridor after corridor: 15 corridors of 25 m,
# serpentine, with headland turns between them (docs/coverage.md). The
# oracle by default; --set perception.segmenter=nn for the network. The
# robust row follower: the paper's collides in corridor 13 of this field's
# narrow rows (a cluster jump at a gap), a row failure, not a turn's.
name: coverage_tuscania_b
description: "Every corridor of tuscania_b, serpentine"
world:
  file: worlds/tuscania_b.yaml
  seed: 1
start:
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0.0}
  heading_deg: {kind: fixed, value: 0.0}
runs:
  count: 1
  seed: 1
  type: coverage
monitors:
  time_limit_s: 2400
perception:
  segmenter: oracle
controller:
  mode: robust
coverage:
  pattern: serpentine

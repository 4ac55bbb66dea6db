# A short whole-field check for CI: three corridors of a small field,
# serpentine, with the oracle segmenter: two headland turns, two hand-overs.
# Regressed against results/baseline/coverage_smoke/ by the tests.
name: coverage_smoke
description: "Three 6 m corridors, serpentine, oracle"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.count=4, rows.length_m=6, rows.headland_m=5]
start:
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0.03}
  heading_deg: {kind: fixed, value: 1}
runs:
  count: 1
  seed: 1
  type: coverage
monitors:
  time_limit_s: 200
perception:
  segmenter: oracle
coverage:
  pattern: serpentine
  count: 3

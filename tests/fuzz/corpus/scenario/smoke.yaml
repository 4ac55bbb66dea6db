# A short closed-loop check for CI: one run with the oracle segmenter along a
# 6 m corridor of the small smoke world. Regressed against
# results/baseline/smoke/ by the tests.
name: smoke
description: "One short oracle run for CI"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.length_m=6]
corridors: [0]
start:
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0.03}
  heading_deg: {kind: fixed, value: 1}
runs:
  count: 1
  seed: 1
  type: smoke
monitors:
  time_limit_s: 30
perception:
  segmenter: oracle

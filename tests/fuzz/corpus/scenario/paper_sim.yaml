# The paper's simulation tests (Table 1, tests 1-3): three runs along a row
# of 8-10 m in a simulated field of mature lavender. Each run starts near the
# row's beginning with a small, seeded offset and heading error.
name: paper_sim
description: "Three runs along a 9 m corridor of mature lavender, like the paper's simulation"
world:
  file: worlds/paper_sim.yaml
  seed: 1
corridors: [1]          # the middle corridor of four rows
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.05, max: 0.05}
  heading_deg: {kind: uniform, min: -3, max: 3}
runs:
  count: 3
  seed: 1
  type: simulation
monitors:
  time_limit_s: 60
perception:
  segmenter: nn

# The Slurm cluster test's sweep (tests/cluster/slurm_test.sh): 3 controller
# speeds x 2 runs = 6 short oracle runs on the smoke world, so that 3 shards
# get 2 runs each and the whole sweep takes seconds.
name: sweep6
description: "6 short oracle runs (3 speeds x 2 runs) for the Slurm cluster test"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.length_m=6]
corridors: [0]
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.05, max: 0.05}
  heading_deg: {kind: uniform, min: -3, max: 3}
runs:
  count: 2
  seed: 1
monitors:
  time_limit_s: 3
perception:
  segmenter: oracle
sweep:
  mode: grid
  keys:
    - {key: controller.v_max, values: [0.3, 0.4, 0.5]}

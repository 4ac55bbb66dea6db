# The sweep benchmark: 40 one-run variants on short rows (8-10 m), each its
# own field (world.seed_per_run), the oracle segmenter so that the sweep's
# own costs (scheduling, set-up, rendering, physics, reports) are measured.
# Compare the wall time printed at the end with -j 1 and -j 2; raise
# sweep.samples (--set sweep.samples=100) for a longer sweep.
name: sweep_bench
description: "40 one-run variants of 8-10 m rows, oracle perception: the sweep throughput benchmark"
world:
  file: worlds/paper_sim.yaml
  seed: 1
  seed_per_run: true
corridors: [1]
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.1, max: 0.1}
  heading_deg: {kind: uniform, min: -5, max: 5}
runs:
  count: 1
  seed: 1
monitors:
  time_limit_s: 60
perception:
  segmenter: oracle
sweep:
  mode: random
  samples: 40
  seed: 1
  keys:
    - {key: world.rows.length_m, min: 8, max: 10}
    - {key: controller.v_max, min: 0.3, max: 0.5}

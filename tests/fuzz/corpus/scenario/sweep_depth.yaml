# A grid sweep of the controller's depth threshold and window on the
# paper's simulated corridor, with the oracle segmenter so that the
# controller is measured alone.
name: sweep_depth
description: "Depth threshold x window, oracle perception, paper_sim corridor"
world:
  file: worlds/paper_sim.yaml
  seed: 1
corridors: [1]
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.1, max: 0.1}
  heading_deg: {kind: uniform, min: -5, max: 5}
runs:
  count: 2
  seed: 1
monitors:
  time_limit_s: 60
perception:
  segmenter: oracle
sweep:
  mode: grid
  keys:
    - {key: controller.depth_threshold_m, values: [1.0, 1.5, 2.0, 3.0]}
    - {key: controller.window, values: [1, 3]}

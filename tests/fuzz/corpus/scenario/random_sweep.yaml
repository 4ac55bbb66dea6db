world: {file: worlds/smoke.yaml}
sweep:
  mode: random
  samples: 3
  keys:
    - {key: controller.depth_threshold_m, min: 0.5, max: 2}
    - {key: world.rows.pitch_m, min: 1, max: 2}

# The two row followers side by side (controller.mode: paper | robust) on 100
# procedurally varied straight rows of 8-10 m: each draw of the world keys
# below (the field's seed and the start's offset and heading among them) is
# one field and one start, driven once by each mode. sweep.csv has a row per (draw, mode); the
# pictures plot each world key with one series per mode. The network
# segments, as on the robot.
#
#   lavender run scenarios/controllers.yaml -j 2
#   lavender run scenarios/controllers.yaml -j 2 --set perception.segmenter=oracle
name: controllers
description: "paper vs robust controller on 100 varied 8-10 m rows, network segmentation"
world:
  file: worlds/paper_sim.yaml
corridors: [1]
start:          # the paper's spread, drawn by the sweep below
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0}
  heading_deg: {kind: fixed, value: 0}
runs:
  count: 1
  seed: 2027
  type: varied
monitors:
  time_limit_s: 60
perception:
  segmenter: nn
sweep:
  mode: random
  samples: 100
  seed: 2027
  keys:
    - {key: world.seed, min: 1, max: 1000000, integer: true}
    - {key: start.lateral_m.value, min: -0.1, max: 0.1}
    - {key: start.heading_deg.value, min: -5, max: 5}
    - {key: world.rows.length_m, min: 8, max: 10}
    - {key: world.rows.pitch_m, min: 1.35, max: 1.6}
    - {key: world.rows.plant_spacing_m, min: 0.38, max: 0.55}
    - {key: world.rows.jitter_m, min: 0.0, max: 0.05}
    - {key: world.weeds.density_per_m2, min: 0.0, max: 0.4}
    - {key: world.terrain.roughness_m, min: 0.003, max: 0.015}
    - {key: controller.mode, values: [paper, robust]}

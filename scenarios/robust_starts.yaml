# Both row followers from a grid of starts: lateral -0.25..0.25 m x heading
# -15..15 degrees (REP-103: lateral positive left, heading counter-clockwise
# positive), on 6 varied 8-10 m fields of the controllers' pitch, each start
# driven by controller.mode paper and robust. Oracle labels. README.md (the
# robust follower) has the figures.
#
#   lavender run scenarios/robust_starts.yaml -j 2
#   lavender run scenarios/robust_starts.yaml -j 2 --set sweep.seed=9191
name: robust_starts
description: "paper vs robust controller from a 5 x 5 grid of starts on 6 varied fields, oracle"
world:
  file: worlds/paper_sim.yaml
corridors: [1]
start:
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0}
  heading_deg: {kind: fixed, value: 0}
runs: {count: 1, seed: 2027, type: varied}
monitors: {time_limit_s: 60}
perception: {segmenter: oracle}
sweep:
  mode: random
  samples: 6
  seed: 4242
  keys:
    - {key: world.seed, min: 1, max: 1000000, integer: true}
    - {key: world.rows.length_m, min: 8, max: 10}
    - {key: world.rows.pitch_m, min: 1.35, max: 1.6}
    - {key: world.rows.plant_spacing_m, min: 0.38, max: 0.55}
    - {key: world.rows.jitter_m, min: 0.0, max: 0.05}
    - {key: world.weeds.density_per_m2, min: 0.0, max: 0.4}
    - {key: start.lateral_m.value, values: [-0.25, -0.1, 0, 0.1, 0.25]}
    - {key: start.heading_deg.value, values: [-15, -8, 0, 8, 15]}
    - {key: controller.mode, values: [paper, robust]}

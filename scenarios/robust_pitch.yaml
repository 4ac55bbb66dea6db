# The robust follower on rows of other pitches than the default field's:
# 24 varied 8-10 m rows of pitch 1.2-2.6 m (field seed, length, spacing,
# jitter, weeds, roughness drawn), started on the centre line heading along
# the rows, so that the RMSE is the pitch's matter alone; oracle labels.
# Starts off the centre are robust_starts.yaml's matter; to draw them here
# too, add these two keys to the sweep (README.md has both figures):
#     - {key: start.lateral_m.value, min: -0.1, max: 0.1}
#     - {key: start.heading_deg.value, min: -5, max: 5}
#
#   lavender run scenarios/robust_pitch.yaml -j 2
#   lavender run scenarios/robust_pitch.yaml -j 2 --set sweep.seed=31337
name: robust_pitch
description: "robust controller on 24 varied 8-10 m rows of pitch 1.2-2.6 m, started on the centre line, oracle"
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
controller: {mode: robust}
sweep:
  mode: random
  samples: 24
  seed: 777
  keys:
    - {key: world.seed, min: 1, max: 1000000, integer: true}
    - {key: world.rows.length_m, min: 8, max: 10}
    - {key: world.rows.pitch_m, min: 1.2, max: 2.6}
    - {key: world.rows.plant_spacing_m, min: 0.38, max: 0.55}
    - {key: world.rows.jitter_m, min: 0.0, max: 0.05}
    - {key: world.weeds.density_per_m2, min: 0.0, max: 0.4}
    - {key: world.terrain.roughness_m, min: 0.003, max: 0.015}

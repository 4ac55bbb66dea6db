# The speed check of the closed loop: full 35 m rows of the largest field
# (22 rows, ~1,600 plants, ~170 weeds, all meshes), the oracle segmenter so
# that perception costs nothing and rendering sets the floor. Compare
# summary.json's real_time_factor and wall_seconds with -j 1 and -j 2.
name: tuscania_speed
description: "Two full 35 m runs in tuscania_a with the oracle segmenter, for real-time factor and -j scaling"
world:
  file: worlds/tuscania_a.yaml
  seed: 1
corridors: [10, 11]
start:
  s_m: 0.3
runs:
  count: 2
  seed: 1
  type: speed
monitors:
  time_limit_s: 120
perception:
  segmenter: oracle

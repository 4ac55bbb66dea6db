# Like the paper's real-world tests (Table 1, tests 1-7, and the three runs
# that failed under changing light): ten runs of 10-25 m in the two
# Tuscania-like fields. Runs 1-2 drive blooming rows, whose flower stems
# narrow the corridor (the paper's highest RMSE); runs 3-4 drive young, low
# plants (its lowest); tall weeds grow along the rows everywhere; in runs
# 8-10 the sky turns from overcast to full sun during the run (the paper's
# three failures).
name: paper_real_like
description: "Ten runs of 10-25 m in Tuscania-like fields: blooming rows, young rows, tall weeds, cloudy to sunny"
world:
  file: worlds/tuscania_a.yaml
  seed: 7
corridors: [10]
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.08, max: 0.08}
  heading_deg: {kind: uniform, min: -4, max: 4}
monitors:
  time_limit_s: 120
perception:
  segmenter: nn
lighting:
  cloud_cover: 0.5
runs:
  type: real-like
  list:
    - {seed: 101, type: blooming, corridor: 4,
       set: ["world.rows.length_m=24", "world.plants.growth_stage=blooming"]}
    - {seed: 102, type: blooming, corridor: 9,
       set: ["world.rows.length_m=22", "world.plants.growth_stage=blooming"]}
    - {seed: 103, type: young, corridor: 3,
       set: ["world.file=worlds/tuscania_b.yaml", "world.rows.length_m=12", "world.plants.growth_stage=young"]}
    - {seed: 104, type: young, corridor: 8,
       set: ["world.file=worlds/tuscania_b.yaml", "world.rows.length_m=11", "world.plants.growth_stage=young"]}
    - {seed: 105, type: mature, corridor: 12, set: ["world.rows.length_m=19"]}
    - {seed: 106, type: mature, corridor: 6,
       set: ["world.file=worlds/tuscania_b.yaml", "world.rows.length_m=18"]}
    - {seed: 107, type: mature, corridor: 15, set: ["world.rows.length_m=21"]}
    - {seed: 108, type: cloudy-to-sunny, corridor: 17,
       set: ["world.rows.length_m=20",
             "lighting.schedule=[{time_s: 0, cloud_cover: 0.95, sun_strength: 0.35}, {time_s: 12, cloud_cover: 0.95, sun_strength: 0.35}, {time_s: 18, cloud_cover: 0.0, sun_strength: 1.4}]"]}
    - {seed: 109, type: cloudy-to-sunny, corridor: 11,
       set: ["world.file=worlds/tuscania_b.yaml", "world.rows.length_m=20",
             "lighting.schedule=[{time_s: 0, cloud_cover: 0.95, sun_strength: 0.35}, {time_s: 10, cloud_cover: 0.95, sun_strength: 0.35}, {time_s: 14, cloud_cover: 0.0, sun_strength: 1.4, sun_elevation_deg: 25}]"]}
    - {seed: 110, type: cloudy-to-sunny, corridor: 19,
       set: ["world.rows.length_m=23", "world.plants.growth_stage=blooming",
             "lighting.schedule=[{time_s: 0, cloud_cover: 0.9, sun_strength: 0.4}, {time_s: 20, cloud_cover: 0.9, sun_strength: 0.4}, {time_s: 25, cloud_cover: 0.0, sun_strength: 1.5, sun_elevation_deg: 20}]"]}

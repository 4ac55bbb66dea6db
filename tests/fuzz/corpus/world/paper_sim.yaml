# Like the paper's simulated field: a few short straight rows of mature
# lavender on flat, lightly rough ground, a few weeds in the corridors.
name: paper_sim
description: "4 rows of 9 m, mature plants, as in the paper's simulation"
rows:
  count: 4
  length_m: 9
  pitch_m: 1.45
  plant_spacing_m: 0.45
  jitter_m: 0.03
  gap_probability: 0.0
  headland_m: 3
plants:
  growth_stage: mature
weeds:
  density_per_m2: 0.1
  max_height_m: 0.8
  where: corridor
terrain:
  roughness_m: 0.005
  bed_height_m: 0.04
  grass_patches: 0.05

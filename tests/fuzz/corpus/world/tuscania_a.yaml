# Like the paper's first real field in Tuscania: 22 rows of about 35 m with
# about 0.80 m of free soil between neighbouring canopies (see README.md for
# how that maps to the pitch), tall weeds here and there.
name: tuscania_a
description: "22 rows x 35 m, 0.80 m free corridor between mature canopies"
rows:
  count: 22
  length_m: 35
  pitch_m: 1.45          # 0.64 m mature canopy + 0.80 m corridor
  plant_spacing_m: 0.45
  jitter_m: 0.04
  gap_probability: 0.02
  gap_length_plants: 2
  headland_m: 5
plants:
  growth_stage: mature
weeds:
  density_per_m2: 0.15
  min_height_m: 0.3
  max_height_m: 1.2
  where: both
terrain:
  roughness_m: 0.015
  bed_height_m: 0.08
  bed_width_m: 0.6
  grass_patches: 0.12

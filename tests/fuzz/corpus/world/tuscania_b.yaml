# Like the paper's second real field in Tuscania: 16 rows of about 25 m with
# about 0.65 m of free soil between canopies: narrower than the Husky
# (0.67 m), so the robot brushes foliage but never the woody cores.
name: tuscania_b
description: "16 rows x 25 m, 0.65 m free corridor between mature canopies"
rows:
  count: 16
  length_m: 25
  pitch_m: 1.30          # 0.64 m mature canopy + 0.65 m corridor
  plant_spacing_m: 0.40
  jitter_m: 0.04
  gap_probability: 0.03
  gap_length_plants: 2
  headland_m: 5
plants:
  growth_stage: mature
weeds:
  density_per_m2: 0.25
  min_height_m: 0.3
  max_height_m: 1.2
  where: both
terrain:
  roughness_m: 0.015
  bed_height_m: 0.08
  bed_width_m: 0.55
  grass_patches: 0.15

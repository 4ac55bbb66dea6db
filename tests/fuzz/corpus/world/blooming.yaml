# The Tuscania A layout in full bloom: flower stems splay into the corridor,
# which narrows from about 0.80 m to about 0.55 m, as the paper observed.
name: blooming
description: "6 rows x 15 m at the Tuscania A pitch, blooming plants"
rows:
  count: 6
  length_m: 15
  pitch_m: 1.45
  plant_spacing_m: 0.45
  jitter_m: 0.04
  gap_probability: 0.02
  headland_m: 4
plants:
  growth_stage: blooming
  tint_sd: 0.08
weeds:
  density_per_m2: 0.1
  where: corridor
terrain:
  roughness_m: 0.01
  bed_height_m: 0.08
  bed_width_m: 0.6

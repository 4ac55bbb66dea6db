# Rows on a constant-radius arc curving left: the controller must follow a
# turn of about 38 degrees over the row.
name: curved
description: "5 rows x 20 m on a 30 m radius, mature plants"
rows:
  count: 5
  length_m: 20
  pitch_m: 1.45
  plant_spacing_m: 0.45
  headland_m: 4
  curvature:
    kind: arc
    direction: left
    radius_m: 30
plants:
  growth_stage: mature
terrain:
  bed_height_m: 0.06
  bed_width_m: 0.6

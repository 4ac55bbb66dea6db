# Rows that drift sideways in a gentle S (y = A (1 - cos(2 pi x / wavelength))),
# as rows planted by a tractor without guidance do.
name: wavy
description: "5 rows x 24 m drifting 0.6 m sideways and back, young plants"
rows:
  count: 5
  length_m: 24
  pitch_m: 1.2
  plant_spacing_m: 0.35
  headland_m: 4
  curvature:
    kind: sine
    amplitude_m: 0.3
    wavelength_m: 24
plants:
  growth_stage: young
weeds:
  density_per_m2: 0.3
  max_height_m: 0.6
  where: rows

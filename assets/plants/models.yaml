# The shipped catalogue of plant and weed models (docs/catalogue.md).
# Written by tools/meshgen (see README.md); do not edit.
# Sizes are measured from the fine mesh at scale 1 (base at the origin, z up).
description: "lavender at three growth stages, grass and broadleaf weeds: lavender-meshgen --out assets/plants"
models:
  - name: lavender_young_0
    kind: crop
    group: young
    mesh: lavender_young_0_lod0.ply
    lods: [lavender_young_0_lod1.ply, lavender_young_0_lod2.ply]  # triangles: 1060, 140, 51
    height_m: 0.3026
    canopy_radius_m: 0.2017
    core: {radius_m: 0.0400}
  - name: lavender_young_1
    kind: crop
    group: young
    mesh: lavender_young_1_lod0.ply
    lods: [lavender_young_1_lod1.ply, lavender_young_1_lod2.ply]  # triangles: 1060, 140, 51
    height_m: 0.3200
    canopy_radius_m: 0.2045
    core: {radius_m: 0.0400}
  - name: lavender_young_2
    kind: crop
    group: young
    mesh: lavender_young_2_lod0.ply
    lods: [lavender_young_2_lod1.ply, lavender_young_2_lod2.ply]  # triangles: 1060, 140, 51
    height_m: 0.3357
    canopy_radius_m: 0.2039
    core: {radius_m: 0.0400}
  - name: lavender_mature_0
    kind: crop
    group: mature
    mesh: lavender_mature_0_lod0.ply
    lods: [lavender_mature_0_lod1.ply, lavender_mature_0_lod2.ply]  # triangles: 1872, 188, 55
    height_m: 0.5221
    canopy_radius_m: 0.3201
    core: {radius_m: 0.0700}
  - name: lavender_mature_1
    kind: crop
    group: mature
    mesh: lavender_mature_1_lod0.ply
    lods: [lavender_mature_1_lod1.ply, lavender_mature_1_lod2.ply]  # triangles: 1872, 188, 55
    height_m: 0.5496
    canopy_radius_m: 0.3201
    core: {radius_m: 0.0700}
  - name: lavender_mature_2
    kind: crop
    group: mature
    mesh: lavender_mature_2_lod0.ply
    lods: [lavender_mature_2_lod1.ply, lavender_mature_2_lod2.ply]  # triangles: 1872, 188, 55
    height_m: 0.5774
    canopy_radius_m: 0.3201
    core: {radius_m: 0.0700}
  - name: lavender_blooming_0
    kind: crop
    group: blooming
    mesh: lavender_blooming_0_lod0.ply
    lods: [lavender_blooming_0_lod1.ply, lavender_blooming_0_lod2.ply]  # triangles: 1900, 188, 55
    height_m: 0.6456
    canopy_radius_m: 0.4365
    core: {radius_m: 0.0800}
  - name: lavender_blooming_1
    kind: crop
    group: blooming
    mesh: lavender_blooming_1_lod0.ply
    lods: [lavender_blooming_1_lod1.ply, lavender_blooming_1_lod2.ply]  # triangles: 1900, 188, 55
    height_m: 0.6788
    canopy_radius_m: 0.4365
    core: {radius_m: 0.0800}
  - name: lavender_blooming_2
    kind: crop
    group: blooming
    mesh: lavender_blooming_2_lod0.ply
    lods: [lavender_blooming_2_lod1.ply, lavender_blooming_2_lod2.ply]  # triangles: 1900, 188, 55
    height_m: 0.7132
    canopy_radius_m: 0.4365
    core: {radius_m: 0.0800}
  - name: weed_grass_0
    kind: weed
    group: grass
    mesh: weed_grass_0_lod0.ply
    lods: [weed_grass_0_lod1.ply, weed_grass_0_lod2.ply]  # triangles: 1680, 240, 40
    height_m: 0.8811
    canopy_radius_m: 0.4326
    core: {radius_m: 0.0350}
  - name: weed_grass_1
    kind: weed
    group: grass
    mesh: weed_grass_1_lod0.ply
    lods: [weed_grass_1_lod1.ply, weed_grass_1_lod2.ply]  # triangles: 1680, 240, 40
    height_m: 0.9825
    canopy_radius_m: 0.5168
    core: {radius_m: 0.0350}
  - name: weed_broadleaf_0
    kind: weed
    group: broadleaf
    mesh: weed_broadleaf_0_lod0.ply
    lods: [weed_broadleaf_0_lod1.ply, weed_broadleaf_0_lod2.ply]  # triangles: 652, 168, 86
    height_m: 0.6000
    canopy_radius_m: 0.2201
    core: {radius_m: 0.0150}
  - name: weed_broadleaf_1
    kind: weed
    group: broadleaf
    mesh: weed_broadleaf_1_lod0.ply
    lods: [weed_broadleaf_1_lod1.ply, weed_broadleaf_1_lod2.ply]  # triangles: 652, 168, 86
    height_m: 0.6800
    canopy_radius_m: 0.2318
    core: {radius_m: 0.0150}

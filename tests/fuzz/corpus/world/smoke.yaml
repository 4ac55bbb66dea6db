# The smallest useful field, for CI smoke tests: two short rows, one corridor.
name: smoke
description: "2 rows x 3 m, one corridor"
rows:
  count: 2
  length_m: 3
  pitch_m: 1.45
  headland_m: 1
terrain:
  cell_m: 0.1

world:
  file: worlds/smoke.yaml
  set: [rows.count=3]
corridors: [0, 5]
runs:
  list:
    - {seed: 3, corridor: 1, set: [controller.window=2]}

# The proportional external controller (p_controller.py) on smoke's row:
# one oracle run along a 6 m corridor of the small smoke world.
#   lavender run examples/external/p_controller.yaml --allow-external
name: external_p_controller
description: "A proportional law on the mask, as an external controller in Python"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.length_m=6]
corridors: [0]
start:
  s_m: 0.3
  lateral_m: {kind: fixed, value: 0.03}
  heading_deg: {kind: fixed, value: 1}
runs:
  count: 1
  seed: 1
  type: external
monitors:
  time_limit_s: 30
perception:
  segmenter: oracle
controller:
  mode: external
  external:
    # Debian's interpreter, which has numpy; the child's working folder is this file's folder.
    command: [/usr/bin/python3, p_controller.py, --speed, "0.4", --gain, "1.2"]
    inputs: [mask]

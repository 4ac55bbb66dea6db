# The protocol's cost: the null controller (null_controller.py) answers at
# once; compare result.json's timing.control_s / timing.frames with the
# built-in controller's on the same row (--set controller.mode=paper), and
# ask for more inputs to see what sending them costs:
#   lavender run examples/external/null_controller.yaml --allow-external
#   lavender run examples/external/null_controller.yaml --allow-external --set 'controller.external.inputs=[rgb, depth, labels, mask, odometry]'
name: external_null_controller
description: "An external controller that answers (0.3, 0) at once"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.length_m=6]
corridors: [0]
start:
  s_m: 0.3
runs:
  count: 1
  seed: 1
  type: external
monitors:
  time_limit_s: 10
perception:
  segmenter: oracle
controller:
  mode: external
  external:
    command: [/usr/bin/python3, null_controller.py]
    inputs: [mask, depth]

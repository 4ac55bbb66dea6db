# The C++ external controller (cpp/controller.cc) on smoke's row. Its
# command is where the simulator's build puts it; for one built on its own,
# give its path: --set 'controller.external.command=[/path/to/lavender_example_controller]'
#   lavender run examples/external/cpp_controller.yaml --allow-external
name: external_cpp_controller
description: "A proportional law on the mask, as an external controller in C++"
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
    command: [../../build/examples/external/cpp/lavender_example_controller, --speed, "0.4", --gain, "1.2"]
    inputs: [mask]

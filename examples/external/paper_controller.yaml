# The paper's controller written again in Python (paper_controller.py), on
# smoke's row with three starts. The same scenario with
# `--set controller.mode=paper` (the built-in controller) gives the same
# outcomes and RMSE; tests/python/test_external.py checks it.
#   lavender run examples/external/paper_controller.yaml --allow-external
#   lavender run examples/external/paper_controller.yaml --set controller.mode=paper
name: external_paper_controller
description: "The paper's histogram controller in Python, as an external controller"
world:
  file: worlds/smoke.yaml
  seed: 1
  set: [rows.length_m=6]
corridors: [0]
start:
  s_m: 0.3
  lateral_m: {kind: uniform, min: -0.05, max: 0.05}
  heading_deg: {kind: uniform, min: -3, max: 3}
runs:
  count: 3
  seed: 1
  type: external
monitors:
  time_limit_s: 30
perception:
  segmenter: oracle
controller:
  mode: external
  external:
    # Its parameters are the controller.* defaults; give any changed key to
    # both, e.g. --depth-threshold-m 1.2 here and controller.depth_threshold_m=1.2.
    command: [/usr/bin/python3, paper_controller.py]
    inputs: [mask, depth]
    keep: worker  # one process per worker: it forgets its window on each run's hello

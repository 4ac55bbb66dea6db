# An external segmenter (segmenter.py) feeding the built-in paper
# controller on smoke's row. `labels`: the exact-label oracle, the same
# masks as perception.segmenter: oracle, so the same run as smoke's;
# `colour`: a colour threshold on the frame:
#   lavender run examples/external/segmenter.yaml --allow-external
#   lavender run examples/external/segmenter.yaml --allow-external \
#     --set 'perception.external.command=[/usr/bin/python3, segmenter.py, colour]' --set 'perception.external.inputs=[rgb]'
name: external_segmenter
description: "An external segmenter in Python, the paper's controller"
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
  segmenter: external
  external:
    command: [/usr/bin/python3, segmenter.py, labels]
    inputs: [labels]

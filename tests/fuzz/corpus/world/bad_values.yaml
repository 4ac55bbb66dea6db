rows:
  count: 1
  pitch_m: -1
unknown_key: 3

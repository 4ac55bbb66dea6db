"""An external segmenter (docs/external.md): the crop mask for each frame.

Two ways, by the first argument:

- `labels` (the default): the exact-label oracle, label == 2 (lavender), from
  the `labels` input; the same mask as `perception.segmenter: oracle`.
- `colour`: a threshold on the colour frame (the `rgb` input): grey-green
  foliage or purple flowers, not dark; saturated green (weeds, grass) is
  not crop. A toy, the built-in colour baseline's idea without its HSV
  thresholds and opening, to show a segmenter that sees what a camera sees.

    perception:
      segmenter: external
      external: {command: [/usr/bin/python3, segmenter.py, labels], inputs: [labels]}
"""

import sys

import numpy as np

import lavender.external

LAVENDER = 2  # lavender.LABELS["lavender"]; not imported here, to keep the compiled core out of this process


def oracle(obs):
    return obs["labels"] == LAVENDER


def colour(obs):
    """Grey-green foliage (green the largest channel, weakly saturated) or purple flowers."""
    rgb = obs["rgb"].astype(np.float32)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    top, low = rgb.max(axis=2), rgb.min(axis=2)
    saturation = (top - low) / np.maximum(top, 1)
    foliage = (g >= r) & (g >= b) & (saturation > 0.06) & (saturation < 0.42)
    flower = (b > g) & (r > g) & (saturation > 0.18)
    return (foliage | flower) & (top > 25)


if __name__ == "__main__":
    way = sys.argv[1] if len(sys.argv) > 1 else "labels"
    if way not in ("labels", "colour"):
        sys.exit(f"segmenter.py: the way is labels or colour, not {way!r}")
    lavender.external.serve_segmenter(oracle if way == "labels" else colour)

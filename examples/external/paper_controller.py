"""The paper's histogram controller, written again in Python, as an external controller.

A second, independent implementation of docs/controller.md ("Steps"), to be
compared with the built-in `controller.mode: paper`: on the same run it gives
the same commands, so the same trajectory, outcome and RMSE (no gap is
reported as row_seen 0, so row lost ends a run as it does the built-in's;
end of row is reported as the built-in reports it). Every rounding
rule is the built-in one (src/control/histogram.cc): shares and offsets in
float64, the depth cut in float32, strict thresholds, ties to the run nearest
the centre, then the leftmost.

Inputs: mask (the perception size) and depth (the camera's size, resized to
the mask's as the loop resizes it). Parameters: the `controller.*` defaults,
changed by options (--depth-threshold-m 1.2 ...); give the same values as
the scenario's controller.* keys when comparing with the built-in.

    controller:
      mode: external
      external: {command: [/usr/bin/python3, paper_controller.py], inputs: [mask, depth]}
"""

import argparse
from collections import deque

import numpy as np

import lavender.external

# controller.* defaults (include/lavender/control/params.h)
DEFAULTS = {
    "column_background_ratio": 0.97,
    "window": 3,
    "depth_threshold_m": 1.5,
    "min_cluster_columns": 3,
    "end_of_row_ratio": 0.8,
    "v_max": 0.5,
    "omega_max": 3.0,
}


def resized_nearest(img, w, h):
    """cv::resize(INTER_NEAREST) to w x h, as src/sim/run.cc does: OpenCV's own index rule
    (resizeNN: source index min(floor(i * (1 / (dst / src))), src - 1), in double)."""
    src_h, src_w = img.shape[:2]
    if (src_w, src_h) == (w, h):
        return img
    cols = np.minimum(np.floor(np.arange(w) * (1.0 / (w / src_w))).astype(np.intp), src_w - 1)
    rows = np.minimum(np.floor(np.arange(h) * (1.0 / (h / src_h))).astype(np.intp), src_h - 1)
    return img[rows[:, None], cols[None, :]]


def offset_px(first, last, width):
    """Step 8: the run's centre minus the frame's, positive = right."""
    return (first + last) / 2.0 - (width - 1) / 2.0


class PaperController:
    def __init__(self, **params):
        self.p = {**DEFAULTS, **params}
        self.window = deque()

    def reset(self, info):
        self.window.clear()  # a new run (or corridor): forget the last one's masks

    def __call__(self, obs):
        p = self.p
        mask = obs["mask"]
        h, w = mask.shape
        depth = resized_nearest(obs["depth"], w, h)

        # 1. Column filter: a column whose share of zero pixels is strictly above the ratio is cleared.
        crop = mask != 0
        background_share = (h - crop.sum(axis=0)) / h
        filtered = crop & ~(background_share > p["column_background_ratio"])[None, :]
        # 2. Accumulate over the last `window` filtered masks (emptied when the size changes).
        if self.window and self.window[-1].shape != filtered.shape:
            self.window.clear()
        self.window.append(filtered)
        while len(self.window) > p["window"]:
            self.window.popleft()
        accumulated = np.logical_or.reduce(list(self.window))
        # 3. Depth cut, in float32: 0 < D <= threshold.
        threshold = np.float32(p["depth_threshold_m"])
        cut = accumulated & (depth > np.float32(0)) & (depth <= threshold)
        # 4.-5. The column histogram's maximal zero runs, left to right, of at least k columns.
        empty = np.concatenate(([0], (cut.sum(axis=0) == 0).astype(np.int8), [0]))
        steps = np.diff(empty)
        runs = [(int(a), int(b) - 1) for a, b in zip(np.flatnonzero(steps == 1), np.flatnonzero(steps == -1))
                if b - a >= p["min_cluster_columns"]]
        # 6. The longest run; ties to the one nearest the centre, then the leftmost.
        best = None
        for first, last in runs:
            if (best is None or last - first > best[1] - best[0] or
                    (last - first == best[1] - best[0] and
                     abs(offset_px(first, last, w)) < abs(offset_px(best[0], best[1], w)))):
                best = (first, last)
        if best is None:
            return {"v": 0.0, "omega": 0.0, "row_seen": False}  # no gap: stop; for monitors.row_lost_s, row lost
        first, last = best
        d = offset_px(first, last, w)
        debug = {"first": first, "last": last, "d_px": d}
        # 7. End of row: the run strictly longer than the ratio of the width.
        if last - first + 1 > p["end_of_row_ratio"] * w:
            return {"v": 0.0, "omega": 0.0, "end_of_row": True, "debug": debug}
        # 9. The parabolic laws; omega is +0.0 at d = 0.
        half = w / 2.0
        q = (d * d) / (half * half)
        sign = 1.0 if d >= 0 else -1.0
        omega = 0.0 if q == 0.0 else -p["omega_max"] * sign * q
        return {"v": p["v_max"] * (1.0 - q), "omega": omega, "debug": debug}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for key, value in DEFAULTS.items():
        parser.add_argument("--" + key.replace("_", "-"), type=type(value), default=value,
                            help=f"controller.{key} (default {value})")
    args = parser.parse_args()
    lavender.external.serve(PaperController(**vars(args)))


if __name__ == "__main__":
    main()

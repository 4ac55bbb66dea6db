"""A proportional row follower as an external controller (docs/external.md).

It steers towards the middle of the widest run of crop-free columns in the
near half of the mask (the corridor the camera looks down), at a fixed
speed; without a free column it holds its last yaw rate. A few lines of
numpy on the mask only.

    controller:
      mode: external
      external: {command: [/usr/bin/python3, p_controller.py], inputs: [mask]}

Options: --speed 0.4 (m/s), --gain 1.2 (rad/s at a gap at the image's edge).
"""

import argparse

import numpy as np

import lavender.external


class ProportionalController:
    def __init__(self, speed, gain):
        self.speed, self.gain = speed, gain
        self.omega = 0.0

    def reset(self, info):
        self.omega = 0.0

    def __call__(self, obs):
        mask = obs["mask"]
        near = mask[mask.shape[0] // 2:, :]                       # the near half of the image
        free = np.concatenate(([0], (near.sum(axis=0) <= 0.03 * near.shape[0]).astype(np.int8), [0]))
        steps = np.diff(free)
        firsts, ends = np.flatnonzero(steps == 1), np.flatnonzero(steps == -1)  # runs [first, end)
        if firsts.size:
            widest = np.argmax(ends - firsts)
            centre = 0.5 * (firsts[widest] + ends[widest] - 1)
            offset = (centre - 0.5 * (mask.shape[1] - 1)) / (0.5 * mask.shape[1])  # [-1, 1], positive right
            self.omega = -self.gain * offset                        # a gap on the right: turn right
        return self.speed, self.omega


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="a proportional controller on the mask's widest gap")
    parser.add_argument("--speed", type=float, default=0.4)
    parser.add_argument("--gain", type=float, default=1.2)
    args = parser.parse_args()
    lavender.external.serve(ProportionalController(args.speed, args.gain))

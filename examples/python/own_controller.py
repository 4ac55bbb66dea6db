"""Your own row follower in the loop: a proportional law on the crop mask.

The mask's crop columns are counted; the robot steers towards the middle of
the widest gap between them (the corridor the camera looks down), at a
fixed speed. Run:  python3 examples/python/own_controller.py [SCENARIO]
"""

import sys

import numpy as np

import lavender


def gap_centre_offset(mask):
    """The free corridor's centre in [-1, 1] of the image width, positive right; None without a gap."""
    lower = mask[mask.shape[0] // 2:, :]            # the near half of the image
    crop = lower.sum(axis=0) > 0.03 * lower.shape[0]  # columns with crop in them
    free = np.flatnonzero(~crop)
    if free.size == 0:
        return None
    # The widest run of free columns.
    breaks = np.flatnonzero(np.diff(free) > 1)
    starts = np.concatenate(([free[0]], free[breaks + 1]))
    ends = np.concatenate((free[breaks], [free[-1]]))
    widest = np.argmax(ends - starts)
    centre = 0.5 * (starts[widest] + ends[widest])
    return (centre - 0.5 * (mask.shape[1] - 1)) / (0.5 * mask.shape[1])


def drive(scenario="smoke", gain=1.2, speed=0.4, overrides=None):
    """Drives one run with the proportional law; returns its result."""
    env = lavender.Env(scenario, overrides=overrides)
    obs, info = env.reset()
    omega = 0.0
    done = False
    while not done:
        offset = gap_centre_offset(obs["mask"])
        if offset is not None:
            omega = -gain * offset   # the gap right of centre: turn right (negative yaw rate)
        obs, reward, terminated, truncated, info = env.step((speed, omega))
        done = terminated or truncated
    return env.result()


if __name__ == "__main__":
    result = drive(sys.argv[1] if len(sys.argv) > 1 else "smoke")
    print(f"{result['outcome']}: rmse {result['metrics']['rmse_m']:.3f} m over {result['metrics']['path_m']:.2f} m")
    sys.exit(0 if result["success"] else 1)

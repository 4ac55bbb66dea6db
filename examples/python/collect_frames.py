"""Frames collected for training: every n-th frame's colour image and crop labels, as numpy files.

Run:  python3 examples/python/collect_frames.py OUT_FOLDER [SCENARIO] [EVERY]
Writes OUT_FOLDER/frames.npz with rgb (N, H, W, 3) uint8, labels (N, H, W)
uint8 (lavender.LABELS) and the frames' poses (N, 3).
"""

import sys
from pathlib import Path

import numpy as np

import lavender


def collect(out, scenario="smoke", every=5, overrides=None):
    env = lavender.Env(scenario, overrides=overrides)
    obs, info = env.reset()
    rgb, labels, poses = [], [], []
    frame, done = 0, False
    while not done:
        if frame % every == 0:
            rgb.append(np.array(obs["rgb"]))        # copies: the views are read-only
            labels.append(np.array(obs["labels"]))
            poses.append(info["pose"])
        obs, reward, terminated, truncated, info = env.step(None)  # the scenario's own controller drives
        done = terminated or truncated
        frame += 1
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out / "frames.npz", rgb=np.stack(rgb), labels=np.stack(labels), poses=np.array(poses))
    return len(rgb)


if __name__ == "__main__":
    n = collect(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "smoke",
                int(sys.argv[3]) if len(sys.argv) > 3 else 5)
    print(f"{n} frames in {sys.argv[1]}/frames.npz")

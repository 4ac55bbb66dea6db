"""lavender: the lavender row-navigation simulator from Python.

    import lavender
    env = lavender.Env("smoke")
    obs, info = env.reset()
    done = False
    while not done:
        v, omega = 0.5, 0.0                      # your controller here
        obs, reward, terminated, truncated, info = env.step((v, omega))
        done = terminated or truncated
    print(env.result()["outcome"], env.result()["metrics"]["rmse_m"])

Env follows Gymnasium's reset/step semantics without depending on it;
run() runs a whole scenario as `lavender run` does; load() reads a results
folder. docs/python.md has the whole interface.
"""

from ._lavender import LABELS, InputError
from .env import Env, default_reward
from .results import load, run

__all__ = ["Env", "InputError", "LABELS", "default_reward", "load", "run"]

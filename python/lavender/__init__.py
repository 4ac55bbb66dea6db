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
folder. docs/python.md has the whole interface. lavender.external
(docs/external.md) serves a controller or segmenter of your own to a run.

The names below are loaded on first use (PEP 562): the compiled core
(lavender._lavender, with EGL and torch) takes a while to load, and
`import lavender.external` in a controller's process needs none of it.
"""

import importlib

__all__ = ["Env", "InputError", "LABELS", "default_reward", "load", "run"]

# name -> the submodule that defines it
_LAZY = {
    "LABELS": "_lavender",
    "InputError": "_lavender",
    "Env": "env",
    "default_reward": "env",
    "load": "results",
    "run": "results",
}
_SUBMODULES = {"_lavender", "env", "results", "external"}


def __getattr__(name):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value  # later lookups find it without coming here
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)  # the import sets it on the package
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__) | _SUBMODULES)

"""A small random search over a controller gain, one run per process.

Each candidate gain of the paper controller's omega_max is one run of the
scenario in a worker process (multiprocessing); the best by RMSE among the
successful runs is printed. Run:  python3 examples/python/random_search.py [SCENARIO] [N] [JOBS]
"""

import multiprocessing
import sys

import numpy as np

import lavender


def evaluate(args):
    scenario, omega_max = args
    env = lavender.Env(scenario, overrides={"controller.omega_max": float(omega_max)})
    env.reset()
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(None)
        done = terminated or truncated
    r = env.result()
    return float(omega_max), bool(r["success"]), float(r["metrics"]["rmse_m"])


def search(scenario="smoke", n=4, jobs=2, seed=1, start_method="spawn"):
    gains = np.random.default_rng(seed).uniform(1.5, 4.5, size=n)
    with multiprocessing.get_context(start_method).Pool(jobs) as pool:
        results = pool.map(evaluate, [(scenario, g) for g in gains])
    ok = [r for r in results if r[1]]
    best = min(ok, key=lambda r: r[2]) if ok else None
    return results, best


if __name__ == "__main__":
    results, best = search(sys.argv[1] if len(sys.argv) > 1 else "smoke",
                           int(sys.argv[2]) if len(sys.argv) > 2 else 4,
                           int(sys.argv[3]) if len(sys.argv) > 3 else 2)
    for g, ok, rmse in results:
        print(f"omega_max {g:.2f}: {'success' if ok else 'failed'}, rmse {rmse:.3f} m")
    if best:
        print(f"best: omega_max {best[0]:.2f}, rmse {best[2]:.3f} m")

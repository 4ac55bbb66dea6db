"""lavender.run and lavender.load: whole scenarios and their results folders."""

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import _lavender
from .env import _sets


def run(scenario, overrides=None, jobs=1, out=None, shard=None, replace=False, resume=False, allow_external=False):
    """Runs a scenario's plan exactly as `lavender run` does and returns load(out).

    The same folders and the same bytes as the program (each result.json
    records the call as its command). out: the results folder (default
    results/<scenario name> in the working folder); a folder that holds
    anything is refused unless replace=True, or resume=True (keep runs
    that finished with the same settings). shard: "K/N" runs the K-th of N
    parts and writes shard.json (its tables are `lavender merge`'s to write).
    allow_external: let the scenario start the programs it names
    (controller.mode or perception.segmenter external, docs/external.md),
    as `lavender run --allow-external` does.
    """
    if replace and resume:
        raise ValueError("replace and resume: give one of them, not both")
    command = ["lavender.run", os.fspath(scenario)] + [f"--set {s}" for s in _sets(overrides)]
    args = [os.fspath(scenario), _sets(overrides), int(jobs), None if out is None else os.fspath(out), shard,
            bool(replace), bool(resume), json.dumps(command), bool(allow_external)]
    if _lavender.egl_started():
        # This process has rendered (an Env): the batch's workers would be
        # forked from it, and Mesa's EGL does not survive fork.
        return load(_run_in_a_fresh_process(args))
    return load(_lavender.run_scenario(*args))


_FRESH = """
import json, sys
from lavender import _lavender
try:
    print(_lavender.run_scenario(*json.loads(sys.argv[1])))
except _lavender.InputError as e:
    sys.stderr.write(str(e))
    sys.exit(2)
"""


def _run_in_a_fresh_process(args):
    env = dict(os.environ)
    package_parent = str(Path(__file__).resolve().parents[1])
    env["PYTHONPATH"] = package_parent + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    done = subprocess.run([sys.executable, "-c", _FRESH, json.dumps(args)], capture_output=True, text=True, env=env)
    if done.returncode == 2:
        raise _lavender.InputError(done.stderr)
    if done.returncode != 0:
        raise RuntimeError(f"lavender.run: the campaign's process ended with status {done.returncode}: {done.stderr}")
    return done.stdout.strip().splitlines()[-1]


class Results:
    """A results folder read back: summary (summary.json), runs (one dict per run), table (table.md)."""

    def __init__(self, folder, summary, runs, table, sweep):
        self.folder = folder
        self.summary = summary
        self.runs = runs
        self.table = table
        self.sweep = sweep

    def __repr__(self):
        return f"Results({str(self.folder)!r}, {len(self.runs)} runs)"


def _read_trajectory(file):
    """trajectory.csv as a dict of numpy arrays, one per column."""
    with open(file) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(file, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def load(folder):
    """Reads a results folder of `lavender run`, `lavender merge` or lavender.run().

    Each run: {"folder", "result" (result.json as a dict), "trajectory" (a
    dict of numpy arrays, trajectory.csv's columns), "variant"}; summary:
    summary.json (a sweep's variants each have their own, in their run's
    "summary"); sweep: sweep.csv's rows as dicts, for a sweep.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such results folder")
    runs = []
    for result in sorted(folder.glob("**/result.json")):
        run_dir = result.parent
        entry = {"folder": run_dir, "result": json.loads(result.read_text()),
                 "variant": run_dir.parent.name if run_dir.parent != folder else ""}
        trajectory = run_dir / "trajectory.csv"
        entry["trajectory"] = _read_trajectory(trajectory) if trajectory.exists() else {}
        runs.append(entry)
    summary_file = folder / "summary.json"
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else None
    table_file = folder / "table.md"
    table = table_file.read_text() if table_file.exists() else None
    sweep = None
    if (folder / "sweep.csv").exists():
        with open(folder / "sweep.csv") as f:
            sweep = list(csv.DictReader(f))
    return Results(folder, summary, runs, table, sweep)

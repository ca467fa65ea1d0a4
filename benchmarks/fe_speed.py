"""CPU and wall time of the FE branches and of a sweep, this tree against another, with the
numbers that must not move.

Usage::

    python benchmarks/fe_speed.py OTHER_TREE [--quick] [--sweep] [--workers 2]

``simulate --support sliding --L 2`` and ``simulate --support bonded --L 4`` (full resolution;
``--quick`` for coarse meshes) run as whole processes with the package of this checkout and of
``OTHER_TREE``, one after the other (this, other, this, other: two pairs). For each it prints
the median CPU seconds (user + system of the child) and wall seconds, their ratios (this /
other), and the differences that must stay small: ``alpha_fe`` and ``alpha_fe_energy``
(relative) and ``kappa_fe`` (absolute, against its reported spread). ``--sweep`` also runs
``sulcasym sweep --spec docs/data/fig1c_sweep.toml`` on ``--workers`` workers in each tree once
(tens of minutes at full resolution) and compares the two tables period by period. The machine
should be otherwise idle: run nothing else meanwhile.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
CASES = {"sliding L = 2": ["--support", "sliding", "--L", "2"],
         "bonded L = 4": ["--support", "bonded", "--L", "4"]}


def _run(tree: Path, args: list[str]) -> tuple[float, float, dict]:
    """``python -m sulcasym ARGS`` in ``tree``: (cpu s, wall s, its JSON)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "sulcasym", *args], cwd=tree, env=env,
                         capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode != 0:
        raise SystemExit(f"{tree}: sulcasym {' '.join(args[:6])} exited {out.returncode}: {out.stderr[-400:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, json.loads(out.stdout)


def _simulate(trees: dict, quick: bool) -> None:
    print(f"{'branch':16s} {'cpu this':>9s} {'cpu other':>9s} {'ratio':>6s} {'wall ratio':>10s} "
          f"{'d alpha_fe':>10s} {'d alpha_E':>10s} {'d kappa_fe':>10s}")
    for name, case in CASES.items():
        runs = {k: [] for k in trees}
        with tempfile.TemporaryDirectory() as tmp:
            for i in range(2):
                for key, tree in trees.items():
                    args = ["simulate", *case, "--json", "--out", f"{tmp}/{key}{i}"] + (["--quick"] if quick else [])
                    runs[key].append(_run(tree, args))
        (cpu_a, wall_a), (cpu_b, wall_b) = [(statistics.median(r[0] for r in runs[k]),
                                             statistics.median(r[1] for r in runs[k])) for k in trees]
        a, b = runs["this"][0][2], runs["other"][0][2]

        def rel(key):
            return a[key] / b[key] - 1 if a.get(key) and b.get(key) else float("nan")

        dk = (a.get("kappa_fe") or float("nan")) - (b.get("kappa_fe") or float("nan"))
        print(f"{name:16s} {cpu_a:9.1f} {cpu_b:9.1f} {cpu_a / cpu_b:6.3f} {wall_a / wall_b:10.3f} "
              f"{rel('alpha_fe'):+10.2e} {rel('alpha_fe_energy'):+10.2e} {dk:+10.2e}")


def _sweep(trees: dict, workers: int) -> None:
    import pandas as pd

    tables = {}
    for key, tree in trees.items():
        with tempfile.TemporaryDirectory() as tmp:
            cpu, wall, summary = _run(tree, ["sweep", "--spec", "docs/data/fig1c_sweep.toml", "--workers",
                                             str(workers), "--out", tmp, "--json"])
            tables[key] = pd.read_csv(summary["table"])
            print(f"sweep, {key}: {wall:.0f} s wall, {summary['tasks']} tasks, {summary['failed']} failed")
    a, b = (t.set_index(["support", "L"]).sort_index() for t in tables.values())
    d = (a["alpha_fe_energy"] / b["alpha_fe_energy"] - 1).abs()
    print(f"alpha_fe_energy, this / other - 1: largest {d.max():.2e} at {d.idxmax()}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("other", type=Path, help="the other tree (a checkout of another commit)")
    ap.add_argument("--quick", action="store_true", help="coarse meshes (a check of the script)")
    ap.add_argument("--sweep", action="store_true", help="also the full Fig. 1c sweep in each tree")
    ap.add_argument("--workers", type=int, default=2)
    opts = ap.parse_args(argv)
    trees = {"this": HERE, "other": opts.other.resolve()}
    _simulate(trees, opts.quick)
    if opts.sweep:
        _sweep(trees, opts.workers)
    return 0


if __name__ == "__main__":
    sys.exit(main())

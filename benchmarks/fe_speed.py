"""The speed of the package end to end, this tree against another: the theory commands, two
full-resolution FE branches and the Fig. 1c sweep, with the numbers that must not move.

Usage::

    python benchmarks/fe_speed.py OTHER_TREE [--theory] [--sweep] [--sweep-table FILE]
                                  [--workers 2] [--quick] [--out FILE]

``simulate --support sliding --L 2`` and ``simulate --support bonded --L 4`` (full resolution;
``--quick`` for coarse meshes) run as whole processes with the package of this checkout and of
``OTHER_TREE`` (a checkout or ``git worktree`` of another commit), alternately (this, other,
this, other). For each it prints the median CPU seconds (user + system of the child) and wall
seconds of both trees, their ratios (this / other), and what must not move: ``alpha_fe`` and
``alpha_fe_energy`` (relative change), ``kappa_fe`` (change, against the width of its reported
window spread) and the reported error estimates (``alpha_fe_stderr``, ``alpha_fe_energy_stderr``:
ratio this / other). ``--theory`` first runs ``benchmarks/theory_speed.py`` (the theory
commands' wall times and ratios). ``--sweep`` runs ``sulcasym sweep --spec
docs/data/fig1c_sweep.toml`` on ``--workers`` workers with this tree and compares its table
period by period with ``--sweep-table`` (default the stored ``docs/data/fig1c_sweep.csv``), or,
with ``--sweep-table other``, with the same sweep run in ``OTHER_TREE`` (twice the time).
``--out`` writes everything as JSON with provenance (shown in docs/performance.md). The machine
should be otherwise idle: run nothing else meanwhile.
"""

from __future__ import annotations

import argparse
import datetime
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
SWEEP_SPEC = "docs/data/fig1c_sweep.toml"
SWEEP_TABLE = HERE / "docs" / "data" / "fig1c_sweep.csv"
#: The sweep table's columns that must not move (relative change period by period).
SWEEP_KEYS = ("alpha_fe", "alpha_fe_energy", "eps_c_fe_energy")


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


def _ratio(a: dict, b: dict, key: str) -> float:
    return a[key] / b[key] if a.get(key) and b.get(key) else float("nan")


def _simulate(trees: dict, quick: bool) -> list[dict]:
    print(f"{'branch':14s} {'cpu this':>8s} {'other':>7s} {'ratio':>6s} {'wall this':>9s} {'other':>7s} "
          f"{'ratio':>6s} {'d alpha_fe':>10s} {'d alpha_E':>10s} {'d kappa_fe / spread':>19s} "
          f"{'stderr ratios':>13s}")
    rows = []
    for name, case in CASES.items():
        runs = {k: [] for k in trees}
        with tempfile.TemporaryDirectory() as tmp:
            for i in range(2):
                for key, tree in trees.items():
                    args = ["simulate", *case, "--json", "--out", f"{tmp}/{key}{i}"] + (["--quick"] if quick else [])
                    runs[key].append(_run(tree, args))
        med = {k: (statistics.median(r[0] for r in runs[k]), statistics.median(r[1] for r in runs[k]))
               for k in trees}
        a, b = runs["this"][0][2], runs["other"][0][2]
        spread = b.get("kappa_fe_spread") or [float("nan")] * 2
        width = abs(spread[1] - spread[0]) if all(isinstance(v, float) for v in spread) else float("nan")
        dk = (a.get("kappa_fe") or float("nan")) - (b.get("kappa_fe") or float("nan"))
        row = {"branch": name, "cpu_this": med["this"][0], "cpu_other": med["other"][0],
               "wall_this": med["this"][1], "wall_other": med["other"][1],
               "cpu_ratio": med["this"][0] / med["other"][0], "wall_ratio": med["this"][1] / med["other"][1],
               "d_alpha_fe": _ratio(a, b, "alpha_fe") - 1, "d_alpha_fe_energy": _ratio(a, b, "alpha_fe_energy") - 1,
               "d_kappa_fe": dk, "kappa_fe_spread_width": width,
               "stderr_ratio": _ratio(a, b, "alpha_fe_stderr"),
               "energy_stderr_ratio": _ratio(a, b, "alpha_fe_energy_stderr"),
               "points_this": len(a["branch"]), "points_other": len(b["branch"])}
        rows.append(row)
        print(f"{name:14s} {row['cpu_this']:8.1f} {row['cpu_other']:7.1f} {row['cpu_ratio']:6.3f} "
              f"{row['wall_this']:9.1f} {row['wall_other']:7.1f} {row['wall_ratio']:6.3f} "
              f"{row['d_alpha_fe']:+10.2e} {row['d_alpha_fe_energy']:+10.2e} {dk:+9.1e} / {width:7.1e} "
              f"{row['stderr_ratio']:6.3f} {row['energy_stderr_ratio']:6.3f}")
    return rows


def _sweep_table(tree: Path, workers: int) -> tuple[float, float, "object", dict]:
    import pandas as pd

    with tempfile.TemporaryDirectory() as tmp:
        cpu, wall, summary = _run(tree, ["sweep", "--spec", SWEEP_SPEC, "--workers", str(workers), "--out", tmp,
                                         "--json"])
        return cpu, wall, pd.read_csv(summary["table"], comment="#"), summary


def _sweep(trees: dict, workers: int, against: str) -> dict:
    import pandas as pd

    cpu, wall, table, summary = _sweep_table(trees["this"], workers)
    print(f"sweep, this tree: {wall:.0f} s wall on {workers} workers ({cpu:.0f} s CPU of the command itself), "
          f"{summary['tasks']} tasks, {summary['failed']} failed")
    out = {"wall_this": wall, "workers": workers, "tasks": summary["tasks"], "failed": summary["failed"]}
    if against == "other":
        _, wall_o, ref, _ = _sweep_table(trees["other"], workers)
        print(f"sweep, other tree: {wall_o:.0f} s wall; ratio {wall / wall_o:.3f}")
        out |= {"wall_other": wall_o, "wall_ratio": wall / wall_o, "against": "the other tree's sweep"}
    else:
        ref = pd.read_csv(against, comment="#")
        out |= {"against": Path(against).resolve().relative_to(HERE).as_posix()
                if Path(against).resolve().is_relative_to(HERE) else Path(against).name}
    a, b = (t.set_index(["support", "L"]).sort_index() for t in (table, ref))
    worst = {}
    for key in SWEEP_KEYS:
        d = (a[key] / b[key] - 1).abs() if key != "eps_c_fe_energy" else (a[key] - b[key]).abs()
        worst[key] = {"largest": float(d.max()), "at": list(d.idxmax())}
        kind = "relative" if key != "eps_c_fe_energy" else "absolute"
        print(f"  {key}: largest {kind} change {d.max():.2e} at {d.idxmax()}")
    out["largest_change"] = worst
    out["task_cpu_seconds"] = float(table["task_cpu_seconds"].sum()) if "task_cpu_seconds" in table else None
    return out


def _shown(arg: str) -> str:
    """A path argument as provenance names it: relative to the repository, else its name."""
    p = Path(arg)
    if "/" not in arg or arg.startswith("-"):
        return arg
    p = p.resolve()
    return p.relative_to(HERE).as_posix() if p.is_relative_to(HERE) else p.name


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("other", type=Path, help="the other tree (a checkout of another commit)")
    ap.add_argument("--quick", action="store_true", help="coarse meshes (a check of the script)")
    ap.add_argument("--theory", action="store_true", help="first the theory commands (theory_speed.py)")
    ap.add_argument("--sweep", action="store_true", help="also the full Fig. 1c sweep")
    ap.add_argument("--sweep-table", default=str(SWEEP_TABLE),
                    help="the table the sweep is compared with, or 'other' (run it in the other tree)")
    ap.add_argument("--no-branches", action="store_true", help="skip the two branches")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="write the results as JSON with provenance")
    opts = ap.parse_args(argv)
    trees = {"this": HERE, "other": opts.other.resolve()}
    result = {}
    if opts.theory:  # a script of its own, run as one
        subprocess.run([sys.executable, str(HERE / "benchmarks" / "theory_speed.py"), str(trees["other"])],
                       cwd=HERE, check=True)
    if not opts.no_branches:
        result["branches"] = _simulate(trees, opts.quick)
    if opts.sweep:
        result["sweep"] = _sweep(trees, opts.workers, opts.sweep_table)
    if opts.out:
        rev = lambda t: subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=t, capture_output=True,  # noqa: E731
                                       text=True).stdout.strip()
        args = list(argv if argv is not None else sys.argv[1:])
        shown = ["OTHER_TREE" if a == str(opts.other) else _shown(a) for a in args]
        result["provenance"] = {"command": " ".join(["python benchmarks/fe_speed.py", *shown]),
            "this": rev(trees["this"]), "other": rev(trees["other"]), "quick": opts.quick,
            "date": datetime.date.today().isoformat(), "machine": "2 cores, otherwise idle"}
        opts.out.write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

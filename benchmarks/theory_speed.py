"""Wall time of the theory commands, this tree against another, as paired ratios.

Usage::

    python benchmarks/theory_speed.py OTHER_TREE [--runs 5] [--out docs/data/theory_speed.json]

Each command runs as a whole process (``python -m sulcasym ...``, start-up included) with the
package of this checkout and with the one in ``OTHER_TREE`` (a checkout or ``git worktree`` of
another commit), alternately, ``--runs`` times each after one warm-up; it prints the median
wall time of each and the median of the pair-by-pair ratios (this / other). The machine should
be otherwise idle. The commands: ``--help``, ``alpha`` for
200 periods with and without ``--json`` (and with ``--next-order``), ``wavelength`` for the
sliding and bonded slabs (the free slab selects no period) and a substrate, ``phase-diagram``
with its default ratios. A tree that does not know ``--next-order`` (its ``--json`` computed
the next order) runs that command without it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
PERIODS = [f"{0.5 + 3.7 * i / 199:.4f}" for i in range(200)]
COMMANDS = {
    "--help": ["--help"],
    "alpha, 200 periods": ["alpha", "--support", "sliding", "--L", *PERIODS],
    "alpha --json, 200 periods": ["alpha", "--support", "sliding", "--L", *PERIODS, "--json"],
    "alpha --json --next-order, 200": ["alpha", "--support", "sliding", "--L", *PERIODS, "--json",
                                       "--next-order"],
    "wavelength sliding": ["wavelength", "--support", "sliding"],
    "wavelength bonded": ["wavelength", "--support", "bonded"],
    "wavelength substrate R = 2": ["wavelength", "--support", "substrate", "--substrate-modulus", "2"],
    "phase-diagram": ["phase-diagram"],
}


def _once(tree: Path, args: list[str]) -> float:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "sulcasym", *args], cwd=tree, env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if out.returncode == 2 and "--next-order" in args:  # a tree whose --json has the next order
        return _once(tree, [a for a in args if a != "--next-order"])
    if out.returncode != 0:
        raise SystemExit(f"{tree}: sulcasym {' '.join(args[:3])} ... exited {out.returncode}: "
                         f"{out.stderr.strip()[-300:]}")
    return dt


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("other", type=Path, help="the other tree (a checkout of another commit)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", type=Path, default=None, help="also write the table as JSON (with provenance)")
    opts = ap.parse_args(argv)
    other = opts.other.resolve()
    print(f"{'command':34s} {'this (s)':>9s} {'other (s)':>9s} {'ratio':>7s}")
    rows = []
    for name, args in COMMANDS.items():
        _once(HERE, args), _once(other, args)  # warm-up: the file cache, the .pyc files
        a, b = [], []
        for _ in range(opts.runs):
            a.append(_once(HERE, args))
            b.append(_once(other, args))
        ratios = [x / y for x, y in zip(a, b)]
        rows.append({"command": name, "this_s": statistics.median(a), "other_s": statistics.median(b),
                     "ratio": statistics.median(ratios), "this_range": [min(a), max(a)]})
        print(f"{name:34s} {statistics.median(a):9.3f} {statistics.median(b):9.3f} "
              f"{statistics.median(ratios):7.3f}")
    if opts.out:
        import json
        import platform

        import sulcasym

        opts.out.write_text(json.dumps({
            "rows": rows, "runs": opts.runs, "cores": os.cpu_count(),
            "python": platform.python_version(),
            "provenance": {"command": f"python benchmarks/theory_speed.py OTHER_TREE --runs {opts.runs} "
                                      f"--out {opts.out.name}", "version": sulcasym.__version__,
                           "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                           "other_tree": "the commit before the theory-speed changes"}}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

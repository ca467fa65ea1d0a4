"""An interrupted ``sulcasym simulate --quick`` leaves a partial branch that loads.

Starts ``sulcasym simulate --support sliding --L 2 --quick --out DIR`` in a fresh process,
waits until ``DIR/branch.csv`` holds ``--points`` branch points, sends SIGINT (Ctrl-C), and
reports the exit status, the stderr line, and what :func:`sulcasym.fe.run_files.load_run` reads
back (status, number of points, each point's ``h`` and ``eps``). A stale ``result.json`` from
an earlier run is planted in ``DIR`` first, to show that it is replaced at the start.

Run: ``python benchmarks/interrupted_simulate.py [--points 3] [--out DIR]`` (about a minute
on an idle 2-core machine: the first point comes after nucleation and transfer, ~30 s).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

def _default_sigint():
    """In the child: Ctrl-C acts (a shell starts background jobs with SIGINT ignored, and
    Python then installs no KeyboardInterrupt handler)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


ENV = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=3)
    ap.add_argument("--out", default=None)
    ap.add_argument("--timeout", type=float, default=900.0)
    a = ap.parse_args(argv)
    out = Path(a.out or tempfile.mkdtemp(prefix="sulcasym-interrupt-"))
    out.mkdir(parents=True, exist_ok=True)
    (out / "result.json").write_text(json.dumps({"status": "complete", "stale": True, "branch": []}))
    cmd = [sys.executable, "-m", "sulcasym", "simulate", "--support", "sliding", "--L", "2",
           "--quick", "--out", str(out)]
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
                         preexec_fn=_default_sigint)
    csv = out / "branch.csv"
    while time.perf_counter() - t0 < a.timeout and p.poll() is None:
        if csv.exists() and len(csv.read_text().splitlines()) - 1 >= a.points:
            break
        time.sleep(0.5)
    t_int = time.perf_counter() - t0
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=600)
    lines = [ln for ln in err.splitlines() if not ln.startswith("[simulate")]
    from sulcasym.fe.run_files import load_run

    run = load_run(out)
    print(f"SIGINT after {t_int:.1f} s; exit status {p.returncode}; stderr: {lines}")
    print(f"load_run: status = {run['status']!r}, stale marker present: {'stale' in run}, "
          f"{len(run['branch'])} branch points, sulcasym_version = {run.get('sulcasym_version')}")
    for q in run["branch"]:
        print(f"  h = {q['h']:.5f}  eps = {q['eps']:.6f}  energy_per_period = {q['energy_per_period']:.3e}")
    ok = (p.returncode == 130 and len(lines) == 1 and run["status"] == "interrupted"
          and len(run["branch"]) >= a.points and "stale" not in run)
    print("OK" if ok else "NOT OK")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""A film grown on an unstressed substrate: the nonlinear FE against the theory.

Scaling: lengths by the grown film's thickness; ``R = mu_substrate / mu_film``; the substrate a
layer of depth ``D`` on a rigid base; ``L`` the grown film's reference period.

Runs ``sulcasym simulate --support substrate --loading growth`` (full resolution) for the cases
of the validation page: on the crease side ``R = 2`` and ``R = 10`` at ``L = 2`` (the branch,
``alpha_fe`` against ``alpha`` of the grown film), on the wrinkle side ``R = 0.5`` at its
critical wrinkling period on ``D = 3`` (the flat film's first instability by the FE against
the wrinkling theory). Each record is the command's JSON with its provenance
(command, version, date, commit) and the inner constants named by their repository path.

Run: ``python validation/growth_fe.py --out docs/data/growth_fe`` (about 2 minutes on an idle
core).
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import io
import json
import subprocess
from pathlib import Path

from provenance import REPO, command, repo_path
from sulcasym import __version__
from sulcasym.cli import main as sulcasym_main

D = 3.0
#: (name, R, L): L = None is the critical wrinkling period of the grown film on D = 3.
CASES = (("R2_L2", 2.0, 2.0), ("R10_L2", 10.0, 2.0), ("R0.5_Lw", 0.5, None))


def wrinkle_period(R: float) -> float:
    """The period of the grown film's first wrinkle on the substrate of depth ``D``, to 1e-3."""
    from outer.problem import Problem
    from outer.substrate import Substrate

    return round(Problem(Substrate(R, D), loading="growth").critical_wrinkling().L, 3)


def run(R: float, L: float, out: Path) -> dict:
    """``sulcasym simulate ... --json`` in this process: its record."""
    argv = ["simulate", "--support", "substrate", "--substrate-modulus", f"{R:g}", "--substrate-depth",
            f"{D:g}", "--loading", "growth", "--L", f"{L:g}", "--out", str(out), "--json"]
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = sulcasym_main(argv)
    if code != 0:
        raise SystemExit(f"sulcasym {' '.join(argv)} exited {code}")
    record = json.loads(buf.getvalue())
    record["constants_source"] = repo_path(record["constants_source"])
    record.get("input", {})["out"] = "DIR"  # a temporary folder (the command's --out)
    record["provenance"] = {
        "command": "sulcasym " + " ".join(argv[:-3] + ["--out", "DIR", "--json"]),
        "made_by": command(__file__), "version": __version__,
        "date": datetime.date.today().isoformat(),
        "commit": subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True,
                                 text=True).stdout.strip()}
    return record


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="folder of the records (one JSON per case)")
    ap.add_argument("--cases", nargs="*", default=None, help="names of the cases to run (default: all)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name, R, L in CASES:
        if args.cases and name not in args.cases:
            continue
        L = wrinkle_period(R) if L is None else L
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            rec = run(R, L, Path(tmp) / name)
        (args.out / f"{name}.json").write_text(json.dumps(rec, indent=1))
        what = (f"alpha_fe (energy) = {rec['alpha_fe_energy']:.4f}, theory {rec['alpha_theory']:.4f}"
                if rec["first_instability"] == "crease" else
                f"wrinkles at eps = {rec['flat_instability_fe']:.6f}, theory {rec['wrinkling_theory']:.6f}")
        print(f"{name}: R = {R:g}, L = {L:g}: {rec['first_instability']} first; {what}")

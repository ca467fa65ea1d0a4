"""Every number the package prints, before and after a change: run and compare.

Usage::

    python benchmarks/same_numbers.py run DIR [--no-simulate]   # write DIR/*.json
    python benchmarks/same_numbers.py compare OLD NEW            # report the differences

``run`` calls the command line (``python -m sulcasym``) exactly as a user would:
``wavelength`` (sliding, bonded, a film on a substrate of ``R = 2``), ``alpha`` (sliding at L =
0.5, 1, 2, 3, 4.29, 8; free with both faces at L = 1, 2.4; the film on a layer ``D = 3`` at L =
1, 2, 4), ``phase-diagram`` (R = 0.5, 2, 10), ``inner`` (the cached constants) and ``simulate --support sliding
--L 2 --quick --json`` (about 1-2 minutes on 2 cores; its plots and VTU go to ``DIR/sim_quick``).

``compare`` walks the two JSON trees: the theory outputs (``wavelength_*``, ``alpha_*``,
``inner``) must be identical to the last digit, the simulated branch (``sim_quick``) within an
absolute/relative ``1e-10``. Keys that say where or when a run happened (``constants_source``,
``seconds``, paths) are skipped; keys present on one side only are listed apart (a change of
the JSON schema, not of a number). Prints the largest difference of each file and exits 1 if a
tolerance is exceeded.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

THEORY = {
    "wavelength_sliding": ["wavelength", "--support", "sliding", "--json"],
    "wavelength_bonded": ["wavelength", "--support", "bonded", "--json"],
    "alpha_sliding": ["alpha", "--support", "sliding", "--L", "0.5", "1", "2", "3", "4.29", "8", "--json", "--next-order"],
    "alpha_free": ["alpha", "--support", "free", "--faces", "both", "--L", "1", "2.4", "--json", "--next-order"],
    "inner": ["inner", "--json"],
    "wavelength_substrate": ["wavelength", "--support", "substrate", "--substrate-modulus", "2", "--json"],
    "alpha_substrate": ["alpha", "--support", "substrate", "--substrate-modulus", "2", "--substrate-depth", "3",
                        "--L", "1", "2", "4", "--json", "--next-order"],
    "phase_diagram": ["phase-diagram", "--ratios", "0.5", "2", "10", "--json"],
}
SIMULATE = ["simulate", "--support", "sliding", "--L", "2", "--quick", "--json"]
# where and when a run happened, not what it computed
SKIP = {"constants_source", "seconds", "out", "files", "path", "date", "machine", "versions", "git_commit"}
BRANCH_TOL = 1e-10  # the acceptance bound: the same branch to 1e-10


def _cli(args: list[str]) -> dict:
    out = subprocess.run([sys.executable, "-m", "sulcasym", *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def run(directory: Path, simulate: bool = True) -> None:
    directory.mkdir(parents=True, exist_ok=True)
    for name, args in THEORY.items():
        (directory / f"{name}.json").write_text(json.dumps(_cli(args), indent=2) + "\n")
        print(f"wrote {directory / name}.json")
    if simulate:
        data = _cli(SIMULATE + ["--out", str(directory / "sim_quick")])
        (directory / "sim_quick.json").write_text(json.dumps(data, indent=2) + "\n")
        print(f"wrote {directory / 'sim_quick'}.json")


def _diff(a, b, path: str, out: list, keys: list) -> None:
    """Append ``(abs diff, rel diff, path)`` for every number; structural changes are inf."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP:
                continue
            if k not in a or k not in b:  # a change of the schema, not of a number: listed apart
                keys.append(f"{'+' if k in b else '-'}{path}.{k}")
                continue
            _diff(a[k], b[k], f"{path}.{k}", out, keys)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((math.inf, math.inf, f"{path} (length {len(a)} vs {len(b)})"))
        for i, (x, y) in enumerate(zip(a, b)):
            _diff(x, y, f"{path}[{i}]", out, keys)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)):
            out.append((0.0, 0.0, path))
        else:
            d = abs(a - b)
            out.append((d, d / max(abs(a), abs(b)), path))
    elif a != b:
        out.append((math.inf, math.inf, f"{path} ({a!r} vs {b!r})"))


def compare(old: Path, new: Path) -> int:
    failed = 0
    for name in list(THEORY) + ["sim_quick"]:
        fa, fb = old / f"{name}.json", new / f"{name}.json"
        if not (fa.is_file() and fb.is_file()):
            print(f"{name:20s} missing in {'old' if not fa.is_file() else 'new'}")
            failed += name != "sim_quick"
            continue
        rows: list = []
        keys: list = []
        _diff(json.loads(fa.read_text()), json.loads(fb.read_text()), name, rows, keys)
        worst_abs = max(rows, key=lambda r: r[0])
        worst_rel = max(rows, key=lambda r: r[1])
        if name == "sim_quick":  # a branch within 1e-10, absolute or relative
            bad = [r for r in rows if min(r[0], r[1]) > BRANCH_TOL]
        else:  # theory numbers identical
            bad = [r for r in rows if r[0] != 0.0]
        verdict = "ok" if not bad else f"DIFFERS ({len(bad)} numbers, e.g. {bad[0][2]})"
        print(f"{name:20s} {len(rows):5d} numbers  max abs {worst_abs[0]:.3e} ({worst_abs[2]})  "
              f"max rel {worst_rel[1]:.3e}  {verdict}")
        if keys:
            print(f"{'':20s} keys added (+) or removed (-), not compared: {', '.join(sorted(set(keys)))}")
        failed += bool(bad)
    return 1 if failed else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("directory", type=Path)
    r.add_argument("--no-simulate", action="store_true", help="only the theory commands (seconds)")
    c = sub.add_parser("compare")
    c.add_argument("old", type=Path)
    c.add_argument("new", type=Path)
    a = ap.parse_args(argv)
    if a.cmd == "run":
        run(a.directory, simulate=not a.no_simulate)
        return 0
    return compare(a.old, a.new)


if __name__ == "__main__":
    sys.exit(main())

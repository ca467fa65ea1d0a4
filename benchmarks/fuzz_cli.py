"""Run the CLI fuzzer of ``tests/cli/test_fuzz.py`` and write its record for the docs.

Usage::

    python benchmarks/fuzz_cli.py [--examples 3000] [--out docs/data/fuzz_cli.json]

Generates ``--examples`` argument vectors over all commands (the test module's strategy, FE
commands with ``--dry-run``), checks each with the test module's :func:`check`, also runs its
regression cases, and writes a JSON record: examples run and their outcome by command and exit
status, the longest run, the regression cases with their reasons, and the provenance (command,
version, date). ``docs/robustness.md`` shows its tables (``docs/_ext/data_sources.py``).
Exits 1 if a vector breaks a property (the first one is printed). Takes 2-5 minutes for 3000
examples on one core.
"""

from __future__ import annotations

import argparse
import collections
import datetime as dt
import importlib.util
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _fuzz_module():
    spec = importlib.util.spec_from_file_location("test_fuzz", ROOT / "tests" / "cli" / "test_fuzz.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=int, default=3000)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "data" / "fuzz_cli.json")
    opts = ap.parse_args(argv)
    from hypothesis import HealthCheck, given, settings

    import sulcasym

    fz = _fuzz_module()
    outcomes = collections.Counter()
    slowest = (0.0, [])
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)

        @settings(max_examples=opts.examples, deadline=None, database=None,
                  suppress_health_check=list(HealthCheck))
        @given(fz._argv(root))
        def prop(args):
            nonlocal slowest
            status, *_, seconds = fz.run_cli(args)
            outcomes[(args[0], status)] += 1
            if seconds > slowest[0]:
                slowest = (seconds, [a.replace(tmp, "TMP") for a in args])
            fz.check(args)

        try:
            prop()
        except AssertionError as exc:
            print(f"a property failed: {exc}", file=sys.stderr)
            return 1
        f = root / "a_file.txt"
        f.write_text("x")
        for args, status, _ in fz.REGRESSIONS:
            args = [a.format(d=tmp, f=str(f)) for a in args]
            fz.check(args)
            if fz.run_cli(args)[0] != status:
                print(f"regression case {args[:6]} no longer exits {status}", file=sys.stderr)
                return 1
    commands = sorted({c for c, _ in outcomes})
    record = {
        "examples": sum(outcomes.values()),
        "seconds": round(time.perf_counter() - t0, 1),
        "outcomes": {c: {str(s): n for (cc, s), n in sorted(outcomes.items()) if cc == c} for c in commands},
        "slowest": {"seconds": round(slowest[0], 2), "argv": slowest[1]},
        "properties": [line.strip("- ").strip() for line in fz.__doc__.split("For every vector:")[1]
                       .split("The quick profile")[0].strip().split("\n- ")],
        "regressions": [{"argv": [a.replace("{d}", "TMP").replace("{f}", "TMP/a_file.txt") for a in args]
                         if len(args) < 30 else args[:5] + [f"... ({len(args)} words)"],
                         "status": status, "reason": reason} for args, status, reason in fz.REGRESSIONS],
        "provenance": {"command": f"python benchmarks/fuzz_cli.py --examples {opts.examples}",
                       "version": sulcasym.__version__,
                       "date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")},
    }
    opts.out.write_text(json.dumps(record, indent=1) + "\n")
    print(f"{record['examples']} examples, no property broken, {len(fz.REGRESSIONS)} regression cases; "
          f"wrote {opts.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

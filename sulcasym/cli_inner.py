"""``sulcasym inner``: print (or recompute) the cached inner constants eps_c, a, b."""

from __future__ import annotations

import argparse

from .cli_common import emit_json


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--recompute", action="store_true",
                        help="run the inner nonlinear FE and rewrite the package's data file")
    parser.add_argument("--quick", action="store_true",
                        help="with --recompute: coarse meshes (minutes), written elsewhere")
    parser.add_argument("--out", default=None,
                        help="with --recompute: file to write (default: the package cache, or "
                             "a temporary file for --quick)")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    from inner import cache  # heavy imports only for this command

    if args.recompute:
        data = cache.recompute(quick=args.quick, path=args.out)
    else:
        data = cache.load()
    if args.json:
        emit_json(data)
    else:
        unc = data.get("uncertainty", {})
        for key in ("eps_c", "a", "b", "tip_pressure_log_coefficient"):
            if key in data:
                print(f"{key:>30} = {data[key]:.6g}  +- {unc.get(key, float('nan')):.2g}")
    return 0

"""``sulcasym inner``: print (or recompute) the cached inner constants eps_c, a, b and the
higher terms' kappa3, lambda4."""

from __future__ import annotations

import argparse
import sys

from outer.errors import ParameterError
from outer.validate import check_output_file

from .common import add_dry_run, emit_json

NAME = "inner"
HELP = "the inner constants eps_c, a, b, kappa3, lambda4 (cached; --recompute)"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--recompute", action="store_true",
                        help="run the inner nonlinear FE and write the constants (full: six to ten "
                             "minutes)")
    parser.add_argument("--quick", action="store_true",
                        help="with --recompute: coarse meshes (about 1-2 minutes), written to a new "
                             "file in the system's temporary folder unless --out is given")
    parser.add_argument("--out", default=None, metavar="FILE.json",
                        help="with --recompute: file to write (default: the package cache; for "
                             "--quick a temporary file); without: the cache file to print")
    parser.add_argument("--json", action="store_true", help="print JSON")
    add_dry_run(parser, "finite elements")


def run(args) -> int:
    from inner import cache

    if args.dry_run and not args.recompute:
        raise ParameterError("--dry-run applies with --recompute (without it nothing is run)",
                             parameter="dry_run")
    if args.recompute:
        out = check_output_file(cache.output_path(args.quick, args.out), "out", suffixes={"json"})
        if args.dry_run:
            from inner.sulcus.inner_constants import FULL, QUICK

            settings = QUICK if args.quick else FULL
            plan = {"dry_run": True, "mode": "quick" if args.quick else "full", "out": str(out),
                    "meshes": [list(m) for m in settings.meshes],
                    "depths": list(settings.depths),
                    "far_field_branches": {"degree3": 2 * len(settings.higher_order.degree3_amplitudes),
                                           "degree4": 2 * len(settings.higher_order.degree4_amplitudes)}}
            if args.json:
                emit_json(plan, args)
            else:
                print(f"would recompute the inner constants ({plan['mode']} mode): "
                      f"{len(plan['meshes'])} meshes x {len(plan['depths'])} tip depths, and "
                      f"{plan['far_field_branches']['degree3']} + {plan['far_field_branches']['degree4']} "
                      f"branches in degree-3 and degree-4 far fields; into {out}")
            return 0
        data = cache.recompute(quick=args.quick, path=out)
        print(f"sulcasym inner: wrote {out}", file=sys.stderr)
    else:
        if args.quick:
            raise ParameterError("--quick only applies with --recompute", parameter="quick")
        data = cache.load(args.out)
    if args.json:
        emit_json(data, args)
    else:
        unc = data.get("uncertainty", {})
        for key in ("eps_c", "a", "b", "tip_pressure_log_coefficient", "kappa3", "lambda4"):
            if key in data:
                print(f"{key:>30} = {data[key]:.6g}  +- {unc.get(key, float('nan')):.2g}")
    return 0

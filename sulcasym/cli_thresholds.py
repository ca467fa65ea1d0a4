"""``sulcasym thresholds``: Biot's strain and the buckling strain of a flat slab of period L."""

from __future__ import annotations

import argparse

from outer.biot import eps_biot
from outer.modes import Slab
from outer.thresholds import buckling_strain

from .cli_common import PERIOD_RANGE, add_support, emit_json, period

NAME = "thresholds"
HELP = "linear thresholds: Biot's strain and slab buckling"
N_HARMONICS = 8


def add_args(parser: argparse.ArgumentParser) -> None:
    add_support(parser)
    parser.add_argument("--L", type=period, required=True,
                        help=f"reference period in slab thicknesses, {PERIOD_RANGE}")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    eb = eps_biot()
    t = buckling_strain(Slab(bottom=args.support), args.L, n_max=N_HARMONICS)
    data = {
        "support": args.support,
        "L": args.L,
        "eps_biot": eb,
        "buckling_strain": None if t is None else t.eps,
        "buckling_mode": None if t is None else {"k": t.k, "family": t.family},
        "searched": {"eps_max": eb, "harmonics": N_HARMONICS},
    }
    if args.json:
        emit_json(data, args)
        return 0
    print(f"Biot's surface instability of the half-space: eps_B = {eb:.10f}")
    if t is None:
        print(f"{args.support} slab, L = {args.L:g}: no linear instability below eps_B "
              f"(harmonics k = 2 pi n / L, n <= {N_HARMONICS})")
    else:
        print(f"{args.support} slab, L = {args.L:g}: {t.family} buckling at eps = {t.eps:.10f} "
              f"(k = {t.k:.6g})")
    return 0

"""``sulcasym thresholds``: Biot's strain and the buckling (or wrinkling) strain of a flat layer
of period L."""

from __future__ import annotations

import argparse

from .common import PERIOD_RANGE, add_problem, emit_json, period, problem_from_args

NAME = "thresholds"
HELP = "linear thresholds: Biot's strain and the buckling of the flat layer"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_problem(parser, faces=False)
    parser.add_argument("--L", type=period, required=True,
                        help=f"reference period in thicknesses, {PERIOD_RANGE}")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args) -> int:
    from ..theory.thresholds import N_HARMONICS, linear_thresholds

    problem = problem_from_args(args, stiffening=True)
    t = linear_thresholds(args.L, problem.support, N_HARMONICS, problem.loading, problem.material)
    if args.json:
        emit_json(t.to_json(), args)
        return 0
    if not problem.neo_hookean:
        _print_stiffening(t, problem, args.L)
        return 0
    what = problem.describe().split(",")[0]

    def g(eps):  # a grown film's strain with its growth ratio
        return f" (g = {1 / (1 - eps):.8f})" if problem.growth else ""

    print(f"Biot's surface instability of the half-space: eps_B = {t.eps_biot:.10f}{g(t.eps_biot)}")
    b = t.buckling
    if b is None:
        print(f"{what}, L = {args.L:g}: no linear instability below eps_B (harmonics k = 2 pi n "
              f"/ L, n <= {N_HARMONICS})")
    else:
        kind = "wrinkles" if b.family == "wrinkling" else f"{b.family} buckling"
        print(f"{what}, L = {args.L:g}: {kind} at eps = {b.eps:.10f}{g(b.eps)} (k = {b.k:.6g})")
    where = (f"eps = {t.lowest_eps:.10f}{g(t.lowest_eps)} at L = {t.lowest_L:.6g}" if t.lowest_L is not None
             else f"eps = {t.lowest_eps:.10g}{g(t.lowest_eps)}")
    print(f"lowest over all periods: {where} ({t.lowest_note})")
    return 0


def _print_stiffening(t, problem, L) -> None:
    """The text report of a strain-stiffening slab (:class:`StiffeningThresholds`)."""
    what = f"Gent solid, Jm = {problem.material.Jm:g}"
    if t.eps_biot is None:
        print(f"{what}: no surface instability below lock-up ({t.reason})")
    else:
        again = (f"; stable again from eps = {t.eps_restable:.10f}" if t.eps_restable is not None
                 else "; unstable up to lock-up")
        print(f"{what}: Biot's surface instability of the half-space at eps_B = {t.eps_biot:.10f}{again}")
    print(f"lock-up of the compression at eps = {t.eps_lockup:.10f}")
    slab = problem.describe().split(",")[0]
    below = "eps_B" if t.searched_to == "eps_B" else "lock-up"
    b = t.buckling
    if b is None:
        print(f"{slab}, L = {L:g}: no linear instability below {below} (harmonics k = 2 pi n / L, "
              f"n <= {t.harmonics})")
    else:
        again = (f"; stable again from eps = {t.buckling_restable:.10f}" if t.buckling_restable is not None
                 else "; unstable up to lock-up")
        print(f"{slab}, L = {L:g}: {b.family} buckling at eps = {b.eps:.10f} (k = {b.k:.6g}){again}")
    if t.lowest_eps is None:
        print(f"lowest over all periods: none ({t.lowest_note})")
    else:
        print(f"lowest over all periods: eps = {t.lowest_eps:.10g} ({t.lowest_note})")

"""``sulcasym phase-diagram``: creases or wrinkles first, against the substrate modulus ratio."""

from __future__ import annotations

import argparse

from outer.errors import ParameterError
from outer.substrate import Substrate

from .cli_common import emit_json
from .constants import load_cached_constants
from .phase_diagram import DEFAULT_RATIOS, phase_diagram

__all__ = ["add_args", "run", "substrate_depth", "substrate_modulus"]


NAME = "phase-diagram"
HELP = "film on a substrate: creases or wrinkles first, against R"


def substrate_depth(text: str) -> float:
    """argparse type: a substrate depth ``0 < D < inf``."""
    try:
        return Substrate(1.0, text).depth
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def substrate_modulus(text: str) -> float:
    """argparse type: a modulus ratio ``0 < R < inf``."""
    try:
        return Substrate(text).modulus
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--substrate-depth", type=substrate_depth, default=None,
                        help="depth D of a substrate layer on a rigid base (film thicknesses);"
                             " default: a half-space substrate")
    parser.add_argument("--ratios", type=substrate_modulus, nargs="+", default=None,
                        help="modulus ratios R = mu_substrate / mu_film (default: 25 from "
                             "0.05 to 20, log-spaced)")
    parser.add_argument("--out", default=None, help="write the figure (.png, .pdf, .svg)")
    parser.add_argument("--json", action="store_true", help="print JSON")


def _fmt(v, spec):
    return "-" if v is None else format(v, spec)


def run(args) -> int:
    c = load_cached_constants()
    ratios = DEFAULT_RATIOS if args.ratios is None else args.ratios
    d = phase_diagram(ratios, args.substrate_depth, c)
    if args.out:
        from .phase_plot import plot_phase_diagram  # matplotlib only when plotting

        fig = plot_phase_diagram(d)
        fig.savefig(args.out, dpi=200, bbox_inches="tight")
    if args.json:
        emit_json(d.to_json(), args)
        return 0
    where = ("a half-space" if d.depth is None else
             f"a layer of depth D = {d.depth:g} on a rigid base")
    print(f"Film on {where}; eps_c = {c.eps_c:.6f}, a = {c.a:.6f}. Wrinkles come first for "
          f"R < R* = {d.R_star:.6f}.")
    print(f"{'R':>9} {'first':>8} {'strain':>9} {'alpha':>9} {'L*':>8}  nature")
    for r in d.rows:
        note = {"pole": " (alpha pole at L*)", "range": " (L* at range edge)",
                "stability": " (L* at stability edge)"}.get(r.selection, "")
        print(f"{r.R:9.4g} {r.first_instability:>8} {r.strain:9.5f} {_fmt(r.alpha, '9.4f')} "
              f"{r.L_star:8.4f}  {r.nature}{note}")
    if args.out:
        print(f"wrote {args.out}")
    return 0

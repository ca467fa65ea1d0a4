"""``sulcasym phase-diagram``: creases or wrinkles first, against the substrate modulus ratio."""

from __future__ import annotations

import argparse

from outer.validate import D_MAX, D_MIN, R_MAX, R_MIN, check_output_file

from .common import (add_constants, add_loading, constants_from, emit_json, growth_text, modulus_ratio,
                     substrate_depth)

__all__ = ["add_args", "run"]


NAME = "phase-diagram"
HELP = "film on a substrate: creases or wrinkles first, against R"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--substrate-depth", type=substrate_depth, default=None, metavar="D",
                        help=f"depth of a substrate layer on a rigid base, {D_MIN:g} <= D <= {D_MAX:g} "
                             "film thicknesses (default: a half-space substrate)")
    parser.add_argument("--ratios", type=modulus_ratio, nargs="+", default=None, metavar="R",
                        help=f"modulus ratios R = mu_substrate / mu_film, {R_MIN:g} <= R <= {R_MAX:g} "
                             "(default: 25 from 0.05 to 20, log-spaced)")
    parser.add_argument("--out", default=None, metavar="FILE",
                        help="write the figure (.png, .pdf, .svg; its folder must exist)")
    add_loading(parser)
    add_constants(parser)
    parser.add_argument("--json", action="store_true", help="print JSON")


def _fmt(v, spec):
    return format("-", f">{spec.split('.')[0]}") if v is None else format(v, spec)


def run(args) -> int:
    from ..theory.phase_diagram import DEFAULT_RATIOS, phase_diagram

    if args.out:
        check_output_file(args.out, "out", suffixes={"png", "pdf", "svg"})
    c = constants_from(args)
    ratios = DEFAULT_RATIOS if args.ratios is None else args.ratios
    d = phase_diagram(ratios, args.substrate_depth, c, args.loading)
    if args.out:
        from ..plotting.phase import plot_phase_diagram  # matplotlib only when plotting

        fig = plot_phase_diagram(d)
        fig.savefig(args.out, dpi=200, bbox_inches="tight")
    if args.json:
        emit_json(d.to_json(), args)
        return 0
    where = ("half-space" if d.depth is None else
             f"layer of depth D = {d.depth:g} on a rigid base")
    first = (f"Wrinkles come first for R < R* = {d.R_star:.6f}." if d.R_star is not None
             else d.R_star_note)
    grown = "Film grown on an unstressed" if d.loading == "growth" else "Film on a"
    print(f"{grown} {where}; eps_c = {c.eps_c:.6f}{growth_text(d.loading == 'growth', c.eps_c)}, "
          f"a = {c.a:.6f}. {first}")
    growth = d.loading == "growth"
    print("L_w: the period of the flat film's first wrinkle (its lowest wrinkling strain; above R* that "
          "strain lies above eps_c); alpha, L*, nature: the creases at eps_c (where wrinkles come first, "
          "those of cells short enough to stay flat to eps_c); L* is the selected period, or, where the "
          "nature is indeterminate, the pole of alpha, at which the next order decides "
          "(sulcasym alpha --L ... --json --next-order)")
    print(f"{'R':>9} {'first':>8} {'strain':>9}" + (f" {'g':>7}" if growth else "")
          + f" {'L_w':>8} {'alpha':>9} {'L*':>8}  nature")
    for r in d.rows:
        note = {"pole": " (alpha pole at L*)", "range": " (L* at range edge)",
                "stability": " (L* at stability edge)"}.get(r.selection, "")
        g = f" {1 / (1 - r.strain):7.4f}" if growth else ""
        print(f"{r.R:9.4g} {r.first_instability:>8} {r.strain:9.5f}{g} {_fmt(r.L_wrinkle, '8.4f')} "
              f"{_fmt(r.alpha, '9.4f')} {r.L_star:8.4f}  {r.nature}{note}")
    for R, why in d.refused:
        print(f"{R:9.4g}  refused: {why}")
    if args.out:
        print(f"wrote {args.out}")
    return 0

"""``sulcasym alpha``, ``sulcasym wavelength`` and ``sulcasym plot`` (matching theory)."""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from .cli_common import add_faces, add_support, emit_json, period
from .constants import load_cached_constants
from .theory import alpha_curve, select_wavelength

__all__ = ["Alpha", "Wavelength", "Plot"]


def _faces(faces: str) -> str:
    return "one face" if faces == "one" else "both faces"


def _constants_json(c) -> dict:
    return {"eps_c": c.eps_c, "a": c.a, "constants_source": c.source}


class Alpha:
    """alpha(L) and Delta E~(L) for the given periods."""

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--L", type=period, nargs="+", required=True,
                            help="one or more reference periods")
        out = parser.add_mutually_exclusive_group()
        out.add_argument("--json", action="store_true", help="print JSON")
        out.add_argument("--csv", action="store_true", help="print CSV (L, alpha, energy)")

    @staticmethod
    def run(args) -> int:
        c = load_cached_constants()
        results = alpha_curve(args.L, args.support, args.faces, c)
        rows = [{"L": r.pattern.L, "alpha": r.alpha, "reduced_energy": r.reduced_energy}
                for r in results]
        if args.json:  # next order (sulcasym.next_order): kappa, kappa_E, e_1
            for row, r in zip(rows, results):
                n = r.next_order
                row.update(kappa=n.kappa, kappa_energy_route=n.kappa_energy_route,
                           reduced_energy_next_order=n.reduced_energy_coefficient, b=n.b,
                           depth_gauge=n.gauge)
        if args.json:
            emit_json({**_constants_json(c), "support": args.support, "faces": args.faces,
                       "results": rows})
        elif args.csv:
            w = csv.DictWriter(sys.stdout, fieldnames=["L", "alpha", "reduced_energy"])
            w.writeheader()
            for row in rows:
                w.writerow({k: repr(v) for k, v in row.items()})
        else:
            print(f"{args.support} slab, sulci on {_faces(args.faces)}; eps_c = {c.eps_c:.6f},"
                  f" a = {c.a:.6f}")
            print(f"{'L':>10} {'alpha':>14} {'reduced_energy':>16}  nature")
            for r in results:
                print(f"{r.pattern.L:10.5g} {r.alpha:14.6g} {r.reduced_energy:16.6g}  "
                      f"{r.nature}")
        return 0


class Wavelength:
    """The wavelength minimising the reduced energy."""

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--json", action="store_true", help="print JSON")

    @staticmethod
    def run(args) -> int:
        c = load_cached_constants()
        w = select_wavelength(args.support, args.faces, c)
        data = {"support": w.support, "faces": w.faces, "L": w.L, "L_eulerian": w.L_eulerian,
                "alpha": w.alpha, "reduced_energy": w.reduced_energy, **_constants_json(c),
                "search_range": list(w.search_range), "at_boundary": w.at_boundary}
        if args.json:
            emit_json(data)
            return 0
        nature = "supercritical" if w.alpha > 0 else "subcritical"
        edge = " (at the edge of the search range)" if w.at_boundary else ""
        print(f"A {w.support} slab with sulci on {_faces(w.faces)} creases at eps_c = "
              f"{c.eps_c:.4f} with period L = {w.L:.4f} thicknesses{edge} (Eulerian "
              f"{w.L_eulerian:.4f}); the onset is {nature}: h^2 = {w.alpha:.4f} (eps - eps_c),"
              f" reduced energy {w.reduced_energy:.4f} (a = {c.a:.4f}).")
        return 0


class Plot:
    """Figure of alpha(L) (with the reduced-energy inset) or of the reduced energy."""

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        parser.add_argument("what", choices=("alpha", "energy"))
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--out", required=True, help="output file (.png, .pdf, .svg)")
        parser.add_argument("--L-min", type=period, default=0.3)
        parser.add_argument("--L-max", type=period, default=8.0)
        parser.add_argument("--points", type=int, default=200)

    @staticmethod
    def run(args) -> int:
        from .plotting import plot_alpha, plot_energy  # matplotlib only when plotting

        c = load_cached_constants()
        Ls = np.geomspace(args.L_min, args.L_max, args.points)
        results = alpha_curve(Ls, args.support, args.faces, c)
        fig = (plot_alpha if args.what == "alpha" else plot_energy)(results)
        fig.savefig(args.out, dpi=150, bbox_inches="tight")
        print(f"wrote {args.out}")
        return 0

"""``sulcasym alpha``, ``sulcasym wavelength`` and ``sulcasym plot`` (matching theory)."""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from outer.errors import ParameterError
from outer.validate import check_output_file

from .cli_common import (PERIOD_RANGE, add_constants, add_faces, add_support, constants_from,
                         count, emit_json, next_order_json, period)
from .next_order import with_cubic
from .theory import L_RANGE, alpha_curve, longest_stable_period, select_wavelength

__all__ = ["Alpha", "Wavelength", "Plot"]

PLOT_FORMATS = {"png", "pdf", "svg"}


def _faces(faces: str) -> str:
    return "one face" if faces == "one" else "both faces"


def _constants_json(c) -> dict:
    return {"eps_c": c.eps_c, "a": c.a, "constants_source": c.source}


class Alpha:
    """alpha(L) and Delta E~(L) for the given periods."""

    NAME = "alpha"
    HELP = "alpha(L) and the reduced energy of periodic patterns"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--L", type=period, nargs="+", required=True,
                            help=f"one or more reference periods, {PERIOD_RANGE}")
        add_constants(parser)
        out = parser.add_mutually_exclusive_group()
        out.add_argument("--json", action="store_true", help="print JSON")
        out.add_argument("--csv", action="store_true", help="print CSV (L, alpha, energy, nature)")
        parser.add_argument("--higher-order", action="store_true",
                            help="with --json: also the h^4 and h^5 terms' computed parts per L "
                                 "(cubic_energy_coefficient, degree4_amplitude; about 0.4 s per L) and "
                                 "their derived log coefficients (docs/next_order.md)")

    @staticmethod
    def run(args) -> int:
        if args.higher_order and not args.json:
            raise ParameterError("--higher-order adds JSON keys: give it with --json", "higher_order")
        c = constants_from(args)
        results = alpha_curve(args.L, args.support, args.faces, c)
        rows = [{"L": r.pattern.L, "alpha": r.alpha, "reduced_energy": r.reduced_energy,
                 "nature": r.nature} for r in results]
        if args.json:  # next order (sulcasym.next_order): kappa, kappa_E, e_1
            for row, r in zip(rows, results):
                row.update(next_order_json(r.next_order))
                if args.higher_order:
                    n = with_cubic(r.next_order, c)
                    row.update({"cubic_energy_coefficient": n.cubic_energy_coefficient,
                                "degree4_amplitude": n.degree4_amplitude})
        if args.json:
            extra = {}
            if args.higher_order:
                from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient

                extra = {"degree3_log_slope": degree3_log_slope(c.a, c.eps_c),
                         "degree4_log_coefficient": degree4_log_coefficient(c.b, c.eps_c)}
            emit_json({**_constants_json(c), **extra, "support": args.support, "faces": args.faces,
                       "results": rows}, args)
        elif args.csv:
            w = csv.DictWriter(sys.stdout, fieldnames=["L", "alpha", "reduced_energy", "nature"])
            w.writeheader()
            for row in rows:
                w.writerow({k: v if isinstance(v, str) else repr(v) for k, v in row.items()})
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

    NAME = "wavelength"
    HELP = "the wavelength selected at onset (minimum of the reduced energy)"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--L-min", type=period, default=L_RANGE[0],
                            help=f"shortest period searched, {PERIOD_RANGE}")
        parser.add_argument("--L-max", type=period, default=L_RANGE[1],
                            help="longest period searched (cut below the longest stable period "
                                 "of a free slab)")
        add_constants(parser)
        parser.add_argument("--json", action="store_true", help="print JSON")

    @staticmethod
    def run(args) -> int:
        c = constants_from(args)
        w = select_wavelength(args.support, args.faces, c, L_range=(args.L_min, args.L_max))
        nature = "supercritical" if w.alpha > 0 else "subcritical"
        data = {"support": w.support, "faces": w.faces, "L": w.L, "L_eulerian": w.L_eulerian,
                "alpha": w.alpha, "reduced_energy": w.reduced_energy, "nature": nature,
                **_constants_json(c), "search_range": list(w.search_range),
                "at_boundary": w.at_boundary}
        if args.json:
            emit_json(data, args)
            return 0
        edge = " (at the edge of the search range)" if w.at_boundary else ""
        print(f"A {w.support} slab with sulci on {_faces(w.faces)} creases at eps_c = "
              f"{c.eps_c:.4f} with period L = {w.L:.4f} thicknesses{edge} (Eulerian "
              f"{w.L_eulerian:.4f}); the onset is {nature}: h^2 = {w.alpha:.4f} (eps - eps_c),"
              f" reduced energy {w.reduced_energy:.4f} (a = {c.a:.4f}).")
        return 0


class Plot:
    """Figure of alpha(L) (with the reduced-energy inset) or of the reduced energy."""

    NAME = "plot"
    HELP = "plot alpha(L) or the reduced energy"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        parser.add_argument("what", choices=("alpha", "energy"), help="which curve")
        add_support(parser)
        add_faces(parser)
        parser.add_argument("--out", required=True, metavar="FILE",
                            help="output file (.png, .pdf or .svg; its folder must exist)")
        parser.add_argument("--L-min", type=period, default=0.3,
                            help=f"shortest period plotted, {PERIOD_RANGE}")
        parser.add_argument("--L-max", type=period, default=8.0,
                            help="longest period plotted (a free slab: below its longest stable "
                                 "period at eps_c, L < 2.733 with the package's constants)")
        parser.add_argument("--points", type=count("points", 2, 1000, "periods on a log grid"),
                            default=200, help="number of periods, 2 <= points <= 1000")
        add_constants(parser)
        parser.add_argument("--json", action="store_true",
                            help="print JSON (the file written, the poles and the minimum)")

    @staticmethod
    def run(args) -> int:
        out = check_output_file(args.out, "out", suffixes=PLOT_FORMATS)
        if not args.L_min < args.L_max:
            raise ParameterError(f"--L-min = {args.L_min:g} must be below --L-max = {args.L_max:g}",
                                 parameter="L_min")
        c = constants_from(args)
        L_stable = longest_stable_period(args.support, c.eps_c)
        if args.L_max >= L_stable:
            raise ParameterError(
                f"--L-max = {args.L_max:g}: the flat {args.support} slab is linearly unstable at "
                f"eps_c = {c.eps_c:.6f} for L >= {L_stable:.5g}; valid: --L-max < {L_stable:.5g}",
                parameter="L_max")
        from .plotting import energy_minimum, plot_alpha, plot_energy, poles  # matplotlib only here

        Ls = np.geomspace(args.L_min, args.L_max, args.points)
        results = alpha_curve(Ls, args.support, args.faces, c)
        fig = (plot_alpha if args.what == "alpha" else plot_energy)(results)
        fig.savefig(out, dpi=150, bbox_inches="tight")
        a = np.array([r.alpha for r in results])
        E = np.array([r.reduced_energy for r in results])
        i, edge = energy_minimum(Ls, a, E)
        if args.json:
            emit_json({"wrote": str(out), **_constants_json(c), "poles": poles(Ls, a),
                       "minimum": None if i is None else {"L": float(Ls[i]), "reduced_energy":
                                                          float(E[i]), "at_range_edge": edge}}, args)
        else:
            print(f"wrote {out}")
        return 0

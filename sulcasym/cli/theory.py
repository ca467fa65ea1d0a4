"""``sulcasym alpha``, ``sulcasym wavelength`` and ``sulcasym plot`` (matching theory), one
implementation for every support."""

from __future__ import annotations

import argparse
import csv
import math
import sys

from outer.errors import ParameterError
from outer.problem import L_RANGE
from outer.validate import check_output_file

from .common import (EXIT_NO_SELECTION, PERIOD_RANGE, add_constants, add_problem, cli_words,
                     constants_from, count, emit_error, emit_json, growth_json, growth_text, next_order_json, period,
                     problem_from_args)

__all__ = ["Alpha", "Wavelength", "Plot"]

PLOT_FORMATS = {"png", "pdf", "svg"}
#: The law the keys of ``alpha --json --higher-order`` make (docs/next_order.md; the energy route).
HIGHER_ORDER_LAW = ("eps_0 - eps_c = h_in^2/(2 alpha) + b quadrupole_strain h_in^3 + [cubic_energy_coefficient + "
                    "(degree3_amplitude/2)(kappa3 + degree3_log_slope ln(1/h))] h^4 + (lambda4 - "
                    "degree4_log_coefficient ln(1/h)) degree4_amplitude h^5, h_in = h + a surface_shift h_in^2; "
                    "the branch: eps - eps_c = F + h_in F'(h)/(2 h_in'(h)) with F the right-hand side; for h <= h_max")


def _constants_json(c) -> dict:
    return {"eps_c": c.eps_c, "a": c.a, "constants_source": c.source}


def _add_period_range(parser, defaults: tuple, what: str, why: str) -> None:
    """``--L-min`` and ``--L-max``: the periods a command ``what`` (searched, plotted)."""
    parser.add_argument("--L-min", type=period, default=defaults[0],
                        help=f"shortest period {what}, {PERIOD_RANGE}")
    parser.add_argument("--L-max", type=period, default=defaults[1],
                        help=f"longest period {what} ({why})")


class Alpha:
    """alpha(L) and Delta E~(L) for the given periods."""

    NAME = "alpha"
    HELP = "alpha(L) and the reduced energy of periodic patterns"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_problem(parser)
        parser.add_argument("--L", type=period, nargs="+", required=True,
                            help=f"one or more reference periods, {PERIOD_RANGE}")
        add_constants(parser)
        out = parser.add_mutually_exclusive_group()
        out.add_argument("--json", action="store_true", help="print JSON")
        out.add_argument("--csv", action="store_true", help="print CSV (L, alpha, energy, nature)")
        parser.add_argument("--next-order", action="store_true",
                            help="with --json: also the next order per period (kappa, "
                                 "kappa_energy_route, the depth gauge and the quadrupole terms; "
                                 "about 8 ms a period)")
        parser.add_argument("--higher-order", action="store_true",
                            help="with --json, slabs only: the complete law beyond the cubic: the next order and "
                                 "the h^4 and h^5 terms per L (cubic_energy_coefficient, degree4_amplitude, "
                                 "surface_shift, quadrupole_strain, h_max; about 0.4 s per L), the derived "
                                 "log coefficients and the cached kappa3, lambda4 with their uncertainties")

    @staticmethod
    def run(args) -> int:
        from ..theory import alpha_curve

        problem = problem_from_args(args)
        for flag in ("next_order", "higher_order"):
            if getattr(args, flag) and not args.json:
                raise ParameterError(f"--{flag.replace('_', '-')} adds JSON keys: give it with --json",
                                     flag)
        if args.higher_order and problem.substrate is not None:
            raise ParameterError("--higher-order is computed for the slabs (sliding, bonded, free), "
                                 "not for --support substrate", "higher_order")
        c = constants_from(args)
        results = alpha_curve(args.L, problem.support, problem.faces, c, problem.loading)
        rows = [{"L": r.pattern.L, "alpha": r.alpha, "reduced_energy": r.reduced_energy,
                 "nature": r.nature} for r in results]
        if args.json:
            extra = {}
            for row, r in zip(rows, results):  # the next order (sulcasym.theory.next_order)
                if args.next_order or args.higher_order:
                    row.update(next_order_json(r.next_order))
                if args.higher_order:
                    from ..theory.next_order import with_cubic

                    from ..theory.depth import depth_limit

                    n = with_cubic(r.next_order, c)
                    row.update({"cubic_energy_coefficient": n.cubic_energy_coefficient,
                                "degree4_amplitude": n.degree4_amplitude, "surface_shift": n.surface_shift,
                                "quadrupole_strain": n.quadrupole_strain, "h_max": depth_limit(r.pattern.L)})
            if args.higher_order:
                from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient

                u = c.uncertainty
                extra = {"degree3_log_slope": degree3_log_slope(c.a, c.eps_c),
                         "degree4_log_coefficient": degree4_log_coefficient(c.b, c.eps_c),
                         "kappa3": c.kappa3, "lambda4": c.lambda4,
                         "uncertainty": {k: u.get(k) for k in ("eps_c", "a", "b", "kappa3", "lambda4")},
                         "law": HIGHER_ORDER_LAW}
                if not all(map(math.isfinite, (c.kappa3, c.lambda4))):
                    extra["notes"] = {"kappa3": f"the inner constants ({c.source}) have no kappa3/lambda4: "
                                                "recompute them (sulcasym inner --recompute)"}
            emit_json({**_constants_json(c), **growth_json(problem, c.eps_c), **extra, **problem.to_json(),
                       "results": rows}, args)
        elif args.csv:
            w = csv.DictWriter(sys.stdout, fieldnames=["L", "alpha", "reduced_energy", "nature"])
            w.writeheader()
            for row in rows:
                w.writerow({k: v if isinstance(v, str) else repr(v) for k, v in row.items()})
        else:
            print(f"{problem.describe()}; eps_c = {c.eps_c:.6f}{growth_text(problem.growth, c.eps_c)}, "
                  f"a = {c.a:.6f}")
            print(f"{'L':>10} {'alpha':>14} {'reduced_energy':>16}  nature")
            for r in results:
                print(f"{r.pattern.L:10.5g} {r.alpha:14.6g} {r.reduced_energy:16.6g}  {r.nature}")
        return 0


class Wavelength:
    """The wavelength minimising the reduced energy."""

    NAME = "wavelength"
    HELP = "the wavelength selected at onset (minimum of the reduced energy)"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_problem(parser)
        _add_period_range(parser, L_RANGE, "searched", "the search keeps to the periods at which the "
                                                       "flat layer is still stable at eps_c")
        add_constants(parser)
        parser.add_argument("--json", action="store_true", help="print JSON")

    @staticmethod
    def run(args) -> int:
        from ..theory import NoSelection, select_wavelength

        problem = problem_from_args(args)
        c = constants_from(args)
        try:
            w = select_wavelength(problem.support, problem.faces, c, L_range=(args.L_min, args.L_max),
                                  loading=problem.loading)
        except NoSelection as none:  # an edge is not a selection: exit 3, said so
            return emit_error(Wavelength.NAME, cli_words(str(none), "L_range"), "L_range", args.json,
                              status=EXIT_NO_SELECTION, args=args,
                              extra={**problem.to_json(), **_constants_json(c), **none.to_json()})
        data = {**problem.to_json(), "selected": True, "L": w.L, "L_eulerian": w.L_eulerian,
                "alpha": w.alpha, "reduced_energy": w.reduced_energy, "nature": w.nature,
                **_constants_json(c), **growth_json(problem, c.eps_c), "search_range": list(w.search_range),
                "stable_windows": [list(x) for x in w.windows]}
        if args.json:
            emit_json(data, args)
            return 0
        g = growth_text(problem.growth, c.eps_c, 4)
        print(f"A {problem.describe()} creases at eps_c = {c.eps_c:.4f}{g} with period L = {w.L:.4f} "
              f"thicknesses (Eulerian {w.L_eulerian:.4f}); the onset is {w.nature}: h^2 = "
              f"{w.alpha:.4f} (eps - eps_c), reduced energy {w.reduced_energy:.4f} (a = {c.a:.4f}).")
        return 0


class Plot:
    """Figure of alpha(L) (with the reduced-energy inset) or of the reduced energy."""

    NAME = "plot"
    HELP = "plot alpha(L) or the reduced energy"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        parser.add_argument("what", choices=("alpha", "energy"), help="which curve")
        add_problem(parser)
        parser.add_argument("--out", required=True, metavar="FILE",
                            help="output file (.png, .pdf or .svg; its folder must exist)")
        _add_period_range(parser, (0.3, 8.0), "plotted", "all periods plotted must be flat at eps_c: a "
                                                         "free slab below its longest stable period, "
                                                         "L < 2.733 with the package's constants")
        parser.add_argument("--points", type=count("points", 2, 1000, "periods on a log grid"),
                            default=200, help="number of periods, 2 <= points <= 1000")
        add_constants(parser)
        parser.add_argument("--json", action="store_true",
                            help="print JSON (the file written, the poles and the minimum)")

    @staticmethod
    def run(args) -> int:
        problem = problem_from_args(args)
        out = check_output_file(args.out, "out", suffixes=PLOT_FORMATS)
        if not args.L_min < args.L_max:
            raise ParameterError(f"--L-min = {args.L_min:g} must be below --L-max = {args.L_max:g}",
                                 parameter="L_min")
        c = constants_from(args)
        windows = problem.stable_windows(c.eps_c, args.L_min, args.L_max)
        if windows != [(args.L_min, args.L_max)]:
            where = ", ".join(f"{a:.5g} < L < {b:.5g}" for a, b in windows) or "none"
            raise ParameterError(
                f"the flat {problem.describe()} is linearly unstable at eps_c = {c.eps_c:.6f} for "
                f"some periods in {args.L_min:g} <= L <= {args.L_max:g}; valid: --L-min and --L-max "
                f"inside a stable window ({where})", parameter="L_max")
        import numpy as np

        from ..plotting.theory import energy_minimum, plot_alpha, plot_energy, poles, title
        from ..theory.wavelength import energy_curve

        Ls = np.geomspace(args.L_min, args.L_max, args.points)
        a, E = energy_curve(problem, Ls, c)
        fig = (plot_alpha if args.what == "alpha" else plot_energy)(Ls, a, E, title(problem, c))
        fig.savefig(out, dpi=150, bbox_inches="tight")
        i, edge = energy_minimum(Ls, a, E)
        if args.json:
            data = {"wrote": str(out), **problem.to_json(), **_constants_json(c), "poles": poles(Ls, a),
                    "minimum": None if i is None else {"L": float(Ls[i]), "reduced_energy": float(E[i]),
                                                       "at_range_edge": edge}}
            notes = {}
            if i is None:
                notes["minimum"] = "no minimum of the reduced energy away from the poles in the range"
            elif data["poles"]:
                notes["minimum"] = ("the lowest reduced energy away from the poles; with a pole of alpha in the "
                                    "range no period is selected (sulcasym wavelength refuses)")
            emit_json(data | ({"notes": notes} if notes else {}), args)
        else:
            print(f"wrote {out}")
        return 0

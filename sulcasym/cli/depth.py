"""``sulcasym depth``: the crease depth at a strain (``--eps``) or the strain at a depth (``--h``),
with the error estimate of the law with every computed term (:mod:`sulcasym.theory.depth`)."""

from __future__ import annotations

import argparse
import math

from outer.errors import ParameterError
from outer.validate import check_strain

from .common import add_constants, add_problem, checked_type, emit_json, period, problem_from_args, constants_from, PERIOD_RANGE

__all__ = ["Depth"]


def _turning(t) -> dict | None:
    return None if t is None else {"h": t.h, "eps": t.eps, "within_range": t.within_range}


def _strain_json(s) -> dict:
    return {"h": s.h, "eps": s.eps, "eps_error": s.eps_error, "truncation_error": s.truncation_error,
            "constants_error": s.constants_error, "eps_c_error": s.eps_c_error,
            "energy_zero_strain": s.energy_zero_strain, "terms": s.terms, "far_surface_shift": s.far_surface_shift,
            "h_max": s.h_max}


class Depth:
    """The crease depth at a strain, or the strain at a depth."""

    NAME = "depth"
    HELP = "the crease depth at a strain (--eps), or the strain at a depth (--h), with its error"

    @staticmethod
    def add_args(parser: argparse.ArgumentParser) -> None:
        add_problem(parser)
        parser.add_argument("--L", type=period, required=True, help=f"the reference period, {PERIOD_RANGE}")
        which = parser.add_mutually_exclusive_group(required=True)
        which.add_argument("--eps", type=checked_type(lambda v: check_strain(v, "eps"), "real"), default=None,
                           help="the applied nominal strain, 0 < eps < eps_B: give the crease depth there")
        which.add_argument("--h", type=checked_type(lambda v: _positive_depth(v), "real"), default=None,
                           help="the crease-tip depth in slab thicknesses, 0 < h <= 0.05 (min(0.05, L/18)): "
                                "give the strain there")
        add_constants(parser)
        parser.add_argument("--json", action="store_true", help="print JSON")

    @staticmethod
    def run(args) -> int:
        from ..theory import alpha

        problem = problem_from_args(args)
        if problem.substrate is not None:
            raise ParameterError("--support substrate: the law beyond the cubic is computed for the slabs "
                                 "(sliding, bonded, free)", parameter="support")
        if problem.growth:
            raise ParameterError("--loading growth: the depth law is computed for --loading compression",
                                 parameter="loading")
        c = constants_from(args)
        r = alpha(args.L, problem.support, problem.faces, c)
        law = r.crease_law
        base = {**problem.to_json(), "L": args.L, "eps_c": c.eps_c, "alpha": r.alpha, "nature": r.nature,
                "kappa3": c.kappa3, "lambda4": c.lambda4, "constants_source": c.source, "h_max": law.h_max,
                "depth_gauge": r.next_order.gauge}
        if args.h is not None:
            s = law.strain(args.h)
            fold, jump = law.fold(), law.jump()
            data = _with_notes({**base, **_strain_json(s), "fold": _turning(fold), "jump": _turning(jump)})
            if args.json:
                emit_json(data, args)
            else:
                print(f"A {problem.describe()}, L = {args.L:g} ({r.nature}, alpha = {r.alpha:.4g}): a crease "
                      f"h = {s.h:g} deep sits at eps = {s.eps:.6f} +- {s.eps_error:.1e} (plus eps_c's own "
                      f"+- {s.eps_c_error:.1e}, which moves every strain alike; eps_c = {c.eps_c:.6f}).")
                _print_turnings(fold, jump)
            return 0
        d = law.depth(args.eps)
        data = _with_notes({**base, "eps": d.eps, "h": d.h, "h_error": d.h_error, "h_eps_c_error": d.h_eps_c_error,
                            "stable": d.stable,
                            "barrier_h": d.barrier_h, "at_depth": _strain_json(d.at_depth), "fold": _turning(d.fold),
                            "jump": _turning(d.jump)})
        if args.json:
            emit_json(data, args)
        else:
            kind = "" if d.stable else " (the unstable state: the nucleation barrier)"
            rise = d.at_depth.far_surface_shift
            rise = (f"rises by {rise:.2e}" if abs(rise) > 1e-9 * d.h**2 else "does not rise (to round-off)")
            print(f"A {problem.describe()}, L = {args.L:g} ({r.nature}, alpha = {r.alpha:.4g}): at eps = "
                  f"{d.eps:g} the crease is h = {d.h:.5f} +- {d.h_error:.1e} deep{kind} (plus +- "
                  f"{d.h_eps_c_error:.1e} from eps_c's own uncertainty); the surface at mid-period {rise}.")
            _print_turnings(d.fold, d.jump)
        return 0


NOTES = {"fold": "a supercritical pattern has no fold (or none up to h = 0.3)",
         "jump": "a supercritical pattern has no jump (or the branch does not return to eps_c up to h = 0.3)",
         "barrier_h": "no barrier state at this strain in the law's range",
         "eps_c_error": "the constants carry no uncertainty of eps_c",
         "h_eps_c_error": "the constants carry no uncertainty of eps_c"}


def _with_notes(data: dict) -> dict:
    """``data`` with a ``notes`` entry for every value that is written as null (None or NaN)."""
    def null(v):
        return v is None or (isinstance(v, float) and not math.isfinite(v))

    notes = dict(data.get("notes") or {})
    notes.update({k: NOTES.get(k, "not computed") for k, v in data.items() if null(v) and k not in notes})
    for k, v in data.items():
        if isinstance(v, dict) and any(null(x) for x in v.values()):
            v["notes"] = {kk: NOTES.get(kk, "not computed") for kk, x in v.items() if null(x)}
    return {**data, "notes": notes} if notes else data


def _positive_depth(v: float) -> float:
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"h = {v!r} must be a positive depth (slab thicknesses)", parameter="h")
    return v


def _print_turnings(fold, jump) -> None:
    for name, t in (("fold (the least strain a crease exists at)", fold), ("jump at eps_c", jump)):
        if t is not None:
            where = "in the law's range" if t.within_range else "beyond the law's range: an extrapolation"
            print(f"  {name}: h = {t.h:.4f}, eps = {t.eps:.6f} ({where})")

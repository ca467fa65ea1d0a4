"""``--support substrate --substrate-modulus R [--substrate-depth D]`` on the slab commands.

A film (thickness 1) on a substrate of modulus ratio ``R`` (a half-space, or a layer of depth
``D`` on a rigid base). :func:`handler` wraps each command's ``run`` so that ``--support
substrate`` is served here and every other support by the command itself; no physics here.
"""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.substrate import Substrate, critical_wrinkling, stable_periods, wrinkling_curve

from .cli_common import emit_json, next_order_json
from .cli_phase import substrate_depth, substrate_modulus
from .constants import load_cached_constants

__all__ = ["add_substrate_args", "handler"]

N_HARMONICS = 8  # as `sulcasym thresholds`


def add_substrate_args(parser: argparse.ArgumentParser) -> None:
    """``--substrate-modulus R`` and ``--substrate-depth D`` (used with ``--support substrate``)."""
    parser.add_argument("--substrate-modulus", type=substrate_modulus, default=None,
                        help="with --support substrate: R = mu_substrate / mu_film (> 0)")
    parser.add_argument("--substrate-depth", type=substrate_depth, default=None,
                        help="with --support substrate: depth D of the substrate on a rigid "
                             "base (film thicknesses); default a half-space")


def _substrate(args) -> Substrate:
    if args.substrate_modulus is None:
        raise ParameterError("--support substrate needs --substrate-modulus R, the modulus "
                             "ratio mu_substrate / mu_film (a finite number > 0)")
    if getattr(args, "faces", "one") != "one":
        raise ParameterError("--support substrate has creases on the film's top face only "
                             "(--faces one)")
    return Substrate(args.substrate_modulus, args.substrate_depth)


def _substrate_json(s: Substrate) -> dict:
    return {"support": "substrate", "substrate_modulus": s.modulus, "substrate_depth": s.depth}


def _constants_json(c) -> dict:
    return {"eps_c": c.eps_c, "a": c.a, "constants_source": c.source}


def thresholds(args) -> int:
    s = _substrate(args)
    eb = eps_biot()
    ks = 2 * np.pi * np.arange(1, N_HARMONICS + 1) / args.L
    e = wrinkling_curve(s, ks)
    n = int(np.nanargmin(e)) if np.any(np.isfinite(e)) else None
    w = critical_wrinkling(s)
    data = {**_substrate_json(s), "L": args.L, "eps_biot": eb,
            "buckling_strain": None if n is None else float(e[n]),
            "buckling_mode": None if n is None else {"k": float(ks[n]), "family": "wrinkling"},
            "minimal_wrinkling": {"eps": w.eps, "L": None if w.at_biot else w.L,
                                  "at_biot": w.at_biot},
            "searched": {"eps_max": eb, "harmonics": N_HARMONICS}}
    if args.json:
        emit_json(data, args)
        return 0
    print(f"Biot's surface instability of the half-space: eps_B = {eb:.10f}")
    if n is None:
        print(f"{s.describe()}, L = {args.L:g}: no wrinkling below eps_B (harmonics k = 2 pi n "
              f"/ L, n <= {N_HARMONICS})")
    else:
        print(f"{s.describe()}, L = {args.L:g}: wrinkles at eps = {e[n]:.10f} (k = "
              f"{ks[n]:.6g})")
    where = ("Biot's, at vanishing wavelength" if w.at_biot else
             f"eps = {w.eps:.10f} at L = {w.L:.6g}")
    print(f"lowest over all periods: {where}")
    return 0


def alpha(args) -> int:
    from .substrate import crease_alpha

    s, c = _substrate(args), load_cached_constants()
    results = [crease_alpha(L, s, c) for L in args.L]
    rows = [{"L": r.L, "alpha": r.alpha, "reduced_energy": r.reduced_energy,
             "nature": "supercritical" if r.alpha > 0 else "subcritical"} for r in results]
    if args.json:  # the next order, as for the slabs (sulcasym.substrate.crease_next_order)
        from .substrate import crease_next_order

        for row in rows:
            row.update(next_order_json(crease_next_order(row["L"], s, c, alpha=row["alpha"])))
        emit_json({**_constants_json(c), **_substrate_json(s), "faces": "one", "results": rows}, args)
    elif args.csv:
        w = csv.DictWriter(sys.stdout, fieldnames=["L", "alpha", "reduced_energy"])
        w.writeheader()
        for row in rows:
            w.writerow({k: repr(v) for k, v in row.items()})
    else:
        print(f"{s.describe()}, creases on the film's top face; eps_c = {c.eps_c:.6f}, "
              f"a = {c.a:.6f}")
        print(f"{'L':>10} {'alpha':>14} {'reduced_energy':>16}  nature")
        for r in results:
            print(f"{r.L:10.5g} {r.alpha:14.6g} {r.reduced_energy:16.6g}  {r.nature}")
    return 0


def wavelength(args) -> int:
    from .substrate import select_crease_period

    s, c = _substrate(args), load_cached_constants()
    w = select_crease_period(s, c)
    data = {**_substrate_json(s), "faces": "one", "L": w.L, "L_eulerian": w.L_eulerian,
            "alpha": w.alpha, "reduced_energy": w.reduced_energy, **_constants_json(c),
            "search_range": list(w.search_range), "at_boundary": w.at_boundary,
            "stable_windows": [list(x) for x in w.windows]}
    if args.json:
        emit_json(data, args)
        return 0
    edge = {"range": " (at the edge of the search range)",
            "stability": " (at the longest period still flat at eps_c)"}.get(w.at_boundary, "")
    print(f"A {s.describe()} creases at eps_c = {c.eps_c:.4f} with period L = {w.L:.4f} film "
          f"thicknesses{edge} (Eulerian {w.L_eulerian:.4f}); the onset is {w.nature}: h^2 = "
          f"{w.alpha:.4f} (eps - eps_c), reduced energy {w.reduced_energy:.4f} (a = {c.a:.4f}).")
    return 0


def plot(args) -> int:
    from .phase_plot import plot_crease_curve  # matplotlib only when plotting
    from .substrate import crease_alpha_curve

    s, c = _substrate(args), load_cached_constants()
    windows = stable_periods(s, c.eps_c, args.L_min, args.L_max)
    if windows != [(args.L_min, args.L_max)]:
        where = ", ".join(f"{a:.4g} < L < {b:.4g}" for a, b in windows) or "none"
        raise ParameterError(
            f"the flat bilayer ({s.describe()}) has wrinkled at eps_c for some periods in "
            f"{args.L_min:g} <= L <= {args.L_max:g}; valid: a range inside the stable "
            f"windows ({where})")
    Ls = np.geomspace(args.L_min, args.L_max, args.points)
    a, e = crease_alpha_curve(Ls, s, c)
    fig = plot_crease_curve(Ls, a, e, args.what, f"{s.describe()}; eps_c = {c.eps_c:.4f}, "
                                                 f"a = {c.a:.4f}")
    fig.savefig(args.out, dpi=150, bbox_inches="tight")
    print(f"wrote {args.out}")
    return 0


def simulate(args) -> int:
    """The nonlinear slab FE of the film on a substrate layer (``inner.slab.simulation.simulate`` with
    ``substrate=(R, D)``, bonded base) against the substrate theory; same outputs as
    ``sulcasym simulate``."""
    import json
    import pathlib
    import time

    from inner.slab.simulation import SimulationSpec

    from . import sim_plots
    from .cli_common import json_safe
    from .constants import InnerConstants
    from .simulation import run_comparison
    from .substrate import crease_alpha

    s = _substrate(args)
    if s.depth is None:
        raise ParameterError("simulate --support substrate needs --substrate-depth D (the FE "
                             "meshes a substrate layer on a rigid base, not a half-space)")
    c = load_cached_constants()
    if args.eps_c is not None or args.a is not None:
        c = InnerConstants(eps_c=c.eps_c if args.eps_c is None else args.eps_c,
                           a=c.a if args.a is None else args.a, source="command line + cache")
    theory = crease_alpha(args.L, s, c)  # refuses a period already wrinkled at eps_c
    spec = SimulationSpec(support="bonded", L=args.L, faces="one", quick=args.quick,
                          stability_every=args.stability_every, l_r=args.l_r,
                          substrate=(s.modulus, s.depth))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    def progress(msg):
        print(f"[simulate {time.perf_counter() - t0:7.1f}s] {msg}", file=sys.stderr, flush=True)

    result, record = run_comparison(spec, c, progress)
    a = theory.alpha
    record.update(_substrate_json(s), alpha_theory=a, reduced_energy_theory=theory.reduced_energy,
                  alpha_rel_error=(record["alpha_fe"] - a) / a,
                  alpha_energy_rel_error=(record["alpha_fe_energy"] - a) / a,
                  theory_note=f"theory of the {s.describe()} (sulcasym.substrate)")
    record = json_safe(record)
    (out / "result.json").write_text(json.dumps(record, indent=2))
    sim_plots.write_branch_csv(record, out / "branch.csv")
    sim_plots.plot_bifurcation(record, out / "bifurcation.png")
    sim_plots.plot_deformed(result.cell, result.states, out / "deformed.png")
    sim_plots.write_vtu(result.cell, result.states[max(result.states)], out / "sulcus.vtu")
    progress(f"wrote {out}/result.json, branch.csv, bifurcation.png, deformed.png, sulcus.vtu")
    if args.json:
        emit_json(record, args)
    else:
        print(f"{s.describe()}, L = {args.L:g}: alpha_fe = {record['alpha_fe']:.4f} (energy "
              f"route {record['alpha_fe_energy']:.4f}), alpha_theory = {a:.4f}; eps_c_fe = "
              f"{record['eps_c_fe']:.5f}, eps_c = {c.eps_c:.5f}")
    return 0


RUNS = {"thresholds": thresholds, "alpha": alpha, "wavelength": wavelength, "plot": plot,
        "simulate": simulate}


def handler(command: str, run):
    """``run`` for the command's own supports, this module's for ``--support substrate``."""
    if command not in RUNS:
        return run

    def dispatch(args) -> int:
        if args.support == "substrate":
            if getattr(args, "higher_order", False):
                raise ParameterError("--higher-order is computed for the slabs (sliding, bonded, free), "
                                     "not for --support substrate", "higher_order")
            return RUNS[command](args)
        if args.substrate_modulus is not None or args.substrate_depth is not None:
            raise ParameterError("--substrate-modulus and --substrate-depth need --support "
                                 "substrate")
        return run(args)

    return dispatch

"""Nonlinear slab FE of a film on a substrate layer against the matching theory.

Scaling: film thickness 1 and modulus 1; substrate of modulus ratio R and depth D on a rigid
base; L the reference period. Runs :func:`inner.slab.simulation.simulate` with ``substrate=(R, D)``
and compares the energy-route ``alpha_fe`` (and the direct fit) with
:func:`sulcasym.theory.alpha` at the package's inner constants.

Run: ``python validation/substrate_slab_fe.py R D L [--full] [--json FILE]`` (``--quick``
meshes by default: a few minutes on an idle core).
"""

import argparse
import json
import time

from inner.slab.simulation import SimulationSpec, simulate
from outer.substrate import Substrate
from sulcasym import __version__
from sulcasym.constants import load_cached_constants
from sulcasym.theory import alpha

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("R", type=float)
    ap.add_argument("D", type=float)
    ap.add_argument("L", type=float)
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    c = load_cached_constants()
    theory = alpha(args.L, Substrate(args.R, args.D), "one", c)
    spec = SimulationSpec(support="bonded", L=args.L, quick=not args.full,
                          substrate=(args.R, args.D))
    t = time.perf_counter()
    res = simulate(spec, progress=lambda m: print(m, flush=True))
    sec = time.perf_counter() - t
    out = {"R": args.R, "D": args.D, "L": args.L, "quick": not args.full,
           "n_dofs": res.n_dofs, "tip_size": res.tip_size, "seconds": sec,
           "alpha_theory": theory.alpha, "reduced_energy_theory": theory.reduced_energy,
           "alpha_fe_energy": res.fit_energy.alpha, "alpha_fe_energy_stderr":
           res.fit_energy.alpha_stderr, "eps_c_fe_energy": res.fit_energy.eps_c,
           "alpha_fe": res.fit.alpha, "eps_c_fe": res.fit.eps_c, "eps_c": c.eps_c, "a": c.a,
           "fit_range": list(spec.fit_range),
           "branch": [{"h": p.h, "eps": p.eps, "eps_energy_zero": p.eps_energy_zero,
                       "energy_excess": p.energy_excess} for p in res.points],
           "provenance": {"command": "python validation/substrate_slab_fe.py "
                          f"{args.R} {args.D} {args.L}" + (" --full" if args.full else ""),
                          "version": __version__}}
    print(f"R = {args.R}, D = {args.D}, L = {args.L}: alpha_fe (energy) = "
          f"{out['alpha_fe_energy']:.4f}, alpha_fe (direct) = {out['alpha_fe']:.4f}, theory "
          f"{theory.alpha:.4f}; eps_c_fe (energy) = {out['eps_c_fe_energy']:.6f} vs "
          f"{c.eps_c:.6f}; {res.n_dofs} dofs, {sec:.0f} s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)

"""Benchmark: full-resolution slab branches against the matching theory.

Runs ``simulate`` for each period given and prints ``alpha_fe``, ``alpha(L)``, their ratio,
``eps_c_fe`` against the inner ``eps_c``, and the reduced energy ratio; each for the direct fit
of the branch and for the energy route (``alpha_fe_energy``, ``eps_c_fe_energy``, the slab's
dipole ``a_fe_energy``; see :mod:`inner.slab.branch`). Targets: sliding slab
``L = 2``: ``alpha_fe`` within 3 % of the theory, ``eps_c_fe`` within 0.002; free slab
``L = 2.4``: ``alpha_fe < 0`` for one and both faces.

Usage (one heavy job at a time; ~5-15 min per branch at full resolution on 2 cores)::

    python validation/slab_alpha.py --support sliding --L 2
    python validation/slab_alpha.py --support free --L 2.4 --faces both --eps-c 0.3525 --a -1.19
    python validation/slab_alpha.py --support sliding --L 2 --quick --l-r 0 1e-4 1e-3   # regularisation

Without ``--eps-c/--a`` the package cache of inner constants is used. ``--out DIR`` writes one
JSON per branch.
"""

import argparse
import json
import logging
import pathlib
import sys
import time

from inner.slab.simulation import SimulationSpec
from sulcasym.constants import InnerConstants, load_cached_constants
from sulcasym.fe.comparison import run_comparison


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--support", default="sliding")
    p.add_argument("--L", type=float, nargs="+", default=[2.0])
    p.add_argument("--faces", default="one")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--n-seg", type=int, default=None)
    p.add_argument("--r-min", type=float, default=None)
    p.add_argument("--l-r", type=float, nargs="+", default=[0.0], help="bending regularisation lengths")
    p.add_argument("--eps-c", type=float, default=None)
    p.add_argument("--a", type=float, default=None)
    p.add_argument("--out", default=None)
    a = p.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    c = (InnerConstants(eps_c=a.eps_c, a=a.a, source="command line") if a.eps_c is not None
         else load_cached_constants())
    t0 = time.perf_counter()
    rows = []
    for L in a.L:
        for l_r in a.l_r:
            spec = SimulationSpec(a.support, L, a.faces, quick=a.quick, n_seg=a.n_seg, r_min=a.r_min, l_r=l_r)
            _, rec = run_comparison(spec, c, lambda m: print(f"  [{time.perf_counter() - t0:7.1f}s] {m}",
                                                              file=sys.stderr, flush=True))
            rows.append(rec)
            if a.out:
                d = pathlib.Path(a.out)
                d.mkdir(parents=True, exist_ok=True)
                name = f"slab_{a.support}_{a.faces}_L{L:g}_lr{l_r:g}.json"
                (d / name).write_text(json.dumps(rec, indent=2, default=str))
    print(f"{'L':>5} {'l_r':>7} {'alpha_fe':>10} {'alpha_E':>10} {'alpha_th':>10} {'ratio':>7} {'ratio_E':>7} "
          f"{'eps_c_fe':>9} {'eps_c_E':>9} {'eps_c':>8} {'a_fe_E':>8} {'a':>8} {'E~_fe':>8} {'E~_th':>8} "
          f"{'dofs':>7} {'s':>6}")
    for r in rows:
        print(f"{r['L']:5.2f} {r['l_r']:7.1e} {r['alpha_fe']:10.4f} {r['alpha_fe_energy']:10.4f} "
              f"{r['alpha_theory']:10.4f} {r['alpha_fe'] / r['alpha_theory']:7.4f} "
              f"{r['alpha_fe_energy'] / r['alpha_theory']:7.4f} {r['eps_c_fe']:9.6f} {r['eps_c_fe_energy']:9.6f} "
              f"{r['eps_c']:8.5f} {r['a_fe_energy']:8.4f} {r['a']:8.4f} "
              f"{r['reduced_energy_fe']:8.4f} {r['reduced_energy_theory']:8.4f} {r['n_dofs']:7d} "
              f"{r['seconds']:6.0f}")
        print(f"      window spread: alpha_fe {r['alpha_fe_window_spread']}, "
              f"energy route {r['alpha_fe_energy_window_spread']}")
        print(f"      reduced energy by h_max: {r['reduced_energy_fe_by_h_max']}")
        if r["energy_route_note"]:
            print(f"      note: {r['energy_route_note']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

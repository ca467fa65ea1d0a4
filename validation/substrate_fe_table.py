"""The film-on-substrate FE branches against the theory, leading order and next order.

Reads the JSON files written by ``validation/substrate_slab_fe.py R D L [--full] --json FILE``
(default: ``docs/data/substrate_fe/*.json``) and prints, per run: the energy-route ``alpha_fe``
(the package's standard fit) against :func:`sulcasym.theory.alpha`; the FE's free cubic coefficient
``kappa_E`` against :func:`sulcasym.theory.next_order.next_order`; ``alpha_fe`` with the cubic
held at the theory's (its spread over the fit windows); the worst energy-route residual for
``h <= 0.05`` in units of ``h**2/|alpha|``, two-term and leading order. Seconds.

    python validation/substrate_fe_table.py [FILE ...]
"""

import glob
import json
import sys

import numpy as np

from outer.substrate import Substrate
from sulcasym.constants import load_cached_constants
from sulcasym.fe.fits import finite_depth_record
from sulcasym.theory.next_order import next_order


def main(files) -> int:
    c = load_cached_constants()
    print("| R | D | L | mesh (dofs) | alpha theory | alpha_fe energy | kappa_E theory | kappa_E FE (windows) "
          "| alpha_fe, cubic held | worst two-term / leading, h <= 0.05 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for f in sorted(files):
        d = json.load(open(f))
        th = next_order(d["L"], Substrate(d["R"], d["D"]), "one", c)
        h, eps, e0 = (np.array([p[k] for p in d["branch"]]) for k in ("h", "eps", "eps_energy_zero"))
        rec = finite_depth_record(h, eps, e0, th, c.eps_c, d["fit_range"][0])
        ks, acs = rec["kappa_fe_energy_spread"], rec["alpha_fe_constrained_energy_spread"]
        ae, ac = d["alpha_fe_energy"], rec["alpha_fe_constrained_energy"]
        print(f"| {d['R']:g} | {d['D']:g} | {d['L']:g} | {'quick' if d['quick'] else 'full'} ({d['n_dofs']}) "
              f"| {th.alpha:.4f} | {ae:.4f} ({ae / th.alpha - 1:+.1%}) | {th.kappa_energy_route:.3f} "
              f"| {rec['kappa_fe_energy']:.3f} [{ks[0]:.3f}, {ks[1]:.3f}] "
              f"| {ac:.4f} ({ac / th.alpha - 1:+.1%}; {acs[0] / th.alpha - 1:+.1%} .. {acs[1] / th.alpha - 1:+.1%}) "
              f"| {rec['worst_residual_two_term_energy']:.3f} / {rec['worst_residual_leading_energy']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or glob.glob("docs/data/substrate_fe/*.json")))

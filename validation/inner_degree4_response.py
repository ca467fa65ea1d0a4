"""The isolated sulcus in a degree-4 far field: a check of the ``h**5`` term's constant.

Runs :func:`inner.sulcus.far_field_response.response_branches` with ``degree=4`` (arc data
``A(eps) X + S F_4(X; eps)``, the field following the strain) in the unit disc, the arc
transparent to the crease's dipole (it also holds ``a h**2 F_-1``, so the dipole has no image),
both signs of each ``S``, and fits the odd part of the shift per amplitude and lower depth
``h_min``, with ``P`` held at its prediction (and, as a check of it, free):

    odd/(S h**2) + (l4/2) h (5 ln(1/h) - 1) = P + (5/2) lambda4 h + Q_d h,

with the derived log coefficient ``l4`` (:func:`inner.sulcus.far_field_response.degree4_log_coefficient`)
and the disc's own terms ``P`` (predicted, a check of the bookkeeping) and ``Q_d`` (the
quadrupole's image) from :func:`inner.sulcus.far_field_response.degree4_disc_terms`. The
``lambda4`` here is the constant of :meth:`sulcasym.theory.next_order.NextOrderResult.quintic_term`
with its logarithm; the FE's bonded-minus-sliding pairs give 7.25 (``validation/degree3_residuals.py``).
The signal is small (``S h**3``: ``2e-7 .. 1e-5`` in ``eps``), so the fit depends on the
amplitude, the window and the mesh: this is a check of sign and order, not a measurement.

``--theta T`` puts ``T a h**2 F_-1`` on the arc instead (0: clamped); the disc terms and the
depth referral then follow ``T`` (:func:`~inner.sulcus.far_field_response.degree4_disc_terms`),
so ``lambda4`` must not: a check of the bookkeeping of ``P``.

    python validation/inner_degree4_response.py [--n-theta 12] [--sr3 0.005 0.01 0.02] [--theta T] [--out FILE.json]

Single-threaded; about 50 s per amplitude sign with 12 sectors (one core, the other busy).
"""

import argparse
import json
import sys
import time

import numpy as np

from inner.sulcus.domain import SulcusDomain
from inner.sulcus.far_field_response import (degree4_disc_terms, degree4_log_coefficient, degree4_response_fit,
                                             response_branches)
from outer.fe.mesh import QuarterDiscSpec
from provenance import command
from sulcasym.constants import load_cached_constants

DEPTHS = (0.05, 0.04, 0.035, 0.03, 0.025, 0.02, 0.015)
H_MINS = (0.015, 0.02, 0.025)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-theta", type=int, default=12, help="sectors of the disc mesh")
    p.add_argument("--sr3", type=float, nargs="+", default=[0.005, 0.01, 0.02], help="amplitudes S R^3")
    p.add_argument("--out", default=None, help="write the branches and fits to this JSON file")
    p.add_argument("--theta", type=float, default=1.0,
                   help="the arc carries theta a h^2 F_-1 (1: transparent to the dipole, the default; 0: clamped)")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    c = load_cached_constants()
    spec = QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=args.n_theta, aspect=1.5)
    seed = QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5)
    br = response_branches(spec, args.sr3, depths=DEPTHS, degree=4, seed_spec=seed, eps_ref=None,
                           transparent_a=args.theta * c.a if args.theta else None,
                           progress=lambda s: print(s, file=sys.stderr, flush=True))
    terms = degree4_disc_terms(SulcusDomain(spec), c.eps_c, c.a, c.b, args.theta)
    l4 = degree4_log_coefficient(c.b, c.eps_c)
    h = np.array(DEPTHS)
    h_in = h * (1.0 + (1.0 - args.theta) * c.a * terms["d0"] * h)  # the crease's depth below its surface
    print(f"disc terms (unit disc, {args.n_theta} sectors, theta = {args.theta:g}): P = {terms['P']:+.3f} (predicted), "
          f"Q_d = {terms['Q_d']:+.3f}, d0 = {terms['d0']:+.3f}; l4 = {l4:+.3f} (derived)")
    fits = {}
    for S in args.sr3:
        y = br.odd_shift(S) / (S * h_in**2)
        fits[f"S R^3 = {S:g}"] = rows = [degree4_response_fit(h_in, y, l4, terms["P"], terms["Q_d"], hm) for hm in H_MINS]
        print(f"S R^3 = {S:g}: odd/(S h^2) = {' '.join(f'{v:+.3f}' for v in y)}")
        for r in rows:
            print(f"    h >= {r['h_min']:.3f}: lambda4 = {r['lambda4']:+.2f} (P held, rms {r['rms']:.3f}); "
                  f"P free: P = {r['P_fit']:+.3f}, lambda4 = {r['lambda4_P_free']:+.2f}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"command": command(__file__, argv), "seconds": time.perf_counter() - t0,
                       "n_theta": args.n_theta, "theta": args.theta, "depths": list(DEPTHS), "eps": {str(k): list(v) for k, v in br.eps.items()},
                       "disc_terms": terms, "l4": l4, "fits": fits}, f, indent=1)
    print(f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()

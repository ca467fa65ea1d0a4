"""The isolated sulcus in a degree-3 far field: the threshold shift and its logarithm.

Runs :func:`inner.sulcus.far_field_response.response_branches` with ``degree=3`` (arc data
``A(eps) X + S F_3(X; eps)``, the field following the strain) in discs of radius ``R = 0.5, 1,
2`` with ``S R**2 = 0.01`` and ``0.02`` (both signs), and fits the odd part of the shift,

    (eps(h; S) - eps(h; -S)) / (2 S h**2) = c0 + c1 ln(R / h),

jointly over the discs (depths ``0.015 <= h <= 0.05``, where the shift is above the mesh's
noise), once per amplitude. The discs' meshes are similar (``r_min``, sectors and ring ratio
the same), so ``R`` and ``h`` enter through ``h/R`` alone: the three discs together cover
``h/R = 0.0075 .. 0.1``. In inner units the field is ``S h**2 F_3(Y)``, so a response through
the crease's own degree ``-3`` multipole alone would be ``k3 S h**2`` with ``k3`` constant.
The logarithm is the outer region's share, derived in :mod:`inner.sulcus.far_field_response`
(:func:`~inner.sulcus.far_field_response.degree3_log_slope` predicts ``c1``): the cubic term
of the strain energy, with the crease's dipole strain squared, ``~ (a h**2 / r**2)**2``, times
the degree-3 field's strain ``~ S r**2``, has the integrand ``dr / r`` for ``h << r << R``
(area element ``r dr``).
In a slab the same term is ``(S_3/2) h**4 (c0 + c1/4 + c1 ln(l / h))`` in ``eps_0`` (``S_3`` =
:attr:`sulcasym.theory.next_order.NextOrderResult.degree3_amplitude`;
:meth:`~sulcasym.theory.next_order.NextOrderResult.degree3_term`), with the same ``c0, c1`` and a
cutoff ``l`` of the slab's own (see docs/next_order.md, "Beyond kappa"). With ``F_3`` frozen
at its ``eps_c`` value instead of scaled with the applied strain (``--fixed``), the odd shift
is larger and noisier: the branch sits at ``eps - eps_c ~ 0.005-0.02`` in a finite disc, and
the frozen field's mismatch with that state adds a response of its own (an artefact).

With ``--transparent`` the arc also carries the crease's own dipole field ``a h**2 F_-1`` at
each depth, so the disc holds no image of it: the branch stays at ``eps_c`` and the odd part is
the crease's own response with the outer share referred to the disc radius, ``c0 + c1 ln(R/h)``
with no image terms, up to the disc's own term (the arc data move with ``h``). Both set-ups give the crease's constant
``kappa_3`` of :meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term` through
:func:`inner.sulcus.far_field_response.kappa3_from_disc`, with the disc integrals ``X1, X2``
(:func:`~inner.sulcus.far_field_response.disc_image_integrals`, on the unit disc's mesh); the
output gives ``c0`` at the derived ``c1`` and ``kappa_3`` per amplitude, with the depths referred to
the crease's local surface (:func:`~inner.sulcus.far_field_response.disc_c0`; also without,
``kappa3_depth_h``).

``--theta T`` puts ``T a h**2 F_-1`` on the arc (0 clamped, 1 transparent): ``c0`` should then
move by ``(2a/m)(X2 - X1) = +0.093`` per unit ``T`` (the disc terms' prediction).

    python validation/inner_degree3_response.py [--out FILE.json] [--n-theta 8] [--R 0.5 1 2] [--sr2 0.01 0.02] [--fixed] [--transparent | --theta T]

Single-threaded; about 2 minutes on one core with 8 sectors and the innermost ring at 1e-5
(130 s with the other core busy).
"""

import argparse
import json
import time

import numpy as np

from inner.sulcus.domain import SulcusDomain
from inner.sulcus.domain_correction import dirichlet_image_coefficients
from inner.sulcus.far_field_response import (degree3_log_slope, disc_c0, disc_image_integrals, kappa3_from_disc,
                                             response_branches)
from outer.fe.mesh import QuarterDiscSpec
from provenance import command
from sulcasym.constants import load_cached_constants

DEPTHS = (0.05, 0.04, 0.035, 0.03, 0.025, 0.02, 0.015)


def log_fit(rows, h_min: float = min(DEPTHS)) -> dict:
    """Joint least squares of ``odd / (S h**2) = c0 + c1 ln(R / h)`` over ``rows`` of ``(R, h,
    odd / (S h**2))`` with ``h >= h_min``; ``c0``, ``c1``, the rms and the points used."""
    R = np.concatenate([np.full(len(h), r) for r, h, _ in rows])
    h = np.concatenate([np.asarray(h, float) for _, h, _ in rows])
    y = np.concatenate([np.asarray(v, float) for _, _, v in rows])
    m = h >= h_min
    X = np.column_stack([np.ones(m.sum()), np.log(R[m] / h[m])])
    c, *_ = np.linalg.lstsq(X, y[m], rcond=None)
    return {"c0": float(c[0]), "c1": float(c[1]), "rms": float(np.sqrt(np.mean((X @ c - y[m]) ** 2))),
            "n": int(m.sum())}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default=None, help="write the branches and fits to this JSON file")
    p.add_argument("--n-theta", type=int, default=8, help="sectors of the disc mesh")
    p.add_argument("--R", type=float, nargs="+", default=[0.5, 1.0, 2.0], help="disc radii")
    p.add_argument("--fixed", action="store_true", help="F_3 held at eps_c instead of following eps")
    p.add_argument("--transparent", action="store_true",
                   help="the arc also carries the crease's own dipole a h^2 F_-1 (no image of it in the disc)")
    p.add_argument("--sr2", type=float, nargs="+", default=[0.01, 0.02],
                   help="field amplitudes as S R^2 (both signs each; the slab's validation scripts read 0.01)")
    p.add_argument("--theta", type=float, default=None,
                   help="the arc carries theta a h^2 F_-1 (0: clamped, 1: --transparent)")
    args = p.parse_args(argv)
    theta = args.theta if args.theta is not None else (1.0 if args.transparent else 0.0)
    c = load_cached_constants()
    t0 = time.perf_counter()
    prog = lambda m: print(f"[{time.perf_counter() - t0:6.1f}s] {m}", flush=True)
    runs, rows = {}, {x: [] for x in args.sr2}
    h = np.array(DEPTHS)
    for R in args.R:
        spec = QuarterDiscSpec(R=R, r_min=1e-5, n_theta=args.n_theta, aspect=1.5)
        seed = QuarterDiscSpec(R=R, r_min=1e-3, n_theta=4, aspect=1.5)
        amps = [x / R**2 for x in args.sr2]
        br = response_branches(spec, amps, depths=DEPTHS, degree=3, progress=prog, seed_spec=seed,
                               eps_ref=c.eps_c if args.fixed else None,
                               transparent_a=theta * c.a if theta else None)
        runs[f"{R:g}"] = {"amplitudes": amps, "eps": {f"{S:+.6g}": list(v) for S, v in br.eps.items()}}
        for SR2, S in zip(args.sr2, amps):
            y = br.odd_shift(S) / (S * h**2)
            runs[f"{R:g}"][f"odd_over_S_h2 at S R^2 = {SR2:g}"] = y.tolist()
            rows[SR2].append((R, h, y))
            print(f"R = {R:g}, S = {S:g}: odd shift / (S h^2) = {', '.join(f'{v:+.3f}' for v in y)} "
                  f"(h = {', '.join(f'{v:g}' for v in DEPTHS)})", flush=True)
    fits = {f"S R^2 = {k:g}": log_fit(v) for k, v in rows.items()}
    c1 = degree3_log_slope(c.a, c.eps_c)
    unit = SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=args.n_theta, aspect=1.5))
    X1, X2 = disc_image_integrals(unit, c.eps_c)
    d0 = dirichlet_image_coefficients(unit, c.eps_c).d0
    print(f"disc terms (unit disc, {args.n_theta} sectors): X1 = {X1:+.5f}, X2 = {X2:+.5f}, d0 = {d0:+.5f}; "
          f"derived c1 = {c1:+.4f}")
    for (k, f), v in zip(fits.items(), rows.values()):
        f["c0_at_derived_c1"] = c0d = disc_c0(v, c1, c.a, 0.0, theta, min(DEPTHS))  # d0 = 0: the depths h
        f["kappa3_depth_h"] = kappa3_from_disc(c0d, c1, c.a, c.eps_c, X1, X2, theta)
        f["c0_at_derived_c1_h_in"] = c0i = disc_c0(v, c1, c.a, d0, theta, min(DEPTHS))
        f["kappa3"] = kappa3_from_disc(c0i, c1, c.a, c.eps_c, X1, X2, theta)
        print(f"{k}: odd / (S h^2) = {f['c0']:+.3f} {f['c1']:+.3f} ln(R/h), rms {f['rms']:.3f} over {f['n']} points; "
              f"at the derived c1: c0 = {c0d:+.3f} (kappa_3 = {f['kappa3_depth_h']:+.3f}), referred to h_in: "
              f"c0 = {c0i:+.3f}, kappa_3 = {f['kappa3']:+.3f}")
    out = {"command": command(__file__, argv),
           "seconds": time.perf_counter() - t0, "depths": list(DEPTHS), "n_theta": args.n_theta,
           "field": "fixed at eps_c" if args.fixed else "following eps", "eps_c": c.eps_c, "a": c.a,
           "arc": "clamped" if not theta else f"carries theta a h^2 F_-1, theta = {theta:g}" + (
               " (transparent to the dipole)" if theta == 1.0 else ""), "theta": theta,
           "disc_terms": {"X1": X1, "X2": X2, "d0": d0}, "derived_c1": c1, "runs": runs, "fits": fits}
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()

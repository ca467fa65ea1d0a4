"""The isolated sulcus in a degree-2 far field: threshold shift against the quadrupole prediction.

Runs :func:`inner.sulcus.far_field_response.response_branches` (arc data ``A(eps) X + S F_2(X)``,
``S = +-0.01, +-0.02``) and compares the measured slope ``d eps / d(S h)`` with
``-(3/2) m_q b c_2 / (m a)`` for the cached ``a``, ``b``; prints the ``b`` the slope implies.
With ``--translation`` also a degree-0 field (rigid translation): the branch, with ``h`` from
the translated surface, must not move. Single-threaded, a few minutes per mesh on an idle core
(4 sectors, ring 1e-5: ~2.5 CPU-minutes for four branches; 6 sectors about twice that).

    python validation/inner_degree2_response.py [--out FILE.json] [--n-theta 4] [--R 1] [--amplitudes S ...]
"""

import argparse
import json
import time

import numpy as np

from inner.sulcus.far_field_response import degree2_threshold_slope, response_branches
from outer.fe.mesh import QuarterDiscSpec
from provenance import command
from sulcasym.constants import load_cached_constants


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--out", default=None)
    p.add_argument("--n-theta", type=int, default=4)
    p.add_argument("--amplitudes", type=float, nargs="+", default=[0.01, 0.02])
    p.add_argument("--depths", type=float, nargs="+", default=[0.04, 0.03, 0.02, 0.015, 0.01])
    p.add_argument("--translation", action="store_true",
                   help="also the degree-0 (rigid translation) check (two more branches)")
    p.add_argument("--R", type=float, default=1.0,
                   help="disc radius (outer units; the drift of the response with h/R, k2, scales with it)")
    p.add_argument("--follow-eps", action="store_true",
                   help="the far field F_2(X; eps) at the current strain (default: fixed at eps_c)")
    args = p.parse_args(argv)
    c = load_cached_constants()
    spec = QuarterDiscSpec(R=args.R, r_min=1e-5, n_theta=args.n_theta, aspect=1.5)
    seed = QuarterDiscSpec(R=args.R, r_min=1e-3, n_theta=4, aspect=1.5)
    t0 = time.perf_counter()
    prog = lambda m: print(f"[{time.perf_counter() - t0:6.1f}s] {m}", flush=True)
    br = response_branches(spec, args.amplitudes, depths=args.depths, progress=prog, seed_spec=seed,
                            eps_ref=None if args.follow_eps else c.eps_c)
    pred = degree2_threshold_slope(c.a, c.b, c.eps_c)
    rows = {}
    for S in args.amplitudes:
        k1, k2 = br.slope(S)
        k1_lin, _ = br.slope(S, with_h2=False)
        rows[f"{S:g}"] = {"k1": k1, "k2": k2, "k1_linear_only": k1_lin,
                          "odd_shift": br.odd_shift(S).tolist(),
                          "b_implied": c.b * k1 / pred}
        print(f"S = {S:g}: slope k1 = {k1:.5f} (+ k2 h^2 term {k2:.4f}; pure linear {k1_lin:.5f});"
              f" predicted {pred:.5f} with b = {c.b:.3f}: implied b = {c.b * k1 / pred:.3f}")
    t_shift = None
    if args.translation:
        tr = response_branches(spec, [0.01], depths=args.depths, degree=0, progress=prog, eps_ref=c.eps_c,
                              seed_spec=seed)
        t_shift = float(np.max(np.abs(tr.odd_shift(0.01))))
        print(f"degree 0 (translation 0.01): max |odd shift| = {t_shift:.2e} (h from the translated surface)")
    out = {"a": c.a, "b": c.b, "eps_c": c.eps_c, "predicted_slope": pred, "depths": list(br.depths),
           "eps": {f"{k:+g}": list(v) for k, v in br.eps.items()}, "fits": rows,
           "degree0_max_odd_shift": t_shift, "mesh": {"n_theta": args.n_theta, "r_min": 1e-5, "aspect": 1.5, "R": args.R},
           "follow_eps": args.follow_eps, "command": command(__file__, argv), "seconds": time.perf_counter() - t0}
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=1)
    return out


if __name__ == "__main__":
    main()

"""The energy route against the theory with the degree-3 term: the cutoff, and the residuals.

The degree-3 part of the other creases' field adds ``(S_3/2) (c0 + c1/4 + c1 ln(l/h)) h**4``
to ``eps_0`` (docs/next_order.md, "Beyond kappa";
:meth:`sulcasym.next_order.NextOrderResult.degree3_term`). ``S_3`` is the spectral solver's,
``c1 = 2 a I / m`` is derived (:func:`inner.sulcus.far_field_response.degree3_log_slope`) and
``c0`` is the isolated sulcus' response in a disc at that ``c1`` (``benchmarks/
inner_degree3_response.py``, read from ``--degree3``). The cutoff ``l`` is not derived, so it
is measured here. It is read from the ``h**4`` constant of every branch difference on one tip
mesh (:mod:`face_difference`: the tip offset cancels), on top of the theory's two terms with
the depth relation resummed, with the log coefficient held at the prediction. The ratio
``gamma = l / min(L/2, H)`` (``H = 1``, the thickness) is then used for every single branch,
so that check is not independent of the branches that fixed ``gamma``. The residuals are
those of item 1 of issue 11 (the energy route within 10% of ``h**2/|alpha|`` for ``h <=
0.05``), recomputed from the stored branches: worst ``|eps_0 - law| / (h**2/|alpha|)`` for
``h <= 0.05``, with the branch's own offset (as in :func:`next_order_fe.resolved_table`). The
laws are the leading order, the two terms, the two terms resummed, and the resummed two terms
plus the degree-3 term at the median ``gamma`` and at the ends of its range.

    python benchmarks/degree3_residuals.py DIR [DIR ...] [--degree3 FILE]

``DIR``: the stores of ``benchmarks/face_difference.py`` (docs/data/next_order/
degree3_residuals.md names them). Takes seconds.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import face_difference as fd  # noqa: E402
import next_order_fe as nof  # noqa: E402
from sulcasym.constants import load_cached_constants  # noqa: E402
from sulcasym.next_order import next_order  # noqa: E402

#: The cases of item 3 of issue 11 (sliding L = 0.5 .. 8, bonded 2 and 4, unsupported 1 and 2.4,
#: one and both faces), and the unsupported slab at L = 1.5 and 2 besides.
CASES = ([("sliding", L, "one") for L in (0.5, 1.0, 2.0, 3.0, 4.29, 8.0)] + [("bonded", L, "one") for L in (2.0, 4.0)]
         + [("free", L, f) for L in (1.0, 1.5, 2.0, 2.4) for f in ("one", "both")])
WINDOW = (0.003, 0.05)


def scale(L: float) -> float:
    """``min(L/2, H)`` with ``H = 1``."""
    return min(0.5 * L, 1.0)


def implied_cutoff(h, d, ta, tb, c0: float, c1: float, window=WINDOW) -> float:
    """The ``l`` for which the pair's difference ``d`` (``a - b`` at the depths ``h``) has the
    ``h**4`` constant of the resummed two terms plus the degree-3 term, the log coefficient held
    at ``c1 dS3/2``: one constant ``A`` of ``h**4`` fitted by least squares relative to
    ``h**2``, then ``A = (dS3/2) (c0 + c1/4 + c1 ln l)`` (the energy-route form of
    :meth:`~sulcasym.next_order.NextOrderResult.degree3_term`)."""
    m = (h >= window[0]) & (h <= window[1])
    hm = h[m]
    dS3 = ta.degree3_amplitude - tb.degree3_amplitude
    law = ta.energy_zero_strain(hm, 0.0, resummed=True) - tb.energy_zero_strain(hm, 0.0, resummed=True)
    y = (d[m] - law) / hm**4 - 0.5 * c1 * dS3 * np.log(1.0 / hm)
    A = float(np.sum(y * hm**4) / np.sum(hm**4))
    return float(np.exp((A / (0.5 * dS3) - c0 - 0.25 * c1) / c1))


def cutoffs(runs, constants, c0: float, c1: float) -> list:
    """``(label, key, l, gamma)`` for every pair with ``|dS3| >= 1``."""
    out = []
    for label, ka, kb in fd.pairs(runs):
        ta, tb = next_order(ka[1], ka[0], ka[2], constants), next_order(kb[1], kb[0], kb[2], constants)
        if abs(ta.degree3_amplitude - tb.degree3_amplitude) < 1.0:
            continue
        h, d = fd.pair_difference(runs, ka, kb)
        ell = implied_cutoff(h, d, ta, tb, c0, c1)
        out.append((label, ka, ell, ell / scale(ka[1])))
    return out


def residuals(runs, constants, c0: float, c1: float, gammas) -> list:
    """Per stored branch of :data:`CASES`: the worst residuals for ``h <= 0.05`` (own offset)."""
    rows = []
    for k in sorted(runs):
        if (k[0], k[1], k[2]) not in CASES:
            continue
        th = next_order(k[1], k[0], k[2], constants)
        h, _, eps0, _ = nof.arrays(runs[k])
        t = nof.resolved_table([k], [th], [(h, eps0, th.alpha, th.kappa_energy_route)], constants.eps_c)
        r0 = t["rows"][0]
        m = h <= 0.05
        hm, y = h[m], eps0[m] - t["offset"]
        u = hm**2 / abs(th.alpha)
        base = th.energy_zero_strain(hm, constants.eps_c, resummed=True)
        deg3 = [float(np.max(np.abs((y - base - th.degree3_term(hm, c0, c1, g * scale(k[1]))) / u))) for g in gammas]
        rows.append({"key": k, "fan": nof.record_fan(runs[k]), "leading": r0["worst_leading"],
                     "two_term": r0["worst_two_term"], "resummed": r0["worst_resummed"], "degree3": deg3})
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="+", help="directories with stored simulate --json records")
    p.add_argument("--degree3", default=fd.DEGREE3_DATA, help="JSON of benchmarks/inner_degree3_response.py")
    args = p.parse_args(argv)
    fit = fd.degree3_fit(args.degree3)
    if fit is None:
        raise SystemExit(f"--degree3 {args.degree3}: no such file (run benchmarks/inner_degree3_response.py --out FILE)")
    c = load_cached_constants()
    runs = fd.load(args.dirs)
    cut = cutoffs(runs, c, fit["c0"], fit["c1"])
    used = [g for *_, g in cut]
    if not used:
        raise SystemExit("no branch pair on one tip mesh in the stores: see benchmarks/face_difference.py")
    gammas = (float(np.median(used)), min(used), max(used))
    print(f"c1 = {fit['c1']:+.3f} (derived, 2 a I / m), c0 = {fit['c0']:+.3f} (the discs of "
          f"{os.path.relpath(args.degree3)} at that c1; their own fit: c0 = {fit['c0_measured']:+.3f}, "
          f"c1 = {fit['c1_measured']:+.3f})\n")
    print(f"The cutoff l from the branch differences (resummed two terms + degree-3 term, window h = {WINDOW[0]} .. "
          f"{WINDOW[1]}); gamma = l / min(L/2, 1)\n")
    print("| pair | L | mesh | l | gamma |")
    print("|---|---|---|---|---|")
    for label, k, ell, g in cut:
        mesh = f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {k[5]}"
        print(f"| {label} | {k[1]:g} | {mesh} | {ell:.3f} | {g:.3f} |")
    print(f"\ngamma: median {gammas[0]:.3f} over {len(used)} pairs, range {gammas[1]:.3f} .. {gammas[2]:.3f}\n")
    print("Worst |eps_0 - law| / (h^2/|alpha|) for h <= 0.05, each branch's own offset; degree-3: the resummed two "
          "terms plus the degree-3 term with l = gamma min(L/2, 1), gamma = median (min .. max)\n")
    print("| case | mesh | leading | two terms | two terms resummed | + degree-3 term |")
    print("|---|---|---|---|---|---|")
    for r in residuals(runs, c, fit["c0"], fit["c1"], gammas):
        k = r["key"]
        mesh = f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {r['fan']}"
        d = r["degree3"]
        print(f"| {k[0]} L = {k[1]:g}, {k[2]} face{'s' if k[2] == 'both' else ''} | {mesh} | {r['leading']:.3f} | "
              f"{r['two_term']:.3f} | {r['resummed']:.3f} | **{d[0]:.3f}** ({min(d):.3f} .. {max(d):.3f}) |")


if __name__ == "__main__":
    main()

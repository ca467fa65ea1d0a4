"""The energy route against the theory with the degree-3 term: the cutoff, and the residuals.

The degree-3 part of the other creases' field adds ``(S_3/2) (c0 + c1/4 + c1 ln(l/h)) h**4``
to ``eps_0`` (docs/next_order.md, "Beyond kappa";
:meth:`sulcasym.theory.next_order.NextOrderResult.degree3_term`). ``S_3`` is the spectral solver's,
``c1 = 2 a I / m`` is derived (:func:`inner.sulcus.far_field_response.degree3_log_slope`) and
``c0`` is the isolated sulcus' response in a disc at that ``c1`` (``validation/
inner_degree3_response.py``, read from ``--degree3``). The cutoff ``l`` is not derived, so it
is measured here. It is read from the ``h**4`` constant of every branch difference on one tip
mesh (:mod:`branch_pairs`: the tip offset cancels), on top of the theory's two terms with
the depth relation resummed, with the log coefficient held at the prediction. The ratio
``gamma = l / min(L/2, H)`` (``H = 1``, the thickness) is then used for every single branch,
so that check is not independent of the branches that fixed ``gamma``. The residuals are
those of the acceptance test of the law (the energy route within 10% of ``h**2/|alpha|`` for ``h <=
0.05``), recomputed from the stored branches: worst ``|eps_0 - law| / (h**2/|alpha|)`` for
``h <= 0.05``, with the branch's own offset (as in :func:`pooled_fits.resolved_table`). The
laws are the leading order, the two terms, the two terms resummed, and the resummed two terms
plus the degree-3 term at the median ``gamma`` and at the ends of its range.

**The h**4 term with the outer cubic energy.** The cutoff rule is replaced by the
outer cubic energy ``J`` (:func:`outer.cubic.pattern_cubic_energy`, no parameter) and the
crease's constant ``kappa_3`` (:meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term`). Each
pair's ``A`` gives an implied ``kappa_3``, over the narrow window and, with a free ``h**5``
term, over ``h <= 0.08`` (:data:`WIDE`). The inner solver's ``kappa_3`` comes from the discs
(``--degree3`` clamped, ``--transparent``: ``validation/inner_degree3_response.py``). The
single branches are compared with the law at the inner solver's ``kappa_3`` (nothing read from
the FE) and at the median of the bonded - sliding pairs (so the unsupported slab is out of
sample).

    python validation/degree3_residuals.py DIR [DIR ...] [--degree3 FILE] [--transparent FILE]
                                          [--markdown docs/data/next_order/degree3_residuals.md]

``DIR``: the stores of ``validation/face_difference.py`` (docs/data/next_order/
degree3_residuals.md names them). Takes about 10 s (``J`` for 16 patterns).
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from branch_pairs import load_by_mesh, pair_difference, pairs
from higher_order_terms import DEGREE3_DATA, Theory, degree3_fit, inner_kappa3, inner_lambda4, residuals, scale
from inner.sulcus.far_field_response import degree4_log_coefficient
from provenance import markdown_output, repo_path
from sulcasym.constants import load_cached_constants

#: The cases of the FE comparison (sliding L = 0.5 .. 8, bonded 2 and 4, unsupported 1 and 2.4,
#: one and both faces), and the unsupported slab at L = 1.5 and 2 besides.
CASES = ([("sliding", L, "one") for L in (0.5, 1.0, 2.0, 3.0, 4.29, 8.0)] + [("bonded", L, "one") for L in (2.0, 4.0)]
         + [("free", L, f) for L in (1.0, 1.5, 2.0, 2.4) for f in ("one", "both")])
WINDOW = (0.003, 0.05)


def pair_constant(h, d, ta, tb, c1: float, window=WINDOW, fifth: bool = False):
    """The ``h**4`` constant ``A`` of the pair's difference ``d`` (``a - b`` at the depths
    ``h``) on top of the resummed two terms, the log coefficient held at ``c1 dS3/2``: ``d - law
    = (A + (c1 dS3/2) ln(1/h)) h**4``, ``A`` fitted by least squares relative to ``h**2``.
    ``fifth``: with a free ``C5 h**5`` beside it; returns ``(A, C5)``."""
    m = (h >= window[0]) & (h <= window[1])
    hm = h[m]
    dS3 = ta.degree3_amplitude - tb.degree3_amplitude
    law = ta.energy_zero_strain(hm, 0.0, resummed=True) - tb.energy_zero_strain(hm, 0.0, resummed=True)
    y = (d[m] - law) / hm**4 - 0.5 * c1 * dS3 * np.log(1.0 / hm)
    if not fifth:
        return float(np.sum(y * hm**4) / np.sum(hm**4))
    co, *_ = np.linalg.lstsq(np.column_stack([hm**2, hm**3]), y * hm**2, rcond=None)
    return float(co[0]), float(co[1])


def implied_cutoff(A: float, dS3: float, c0: float, c1: float) -> float:
    """The ``l`` of ``A = (dS3/2) (c0 + c1/4 + c1 ln l)`` (the energy-route form of
    :meth:`~sulcasym.theory.next_order.NextOrderResult.degree3_term`)."""
    return float(np.exp((A / (0.5 * dS3) - c0 - 0.25 * c1) / c1))


def implied_kappa3(A: float, ta, tb) -> float:
    """The ``kappa_3`` of ``A = (dS3/2) kappa_3 + dC_J`` (the energy-route form of
    :meth:`~sulcasym.theory.next_order.NextOrderResult.quartic_term`, the outer cubic energy's
    coefficient ``C_J`` computed)."""
    dS3 = ta.degree3_amplitude - tb.degree3_amplitude
    return (A - (ta.cubic_energy_coefficient - tb.cubic_energy_coefficient)) / (0.5 * dS3)


#: The wider window of the fits with an ``h**5`` term (which the narrow one cannot resolve).
WIDE = (0.003, 0.08)


def lever_pairs(runs, theory: Theory, amplitude: str):
    """The pairs of :func:`branch_pairs.pairs` whose difference in the theory's attribute
    ``amplitude`` is at least 1: ``(label, key_a, key_b, theory_a, theory_b, difference, h,
    eps_0,a - eps_0,b)``."""
    for label, ka, kb in pairs(runs):
        ta, tb = theory[ka[:3]], theory[kb[:3]]
        dA = getattr(ta, amplitude) - getattr(tb, amplitude)
        if abs(dA) >= 1.0:
            yield (label, ka, kb, ta, tb, dA) + pair_difference(runs, ka, kb)


def pair_fits(runs, theory: Theory, c0: float, c1: float) -> list:
    """Per pair with ``|dS3| >= 1``: ``(label, key_a, key_b, A, l, gamma, kappa_3, kappa_3
    with an h**5 term over WIDE, its C5/(dS3/2))``."""
    out = []
    for label, ka, kb, ta, tb, dS3, h, d in lever_pairs(runs, theory, "degree3_amplitude"):
        A = pair_constant(h, d, ta, tb, c1)
        A5, C5 = pair_constant(h, d, ta, tb, c1, WIDE, fifth=True)
        ell = implied_cutoff(A, dS3, c0, c1)
        out.append((label, ka, kb, A, ell, ell / scale(ka[1]), implied_kappa3(A, ta, tb),
                    implied_kappa3(A5, ta, tb), C5 / (0.5 * dS3)))
    return out


def degree4_fits(runs, theory: Theory, kappa3: float, c1: float, l4: float, window=WIDE) -> list:
    """Per pair with ``|dS4| >= 1`` (the degree-4 amplitudes' difference): ``(label, key_a,
    key_b, dS4, lambda4, lambda4 with the log)``, the constant of the pair's ``h**5`` term on
    top of the resummed two terms and the ``h**4`` term at ``kappa3``: ``d - law = (lambda4 -
    l ln(1/h)) dS4 h**5`` with ``l = 0`` and ``l = l4`` (the derived log), least squares
    relative to ``h**2`` over ``window``."""
    out = []
    for label, ka, kb, ta, tb, dS4, h, d in lever_pairs(runs, theory, "degree4_amplitude"):
        m = (h >= window[0]) & (h <= window[1])
        hm = h[m]
        law = (ta.energy_zero_strain(hm, 0.0, resummed=True) + ta.quartic_term(hm, kappa3, c1)
               - tb.energy_zero_strain(hm, 0.0, resummed=True) - tb.quartic_term(hm, kappa3, c1))
        r, w = (d[m] - law) / (dS4 * hm**5), hm**6
        lam = float(np.sum(w * r) / np.sum(w))
        out.append((label, ka, kb, dS4, lam, lam + l4 * float(np.sum(w * np.log(1.0 / hm)) / np.sum(w))))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="+", help="directories with stored simulate --json records")
    p.add_argument("--degree3", default=DEGREE3_DATA, help="JSON of validation/inner_degree3_response.py")
    p.add_argument("--transparent", default=os.path.join(os.path.dirname(DEGREE3_DATA),
                                                         "degree3_response_transparent.json"),
                   help="JSON of validation/inner_degree3_response.py --transparent (optional)")
    p.add_argument("--degree4", default=os.path.join(os.path.dirname(DEGREE3_DATA), "degree4_response.json"),
                   help="JSON of validation/inner_degree4_response.py (optional)")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the tables to FILE, headed by the command that made them")
    args = p.parse_args(argv)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        report(args)


def report(args):
    """Print the tables for the parsed command line ``args`` of :func:`main`."""
    fit = degree3_fit(args.degree3)
    if fit is None:
        raise SystemExit(f"--degree3 {args.degree3}: no such file (run validation/inner_degree3_response.py --out FILE)")
    c = load_cached_constants()
    runs = load_by_mesh(args.dirs)
    theory = Theory(c)
    fits = pair_fits(runs, theory, fit["c0"], fit["c1"])
    used = [f[5] for f in fits]
    k_clamped = inner_kappa3(args.degree3)
    k_transparent = inner_kappa3(args.transparent)
    if k_clamped is None:
        raise SystemExit(f"--degree3 {args.degree3}: no kappa3 (rerun validation/inner_degree3_response.py --out FILE)")
    if not used:
        raise SystemExit("no branch pair on one tip mesh in the stores: see validation/face_difference.py")
    gammas = (float(np.median(used)), min(used), max(used))
    supported = [f[6] for f in fits if f[0].startswith("bonded")]
    kappas = (k_clamped, k_transparent if k_transparent is not None else float("nan"), float(np.median(supported)))
    print(f"c1 = {fit['c1']:+.3f} (derived, 2 a I / m), c0 = {fit['c0']:+.3f} (the discs of "
          f"{repo_path(args.degree3)} at that c1; their own fit: c0 = {fit['c0_measured']:+.3f}, "
          f"c1 = {fit['c1_measured']:+.3f})\n")
    print(f"Each pair's h^4 constant A (on top of the resummed two terms, log coefficient c1 dS3/2 held, window h = "
          f"{WINDOW[0]} .. {WINDOW[1]}) read two ways: as the cutoff l of the degree-3 term, A = (dS3/2) (c0 + c1/4 + "
          f"c1 ln l), gamma = l / min(L/2, 1); and as the crease's constant kappa_3 once the outer cubic energy is "
          f"computed, A = (dS3/2) kappa_3 + dC_J\n")
    print("| pair | L | mesh | dS3 | A | dC_J | l | gamma | kappa_3 | kappa_3 with h^5 (h <= 0.08) | C5/(dS3/2) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for label, k, kb, A, ell, g, q, q5, c5 in fits:
        mesh = f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {k[5]}"
        ta, tb = theory[k[:3]], theory[kb[:3]]
        dS3 = ta.degree3_amplitude - tb.degree3_amplitude
        print(f"| {label} | {k[1]:g} | {mesh} | {dS3:+.2f} | {A:+.2f} | "
              f"{ta.cubic_energy_coefficient - tb.cubic_energy_coefficient:+.2f} | {ell:.3f} | {g:.3f} | {q:+.3f} | "
              f"{q5:+.3f} | {c5:+.1f} |")
    allk = [f[6] for f in fits]
    wide = [f[7] for f in fits if f[1][1] != 2.4]
    print(f"\ngamma: median {gammas[0]:.3f} over {len(used)} pairs, range {gammas[1]:.3f} .. {gammas[2]:.3f}")
    print(f"kappa_3: median {kappas[2]:+.3f} over the {len(supported)} bonded - sliding pairs, range {min(supported):+.3f} .. "
          f"{max(supported):+.3f}; over all {len(allk)} pairs median {np.median(allk):+.3f}, range {min(allk):+.3f} .. "
          f"{max(allk):+.3f}; with an h^5 term over h <= {WIDE[1]}: median {np.median(wide):+.3f}, range "
          f"{min(wide):+.3f} .. {max(wide):+.3f} over the {len(wide)} pairs at L != 2.4")
    print(f"kappa_3 from the inner solver (validation/inner_degree3_response.py, S R^2 = 0.01): {k_clamped:+.3f} "
          f"(clamped arc, {repo_path(args.degree3)})" + (
              f", {k_transparent:+.3f} (arc transparent to the dipole, {repo_path(args.transparent)})"
              if k_transparent is not None else "") + "\n")
    print("Worst |eps_0 - law| / (h^2/|alpha|) for h <= 0.05, each branch's own offset. Degree-3: the resummed two "
          "terms plus the degree-3 term with l = gamma min(L/2, 1), gamma = median (min .. max) over all pairs. h^4 "
          "term: the resummed two terms plus the h^4 term with the outer cubic energy computed and kappa_3 from the "
          "inner solver (clamped or transparent disc: no constant from the FE but the branch's offset), or kappa_3 = "
          "the median over the bonded - sliding pairs only (the unsupported slab's branches and sliding L = 0.5, 1 are "
          "out of sample)\n")
    print("| case | mesh | leading | two terms | two terms resummed | + degree-3 term | + h^4 term, kappa_3 inner, "
          "clamped | + h^4 term, kappa_3 inner, transparent | + h^4 term, kappa_3 supported pairs |")
    print("|---|---|---|---|---|---|---|---|---|")
    l4 = degree4_log_coefficient(c.b, c.eps_c)
    d4 = degree4_fits(runs, theory, k_clamped, fit["c1"], l4)
    bs = [f for f in d4 if f[0].startswith("bonded")]
    lam = (float(np.median([f[4] for f in bs])), float(np.median([f[5] for f in bs])))
    lam_inner = inner_lambda4(args.degree4)
    quintic = ((k_clamped, lam[0], 0.0), (k_clamped, lam[1], l4)) + (
        ((k_clamped, lam_inner, l4),) if lam_inner is not None else ())
    rows = residuals(runs, theory, fit["c0"], fit["c1"], gammas, kappas, quintic, cases=CASES)
    for r in rows:
        k = r["key"]
        mesh = f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {r['fan']}"
        d, qv = r["degree3"], r["quartic"]
        print(f"| {k[0]} L = {k[1]:g}, {k[2]} face{'s' if k[2] == 'both' else ''} | {mesh} | {r['leading']:.3f} | "
              f"{r['two_term']:.3f} | {r['resummed']:.3f} | {d[0]:.3f} ({min(d):.3f} .. {max(d):.3f}) | "
              f"**{qv[0]:.3f}** | **{qv[1]:.3f}** | {qv[2]:.3f} |")
    print(f"\nThe degree-4 term: each pair's h^5 constant on top of the resummed two terms and the h^4 "
          f"term at kappa_3 = {k_clamped:+.3f} (inner, clamped), d - law = (lambda4 - l ln(1/h)) dS4 h^5 over h = "
          f"{WIDE[0]} .. {WIDE[1]}, without the log (l = 0) and with the derived one (l = l4 = b J_q / m = {l4:+.3f}); "
          f"S_4 = a c_4 (NextOrderResult.degree4_amplitude)\n")
    print("| pair | L | mesh | dS4 | lambda4 | lambda4 with the log |")
    print("|---|---|---|---|---|---|")
    for label, k, kb, dS4, a0, a1 in d4:
        print(f"| {label} | {k[1]:g} | {'quick' if k[3] else 'full'} {k[4][0]}, fan {k[5]} | {dS4:+.2f} | {a0:.2f} | "
              f"{a1:.2f} |")
    rest = [f for f in d4 if f[1][1] != 2.4]
    print(f"\nlambda4: median {lam[0]:.2f} over the {len(bs)} bonded - sliding pairs (range {min(f[4] for f in bs):.2f} .. "
          f"{max(f[4] for f in bs):.2f}), {np.median([f[4] for f in rest]):.2f} over the {len(rest)} pairs at L != 2.4 "
          f"(range {min(f[4] for f in rest):.2f} .. {max(f[4] for f in rest):.2f}); with the log: {lam[1]:.2f} "
          f"({min(f[5] for f in bs):.2f} .. {max(f[5] for f in bs):.2f}) and {np.median([f[5] for f in rest]):.2f} "
          f"({min(f[5] for f in rest):.2f} .. {max(f[5] for f in rest):.2f})\n")
    drift = []
    for w in ((0.003, 0.05), (0.003, 0.065), WIDE, (0.003, 0.1)):
        f = [x for x in degree4_fits(runs, theory, k_clamped, fit["c1"], l4, w) if x[1][1] != 2.4]
        drift.append(f"h <= {w[1]:g}: {np.median([x[4] for x in f]):.2f} / {np.median([x[5] for x in f]):.2f}")
    print("Median lambda4 over the pairs at L != 2.4 by window (without / with the log): " + "; ".join(drift) + "\n")
    print(f"Worst |eps_0 - law| / (h^2/|alpha|) for h <= 0.05 as above, with the h^4 term at kappa_3 = {k_clamped:+.3f} "
          f"(inner, clamped) and the degree-4 term at the bonded - sliding pairs' lambda4 (the unsupported slab and "
          f"L <= 1 out of sample)" + (f" and at the inner solver's, {lam_inner:.2f} with the log "
                                     f"({repo_path(args.degree4)}, S R^3 = 0.01, P held, h >= 0.015: no constant "
                                     f"from the FE but the offset)" if lam_inner is not None else "") + "\n")
    print("| case | mesh | + h^4 term | + h^4 + h^5, lambda4 = %.2f | + h^4 + h^5 with the log, lambda4 = %.2f |" % lam
          + (f" + h^4 + h^5 with the log, lambda4 = {lam_inner:.2f} (inner) |" if lam_inner is not None else ""))
    print("|---|---|---|---|---|" + ("---|" if lam_inner is not None else ""))
    for r in rows:
        k = r["key"]
        mesh = f"{'quick' if k[3] else 'full'} {k[4][0]}, fan {r['fan']}"
        print(f"| {k[0]} L = {k[1]:g}, {k[2]} face{'s' if k[2] == 'both' else ''} | {mesh} | {r['quartic'][0]:.3f} | "
              + " | ".join(f"**{v:.3f}**" for v in r["quintic"]) + " |")


if __name__ == "__main__":
    main()

"""Branch differences on one tip mesh: both faces against one face, and one support against another.

Two energy-route branches on the same tip mesh, traced through the same depths, differ at each
depth by what their patterns do differently; the FE's ``eps_c`` error at the top tip cancels
to the extent that it is the same in both cells
(:func:`sulcasym.fe.fits.shared_depth_difference`), so the difference's ``h**2`` and
``h**3`` coefficients are measured with no offset fitted (a fit with a free constant checks
that it cancels). The theory's are ``D = 1/(2 alpha_a) - 1/(2 alpha_b)`` and ``K = kappa_E,a -
kappa_E,b``, split into a depth part and a quadrupole part ``b dMq``. Pairs: both faces minus
one face of the unsupported slab (what the bottom face's creases do to the top crease), free
minus sliding with one face (at ``L <= 1`` a control: the support hardly matters, so ``D`` and
``K`` must be near zero) and bonded minus sliding. For each pair with a lever ``|dMq| >= 0.2``
the table also gives the ``b`` that would make the theory's ``K`` the FE's.

Each directory is searched for stored ``simulate --json`` records (``*.json`` with a
``branch``); branches pair up when they have the same period, mesh resolution and top-tip mesh
(the bottom corner's refinement differs between a one-face and a both-faces cell by design).
For each pair the resolved difference fits (:func:`sulcasym.fe.fits.resolved_fits`, extra
powers by AICc, windows ``h_hi = 0.04 .. 0.1``) give the median and range of ``D`` and ``K``; a
second table lists the differences themselves at stored depths (no fit). A third tests the
degree-3 term beyond ``kappa`` (docs/next_order.md, "Beyond kappa"): the coefficient of ``h**4
ln(1/h)`` predicted from the spectral ``dS_3`` and the derived log slope ``c1 = 2 a I / m``
(:func:`inner.sulcus.far_field_response.degree3_log_slope`; ``--degree3``, the output of
``validation/inner_degree3_response.py``, default the committed
``docs/data/next_order/degree3_response.json``, gives the measured one for comparison) against
the FE's, and the FE's cubic with that coefficient held.

    python validation/face_difference.py [DIR ...] [--store runs/face-difference] [--run] [--degree3 FILE]
                                         [--markdown docs/data/next_order/face_difference.md]

Takes seconds from stored branches. ``--run`` first computes, into ``--store``, the branches the
table uses that the store lacks (serially, one thread each): the unsupported slab at ``L = 1,
1.5, 2, 2.4`` with one face and both faces and the sliding slab at ``L = 1, 1.5, 2`` on the
default full mesh, the ``L = 1`` and 1.5 pairs on ``n_seg = 12`` and the ``L = 1.5`` ones on
``n_seg = 16``, 3-50 minutes each on one core (about three hours in all). The bonded-minus-sliding pairs and the quick-mesh pairs
come from other stores given as ``DIR``: the Fig. 1c sweep's with the next-order sweep
(``docs/data/next_order_sweep.toml``), the unit-fan cells' (``validation/unit_fan_cells.py``)
and the ``n_seg = 12`` cells' (``validation/tip_mesh_refinement.py``). See docs/next_order.md,
"Both faces against one face"; the output is docs/data/next_order/face_difference.md
(``--markdown``). The pairing is :mod:`branch_pairs`, the degree-3 constants
:mod:`higher_order_terms`, beside this script.
"""

from __future__ import annotations

import argparse

import numpy as np

from branch_pairs import load_by_mesh, pair_difference, pairs
from fe_branches import run_specs
from higher_order_terms import DEGREE3_DATA, degree3_fit
from provenance import markdown_output, repo_path
from sulcasym.fe.fits import difference_fit, resolved_fits
from sulcasym.theory.next_order import next_order


def theory_parts(ka, kb) -> dict:
    """The theory's energy-route ``D`` (of ``1/(2 alpha)``), ``K`` (of ``kappa_E = kappa_depth/2
    + b Mq``), ``K``'s depth and quadrupole parts, the lever ``dMq`` and ``|alpha|`` of the first
    branch, for a pair of keys."""
    ta, tb = next_order(ka[1], ka[0], ka[2]), next_order(kb[1], kb[0], kb[2])
    dmq = ta.quadrupole_strain - tb.quadrupole_strain
    k_depth = 0.5 * (ta.kappa_depth - tb.kappa_depth)
    return {"D": 0.5 / ta.alpha - 0.5 / tb.alpha, "K": k_depth + ta.b * dmq, "K_depth": k_depth,
            "K_quad": ta.b * dmq, "dMq": dmq, "alpha_a": abs(ta.alpha),
            "dS3": ta.degree3_amplitude - tb.degree3_amplitude}


LOG_WINDOWS = (0.04, 0.05, 0.08)


def log_term_fits(h, d, t: dict, c1: float, h_lo: float = 0.003) -> dict:
    """The difference against the theory's ``D h**2 + K h**3`` plus the degree-3 term
    ``h**4 (A + B ln(1/h))`` (docs/next_order.md, "Beyond kappa"), whose log coefficient the
    theory predicts, ``B = c1 dS3 / 2`` (``c1`` of ``validation/inner_degree3_response.py``),
    and whose constant ``A`` it does not. Per window ``[h_lo, h_hi]``: ``B_fe`` with ``D`` and
    ``K`` held at the theory's (``A``, ``B`` free), and ``K_fe`` with ``D`` and ``B`` held
    (``K``, ``A`` free), and ``K``, ``B`` with all three free (``K`` and ``B`` trade against
    each other then), with the rms of the ``K``-held fit over that of the all-free one.
    Returns ``B_pred`` and ``(median, min, max)`` of each over the windows (the cutoff that
    ``A`` implies: ``validation/degree3_residuals.py``)."""
    b_pred = 0.5 * c1 * t["dS3"]
    bs, ks, kf, bf, rr = [], [], [], [], []
    for hi in LOG_WINDOWS:
        m = (h >= h_lo) & (h <= hi)
        if m.sum() < 5:
            continue
        hm, y = h[m], d[m] / h[m] ** 2 - t["D"]
        L = hm**2 * np.log(1.0 / hm)
        X = np.column_stack([hm**2, L])
        c, *_ = np.linalg.lstsq(X, y - t["K"] * hm, rcond=None)
        bs.append(float(c[1]))
        rms_held = float(np.sqrt(np.mean((X @ c - (y - t["K"] * hm)) ** 2)))
        c, *_ = np.linalg.lstsq(np.column_stack([hm, hm**2]), y - b_pred * L, rcond=None)
        ks.append(float(c[0]))
        X = np.column_stack([hm, hm**2, L])
        c, *_ = np.linalg.lstsq(X, y, rcond=None)
        kf.append(float(c[0]))
        bf.append(float(c[2]))
        rr.append(rms_held / max(float(np.sqrt(np.mean((X @ c - y) ** 2))), 1e-300))
    stat = lambda v: (float(np.median(v)), float(min(v)), float(max(v))) if v else (np.nan,) * 3
    return {"B_pred": b_pred, "B_fe": stat(bs), "K_fe": stat(ks), "K_all_free": stat(kf), "B_all_free": stat(bf),
            "rms_ratio": stat(rr)}


def analyse(runs: dict, ka, kb) -> dict:
    """One pair's energy-route difference at the shared depths (``h``, ``d``), the theory's
    coefficients and the resolved difference fits, without and with a free constant. (The
    branch route fails the control pair, its ``K`` off by 4-120 times the energy
    route's error there, so it is not used.)"""
    h, d = pair_difference(runs, ka, kb)
    out = {"h": h, "d": d, "n_shared": int(h.size), "h_max": float(h.max()), "theory": theory_parts(ka, kb)}
    for name, const in (("fit", False), ("fit_with_constant", True)):
        fits = resolved_fits(lambda w, n: difference_fit(h, d, w, n, constant=const))
        out[name] = {q: (float(np.median(v)), float(min(v)), float(max(v)))
                     for q, v in ((q, [f["fit"][q] for f in fits]) for q in ("D", "K", "offset"))}
        out[name]["n_extra"] = [f["n_extra"] for f in fits]
    return out


RUN_CASES = ([("free", L, f, 8) for L in (1.0, 1.5, 2.0, 2.4) for f in ("one", "both")]
             + [("sliding", L, "one", 8) for L in (1.0, 1.5, 2.0)]
             + [(s, 1.0, f, 12) for s, f in (("free", "one"), ("free", "both"), ("sliding", "one"))]
             + [(s, 1.5, f, n) for n in (12, 16) for s, f in (("free", "one"), ("free", "both"), ("sliding", "one"))])


def run_missing(store: str) -> None:
    """Compute the branches of ``RUN_CASES`` that ``store`` lacks (default full mesh, or
    ``n_seg = 12``)."""
    from inner.slab.simulation import SimulationSpec

    run_specs(store, [(SimulationSpec(support=s, L=L, faces=f, quick=False, n_seg=n),
                       f"{s}_L{L:g}_{f}_n{n}.json") for s, L, f, n in RUN_CASES])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="*", help="more directories with stored simulate --json records")
    p.add_argument("--store", default="runs/face-difference", help="where --run keeps the branches it computes")
    p.add_argument("--run", action="store_true", help="compute the missing branches first")
    p.add_argument("--degree3", default=DEGREE3_DATA,
                   help="JSON of validation/inner_degree3_response.py: its c1 (log slope) for the third table")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the tables to FILE, headed by the command that made them")
    args = p.parse_args(argv)
    if args.run:
        run_missing(args.store)
    dirs = list(args.dirs) + [args.store]
    runs = load_by_mesh(dirs)
    found = pairs(runs)
    if not found:
        raise SystemExit(f"no pair of branches on the same mesh in {', '.join(dirs)} (use --run)")

    results = [(label, ka, analyse(runs, ka, kb)) for label, ka, kb in found]
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        print_fits(results)
        print_raw(results)
        fit = degree3_fit(args.degree3)
        if fit is None:
            print(f"\n(no {repo_path(args.degree3)}: for the degree-3 table run validation/inner_degree3_response.py "
                  f"--out FILE and pass --degree3 FILE)")
        else:
            print_log_term(results, fit, args.degree3)


def print_log_term(results, fit: dict, path: str):
    """The third table: the degree-3 term's log coefficient, predicted and fitted
    (:func:`log_term_fits`), and the quadrupole strength the cubic then implies
    (:func:`implied_b`), for every pair with ``|dS3| >= 1``
    (the ratio only where ``|B| >= 2``: below, e.g. the control pair, it is noise)."""
    c1 = fit["c1"]
    print(f"\nThe degree-3 term h^4 (A + B ln(1/h)): B predicted = c1 dS3 / 2 with the derived c1 = 2 a I / m = "
          f"{c1:+.3f} (the inner solver measures {fit['c1_measured']:+.3f}, {repo_path(path)}); "
          f"B fitted with D, K held at the theory's; K fitted with D, B held (windows h_hi = "
          f"{', '.join(map(str, LOG_WINDOWS))}; median (min .. max))\n")
    print("| pair | L | mesh | dS3 | B predicted | B FE, K held | FE / predicted | K FE, B held | K theory "
          "| b implied, B held | all free: K; B | rms, K held / all free |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, ka, r in results:
        t = r["theory"]
        if abs(t["dS3"]) < 1.0:
            continue
        f = log_term_fits(r["h"], r["d"], t, c1)
        mesh = f"{'quick' if ka[3] else 'full'} {ka[4][0]}, fan {ka[5]}"
        print(f"| {label} | {ka[1]:g} | {mesh} | {t['dS3']:+.2f} | {f['B_pred']:+.1f} | {rng(f['B_fe'], '+.1f')} | "
              f"{f['B_fe'][0] / f['B_pred'] if abs(f['B_pred']) >= 2.0 else float('nan'):.2f} | {rng(f['K_fe'], '+.2f')} | {t['K']:+.3f} | "
              f"{implied_b(t, {'K': f['K_fe']})} | {rng(f['K_all_free'], '+.2f')}; {rng(f['B_all_free'], '+.1f')} | "
              f"{rng(f['rms_ratio'], '.1f')} |")


def rng(t, fmt):
    """``median (min .. max)`` of a ``(median, min, max)`` triple."""
    return f"{t[0]:{fmt}} ({t[1]:{fmt}} .. {t[2]:{fmt}})"


RAW_DEPTHS = (0.003, 0.005, 0.01, 0.02, 0.03, 0.05)


def print_raw(results):
    """The differences themselves, no fit: ``d/h**2`` at the stored depths nearest to
    ``RAW_DEPTHS``, the theory's ``D + K h``, the gap in units of ``h**2/|alpha|`` (of the first
    branch of the pair) and the local slope of ``d/h**2`` between neighbouring listed depths
    (a model-free estimate of ``K`` there; the theory's is ``K``)."""
    print("\nThe differences at stored depths (no fit): d/h^2 FE / theory (D + K h); gap in units of "
          "h^2/|alpha|; local slope of d/h^2 (theory: K)\n")
    print("| pair | L | mesh | " + " | ".join(f"h ~ {x:g}" for x in RAW_DEPTHS) + " |")
    print("|---|---|---|" + "---|" * len(RAW_DEPTHS))
    for label, ka, r in results:
        t, h, d = r["theory"], r["h"], r["d"]
        alpha_a = t["alpha_a"]
        idx = sorted({int(np.argmin(np.abs(h - x))) for x in RAW_DEPTHS})
        cells, prev = [], None
        for i in idx:
            y, th = d[i] / h[i] ** 2, t["D"] + t["K"] * h[i]
            slope = "" if prev is None else f"; slope {(y - prev[1]) / (h[i] - prev[0]):+.2f}"
            cells.append(f"h {h[i]:.4f}: {y:+.4f} / {th:+.4f}; gap {(y - th) * alpha_a:+.3f}{slope}")
            prev = (h[i], y)
        mesh = f"{'quick' if ka[3] else 'full'} {ka[4][0]}, fan {ka[5]}"
        print(f"| {label} | {ka[1]:g} | {mesh} | " + " | ".join(cells) + " |")


def print_fits(results):
    """The markdown table of the resolved difference fits (:func:`analyse`) of every pair."""
    print("\nenergy route: D of 1/(2 alpha), K of kappa_E\n")
    print("| pair | L | mesh (n_seg, r_min, aspect) | shared depths | D theory / FE | K theory (depth + quadrupole) "
          "/ FE | extra powers | with a free constant: D; K; constant | b implied (no constant; with); dMq |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, ka, r in results:
        t, f, g = r["theory"], r["fit"], r["fit_with_constant"]
        mesh = f"{'quick' if ka[3] else 'full'} {ka[4]}, fan {ka[5]}"
        print(f"| {label} | {ka[1]:g} | {mesh} | {r['n_shared']} (h <= {r['h_max']:.2f}) | {t['D']:+.4f} / "
              f"{rng(f['D'], '+.4f')} | {t['K']:+.3f} ({t['K_depth']:+.3f} {t['K_quad']:+.3f}) / {rng(f['K'], '+.3f')} | "
              f"{'/'.join(map(str, f['n_extra']))} | {rng(g['D'], '+.4f')}; {rng(g['K'], '+.3f')}; "
              f"{rng(g['offset'], '+.1e')} | {implied_b(t, f)}; {implied_b(t, g)}; {t['dMq']:+.2f} |")


def implied_b(t: dict, fit: dict) -> str:
    """The quadrupole strength that would make the theory's ``K`` equal the FE's, ``(K_fe -
    K_depth) / dMq`` (``K_quad = b dMq``): at the median ``K`` and over its range across the
    windows; ``-`` where the pair's lever ``|dMq|`` is below 0.2. With ``dMq``, so that the
    range can be read against it (the spread of ``b`` is that of ``K`` over ``|dMq|``)."""
    dmq = t["dMq"]
    if abs(dmq) < 0.2:
        return "-"
    med, lo, hi = ((k - t["K_depth"]) / dmq for k in fit["K"])
    lo, hi = min(lo, hi), max(lo, hi)
    return f"{med:+.2f} ({lo:+.2f} .. {hi:+.2f})"


if __name__ == "__main__":
    main()

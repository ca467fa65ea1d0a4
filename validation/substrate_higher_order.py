"""The film on a substrate near the pole of alpha: the FE branches against the law with every computed term.

Scaling: film thickness 1 and modulus 1, substrate modulus ratio ``R`` and depth ``D`` on a
rigid base, ``L`` the reference period; strains nominal; residuals in units of ``h**2/|alpha|``.

Near the period ``L_p`` where ``1/alpha`` crosses zero (:func:`sulcasym.theory.film.alpha_poles`)
the leading term ``h**2/(2 alpha)`` of ``eps_0 - eps_c`` is small, while the ``h**4`` and ``h**5``
terms are not: in units of the leading term they grow like ``alpha h**2``. For each stored branch
(default ``docs/data/substrate_fe/*.json``, ``python validation/substrate_slab_fe.py R D L
[--full] --json FILE``) this prints

- where it lies: ``L/L_p``, ``alpha``, the film's lowest linear threshold in the cell (its
  wrinkling strain, :func:`sulcasym.theory.thresholds.linear_thresholds`) and the outer problem's
  strain dependence ``A'`` with its size at ``h = 0.05``, ``|A'| h**2 / 4``;
- the ``h**4`` and ``h**5`` terms at ``h = 0.05`` in units of ``h**2/|alpha|``
  (:class:`sulcasym.theory.depth.CreaseLaw` on the film's pattern; the outer cubic energy ``J``
  is integrated over the film's cell, the substrate's part of it left out);
- ``alpha`` of the FE: the standard fit of ``simulate`` (its ``eps_c`` free, ``h`` up to 0.1),
  and fitted over ``h <= 0.05`` with the branch's offset fixed (the resolved fits' tip threshold
  error, as for the slabs), the leading term alone and with the computed higher terms held;
- the worst residual for ``h <= 0.05`` of the leading order, the two terms (resummed), with the
  ``h**4`` term and with every computed term.

    python validation/substrate_higher_order.py [FILE ...] [--markdown FILE]

Takes a few seconds.
"""

from __future__ import annotations

import argparse
import glob
import json
import os

import numpy as np

from pooled_fits import resolved_table
from provenance import markdown_output, repo_path
from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient
from outer.substrate import Substrate
from sulcasym.constants import load_cached_constants
from sulcasym.theory.depth import CreaseLaw
from sulcasym.theory.film import alpha_poles
from sulcasym.theory.next_order import next_order, with_cubic
from sulcasym.theory.thresholds import N_HARMONICS, linear_thresholds

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "data", "substrate_fe")
LAWS = (("leading", ("leading",)), ("two terms", ("leading", "quadrupole")),
        ("+ h^4", ("leading", "quadrupole", "h4")), ("all terms", ("leading", "quadrupole", "h4", "h5")))


def film_law(d: dict, c) -> CreaseLaw:
    """The law with every computed term for the film of the record ``d``."""
    n = with_cubic(next_order(d["L"], Substrate(d["R"], d["D"]), "one", c), c)
    return CreaseLaw(n, c, degree3_log_slope(c.a, c.eps_c), degree4_log_coefficient(c.b, c.eps_c))


def branch(d: dict, c, poles: dict) -> dict:
    """The measures of one stored branch (module notes)."""
    law = film_law(d, c)
    n = law.next_order
    h = np.array([p["h"] for p in d["branch"]], dtype=float)
    eps0 = np.array([np.nan if p["eps_energy_zero"] is None else p["eps_energy_zero"] for p in d["branch"]], dtype=float)
    ok = np.isfinite(h) & np.isfinite(eps0)
    h, eps0 = h[ok], eps0[ok]
    offset = resolved_table([("substrate", d["L"], "one", d["quick"])], [n], [(h, eps0, n.alpha, n.kappa_energy_route)],
                            c.eps_c)["offset"]
    m = h <= 0.05 + 1e-12
    hm, y = h[m], eps0[m] - offset - c.eps_c
    unit = hm**2 / abs(n.alpha)
    T = law._terms(hm)
    worst = {name: float(np.max(np.abs((y - sum(T[k] for k in keys)) / unit))) for name, keys in LAWS}
    x2 = n.inner_depth(hm) ** 2 / 2

    def fitted(rhs):  # 1/alpha by least squares in units of the leading term
        w = 1.0 / unit**2
        return float(np.sum(w * x2 * x2) / np.sum(w * x2 * rhs))

    key = (d["R"], d["D"])
    if key not in poles:
        poles[key] = alpha_poles(Substrate(d["R"], d["D"]), c)
    Lp = min((p for p in poles[key] if p > d["L"]), default=float("nan"))
    t = linear_thresholds(d["L"], Substrate(d["R"], d["D"]), N_HARMONICS)
    h5 = np.array([0.05])
    T5 = law._terms(h5)
    u5 = 0.05**2 / abs(n.alpha)
    return {"R": d["R"], "D": d["D"], "L": d["L"], "quick": d["quick"], "alpha": n.alpha, "L_p": Lp,
            "wrinkling": t.buckling.eps if t.buckling is not None else float("nan"),
            "A_prime": n.inverse_alpha_strain_derivative, "strain_dependence": abs(n.inverse_alpha_strain_derivative) * 0.05**2 / 4,
            "h4": float(T5["h4"][0] / u5), "h5": float(T5["h5"][0] / u5), "alpha_fe_simulate": d["alpha_fe_energy"],
            "alpha_fe_leading": fitted(y), "alpha_fe_held": fitted(y - T["quadrupole"] - T["h4"] - T["h5"]),
            "offset": offset, "worst": worst}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="*", help="JSON of validation/substrate_slab_fe.py (default: docs/data/substrate_fe)")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the tables to FILE, headed by the command that made it")
    args = p.parse_args(argv)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        report(args.files or sorted(glob.glob(os.path.join(DATA, "*.json"))))


def report(files):
    """Print the tables for the records ``files``."""
    c = load_cached_constants()
    poles = {}
    rows = sorted((branch(json.load(open(f)), c, poles) for f in files), key=lambda r: (-r["R"], r["L"], r["quick"]))
    print("Branches: " + ", ".join(f"`{repo_path(f)}`" for f in files) + "\n")
    print("Where each branch lies; the h^4 and h^5 terms at h = 0.05 in units of h^2/|alpha|; eps_c = "
          f"{c.eps_c:.5f}\n")
    print("| R | D | L | mesh | L / L_p | alpha | the cell's wrinkling strain | A' | abs(A') h^2/4 at h = 0.05 "
          "| h^4 term | h^5 term |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        lp = "" if np.isnan(r["L_p"]) else f"{r['L'] / r['L_p']:.2f}"
        print(f"| {r['R']:g} | {r['D']:g} | {r['L']:g} | {'quick' if r['quick'] else 'full'} | {lp} | {r['alpha']:.3f} | "
              f"{'none below eps_B' if np.isnan(r['wrinkling']) else format(r['wrinkling'], '.4f')} | {r['A_prime']:+.2f} | {r['strain_dependence']:.4f} | {r['h4']:+.3f} | {r['h5']:+.3f} |")
    print("\nalpha of the FE against the theory: simulate's standard fit (eps_c free, h up to 0.1), and over h <= 0.05 "
          "with the branch's own offset fixed, the leading term alone and with the computed higher terms held; "
          "the worst |eps_0 - law| / (h^2/|alpha|) for h <= 0.05 with that offset\n")
    print("| R | D | L | mesh | offset | alpha_fe, simulate | alpha_fe, leading, h <= 0.05 | alpha_fe, higher terms held | "
          + " | ".join(f"worst, {name}" for name, _ in LAWS) + " |")
    print("|---|---|---|---|---|---|---|---|" + "---|" * len(LAWS))
    for r in rows:
        pct = lambda v: f"{v:.3f} ({v / r['alpha'] - 1:+.1%})"
        print(f"| {r['R']:g} | {r['D']:g} | {r['L']:g} | {'quick' if r['quick'] else 'full'} | {r['offset']:+.2e} | "
              f"{pct(r['alpha_fe_simulate'])} | {pct(r['alpha_fe_leading'])} | {pct(r['alpha_fe_held'])} | "
              + " | ".join(f"{r['worst'][name]:.3f}" for name, _ in LAWS) + " |")


if __name__ == "__main__":
    main()

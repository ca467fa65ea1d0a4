"""Narrow sliding cells: the residual of the law with every computed term as a function of h/L.

Scaling: lengths by the slab thickness (``h`` the crease depth, ``L`` the reference period),
strains nominal; residuals in units of ``h**2/|alpha|``.

A sliding cell with ``L <= 1`` has its bottom out of reach of the period's field (``e^-12.6`` at
``L = 0.5``), so it is a row of creases on a half-space, whose only length is ``L``: the law's
terms and the finite elements' residual are then functions of ``h/L`` (up to the logarithms of
the inner constants). For the stored branches (default ``docs/data/narrow_cells/*.json``,
``sulcasym simulate --support sliding --L L --json``) this prints, each branch with its own
offset (the resolved fits' tip threshold error, as in ``validation/degree3_residuals.py``):

- per cell: ``alpha``, the offset, the worst residual of the two terms (resummed) and of the law
  with every computed term (:class:`sulcasym.theory.depth.CreaseLaw`, the cached constants) for
  ``h <= 0.05`` and for ``h <= h_max`` (:func:`sulcasym.theory.depth.depth_limit`), and there the
  worst ratio of the residual to the law's error estimate plus the FE's own error (1.8% of the
  leading term), with the offset fitted to the law (:func:`sulcasym.theory.depth.record_check`,
  the check of ``tests/theory/test_depth_fe.py``);
- the residual interpolated at fixed ``h/L`` in every cell (the collapse), the power law of the
  pooled residual in ``h/L`` and the ``h/L`` at which it reaches the 4.1% the law holds to
  elsewhere;
- the terms that are not the cause: the outer problem's strain dependence ``|A'| h**2 / 4`` and
  the flat slab's lowest linear threshold.

    python validation/narrow_cell_range.py [FILE ...] [--markdown FILE]

Takes a few seconds.
"""

from __future__ import annotations

import argparse
import glob
import json
import os

import numpy as np

from fe_branches import arrays
from pooled_fits import resolved_table
from provenance import markdown_output, repo_path
from sulcasym.constants import load_cached_constants
from sulcasym.theory import alpha
from sulcasym.theory.depth import record_check
from sulcasym.theory.thresholds import N_HARMONICS, linear_thresholds

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "data", "narrow_cells")
#: The FE's own relative error of the leading term (tests/theory/test_depth_fe.py, fe_mesh_error).
FE_ERROR = 0.018
#: The worst residual of the law with every computed term elsewhere (docs/next_order.md).
ELSEWHERE = 0.041
GRID = (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1)


def cell(rec, c) -> dict:
    """The residuals of one stored branch (module notes)."""
    L = float(rec["L"])
    law = alpha(L, "sliding", "one", c).crease_law
    th = law.next_order
    h, _, eps0, _ = arrays(rec)
    ok = np.isfinite(h) & np.isfinite(eps0)
    h, eps0 = h[ok], eps0[ok]
    offset = resolved_table([("sliding", L, "one", bool(rec["quick"]))], [th],
                            [(h, eps0, th.alpha, th.kappa_energy_route)], c.eps_c)["offset"]
    y = eps0 - offset
    unit = h**2 / abs(th.alpha)
    two = (y - th.energy_zero_strain(h, c.eps_c, resummed=True)) / unit
    full = (y - law.energy_zero_strain(h)) / unit
    chk = record_check(rec, law)  # the offset fitted to the law, as tests/theory/test_depth_fe.py does
    ratio = np.abs(chk.residual) / (chk.error + FE_ERROR * chk.unit / 2)
    m5, mr = h <= 0.05 + 1e-12, h <= law.h_max + 1e-12
    return {"L": L, "alpha": th.alpha, "offset": offset, "h": h, "x": h / L, "two": two, "full": full,
            "h_max": law.h_max, "worst_two": float(np.max(np.abs(two[m5]))), "worst_full": float(np.max(np.abs(full[m5]))),
            "worst_full_range": float(np.max(np.abs(full[mr]))), "worst_ratio": float(np.max(ratio)),
            "strain_dependence": abs(th.inverse_alpha_strain_derivative) * law.h_max**2 / 4,
            "A_prime": th.inverse_alpha_strain_derivative}


def collapse(cells) -> dict:
    """The residual at fixed ``h/L`` per cell, the pooled power law over ``0.03 <= h/L <= 0.1`` and the
    ``h/L`` at which the pooled residual reaches :data:`ELSEWHERE`."""
    at = {k["L"]: [float(np.interp(x, k["x"], k["full"])) if k["x"].min() <= x <= k["x"].max() else float("nan")
                   for x in GRID] for k in cells}
    xs = np.concatenate([k["x"] for k in cells])
    rs = np.concatenate([k["full"] for k in cells])
    m = (xs >= 0.03) & (xs <= 0.1) & (rs > 0)
    p, lnC = np.polyfit(np.log(xs[m]), np.log(rs[m]), 1)
    return {"at": at, "power": float(p), "coefficient": float(np.exp(lnC)),
            "reach": float((ELSEWHERE / np.exp(lnC)) ** (1.0 / p)), "n": int(m.sum())}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="*", help="simulate --json records of sliding cells (default: docs/data/narrow_cells)")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the tables to FILE, headed by the command that made it")
    args = p.parse_args(argv)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        report(args.files or sorted(glob.glob(os.path.join(DATA, "*.json"))))


def report(files):
    """Print the tables for the records ``files``."""
    c = load_cached_constants()
    recs = [json.load(open(f)) for f in files]
    cells = sorted((cell(r, c) for r in recs if r.get("support") == "sliding"), key=lambda k: k["L"])
    if not cells:
        raise SystemExit("no sliding branch in " + " ".join(repo_path(f) for f in files))
    print("Branches: " + ", ".join(f"`{repo_path(f)}`" for f in files) + "\n")
    print("Each branch with its own offset; residuals |eps_0 - law| / (h^2/|alpha|); 'all terms' is the law of "
          "`sulcasym depth` (cached kappa_3, lambda4); h_max = min(0.05, L/18)\n")
    print("| L | alpha | offset | worst two terms resummed, h <= 0.05 | worst all terms, h <= 0.05 | h_max | "
          "worst all terms, h <= h_max | worst residual / (estimate + FE error), h <= h_max, offset fitted to the law |")
    print("|---|---|---|---|---|---|---|---|")
    for k in cells:
        print(f"| {k['L']:g} | {k['alpha']:.4f} | {k['offset']:+.2e} | {k['worst_two']:.3f} | {k['worst_full']:.3f} | "
              f"{k['h_max']:.4f} | {k['worst_full_range']:.3f} | {k['worst_ratio']:.2f} |")
    col = collapse(cells)
    print("\nThe residual of the law with every computed term at fixed h/L (interpolated between branch points)\n")
    print("| L | " + " | ".join(f"h/L = {x:g}" for x in GRID) + " |")
    print("|---|" + "---|" * len(GRID))
    for k in cells:
        print(f"| {k['L']:g} | " + " | ".join("" if np.isnan(v) else f"{v:+.3f}" for v in col["at"][k["L"]]) + " |")
    spread = [np.nanmax(v) - np.nanmin(v) for v in zip(*col["at"].values()) if np.sum(np.isfinite(v)) >= 2]
    print(f"\nPooled over {len(cells)} cells ({col['n']} points with 0.03 <= h/L <= 0.1): residual = "
          f"{col['coefficient']:.1f} (h/L)^{col['power']:.2f}; it reaches {ELSEWHERE} (the worst elsewhere) at "
          f"h/L = {col['reach']:.4f}, i.e. h = {col['reach']:.4f} L. Spread between the cells at one h/L: "
          f"{min(spread):.3f} .. {max(spread):.3f}.")
    print("\nNot the cause: the outer problem's strain dependence at h_max, |A'| h_max^2 / 4 = "
          + ", ".join(f"{k['strain_dependence']:.4f} (L = {k['L']:g}, A' = {k['A_prime']:+.2f})" for k in cells)
          + "; the flat slab's lowest linear threshold: "
          + ", ".join(_threshold(k["L"]) for k in cells) + ".")


def _threshold(L: float) -> str:
    t = linear_thresholds(L, "sliding", N_HARMONICS)
    return (f"none below eps_B = {t.eps_biot:.4f} (L = {L:g})" if t.buckling is None
            else f"{t.buckling.eps:.4f} (L = {L:g})")


if __name__ == "__main__":
    main()

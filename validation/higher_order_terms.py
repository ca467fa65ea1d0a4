"""The terms beyond the two-term law against stored FE branches: the inner solver's disc constants, and the residuals.

Scaling: lengths by the slab thickness (``h`` the crease depth), strains nominal.

The degree-3 term ``(S_3/2) (c0 + c1/4 + c1 ln(l/h)) h**4``, the ``h**4`` term with the outer
cubic energy and the crease's constant ``kappa_3``, and the degree-4 ``h**5`` term with its
constant ``lambda4`` (:class:`sulcasym.theory.next_order.NextOrderResult`) take their constants from
the isolated sulcus in a disc: the committed outputs of ``validation/inner_degree3_response.py``
(:func:`degree3_fit`, :func:`inner_kappa3`) and ``validation/inner_degree4_response.py``
(:func:`inner_lambda4`). :func:`residuals` is the worst ``|eps_0 - law| / (h**2/|alpha|)`` for
``h <= 0.05`` of each stored branch, with the branch's own offset (its tip's ``eps_c`` error).
"""

from __future__ import annotations

import json
import os

import numpy as np

from fe_branches import arrays, record_fan
from pooled_fits import resolved_table
from sulcasym.theory.next_order import next_order

#: The committed output of ``validation/inner_degree3_response.py`` (the default ``--degree3``).
DEGREE3_DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "data", "next_order",
                            "degree3_response.json")


def degree3_fit(path: str) -> dict | None:
    """The degree-3 constants: ``c1`` derived (:func:`inner.sulcus.far_field_response.
    degree3_log_slope`, ``2 a I / m``) and ``c0`` from the inner solver's discs at that ``c1``
    (``c0 = mean(odd/(S h**2) - c1 ln(R/h))`` over the runs at ``S R**2 = 0.01`` of a file of
    ``validation/inner_degree3_response.py``), with the file's own joint fit as
    ``c0_measured``, ``c1_measured``. ``None`` if the file is missing; ``SystemExit`` with one
    sentence if it is not such a file or its field did not follow the strain."""
    from inner.sulcus.far_field_response import degree3_log_slope
    from sulcasym.constants import load_cached_constants

    if not os.path.exists(path):
        return None
    with open(path) as f:
        try:
            data = json.load(f)
            fit = data["fits"]["S R^2 = 0.01"]
            depths = np.array(data["depths"], dtype=float)
            rows = [(float(R), np.array(run["odd_over_S_h2 at S R^2 = 0.01"], dtype=float))
                    for R, run in data["runs"].items()]
        except (KeyError, TypeError, ValueError) as e:
            raise SystemExit(f"--degree3 {path}: not an output of validation/inner_degree3_response.py ({e!r})")
    if data.get("field") != "following eps":
        raise SystemExit(f"--degree3 {path}: the field must follow the strain (a run without --fixed)")
    c = load_cached_constants()
    c1 = degree3_log_slope(c.a, c.eps_c)
    c0 = float(np.mean(np.concatenate([y - c1 * np.log(R / depths) for R, y in rows])))
    return {"c0": c0, "c1": c1, "c0_measured": float(fit["c0"]), "c1_measured": float(fit["c1"])}


def inner_lambda4(path: str) -> float | None:
    """``lambda4`` (with the log, ``P`` held) at ``S R**3 = 0.01`` and ``h >= 0.015`` of a file of
    ``validation/inner_degree4_response.py`` (``None`` if missing)."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = json.load(f).get("fits", {}).get("S R^3 = 0.01", [])
    return next((r["lambda4"] for r in rows if abs(r["h_min"] - 0.015) < 1e-9), None)


def inner_kappa3(path: str) -> float | None:
    """``kappa_3`` at ``S R**2 = 0.01`` of a file of ``validation/inner_degree3_response.py``
    (``None`` if missing or written before it carried ``kappa3``)."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f).get("fits", {}).get("S R^2 = 0.01", {}).get("kappa3")


def scale(L: float) -> float:
    """``min(L/2, H)`` with ``H = 1``: the length the degree-3 term's cutoff ``l`` is measured in."""
    return min(0.5 * L, 1.0)


class Theory(dict):
    """``next_order(L, support, faces, cubic=True)`` per case, computed once."""

    def __init__(self, constants):
        super().__init__()
        self.constants = constants

    def __missing__(self, key):
        self[key] = next_order(key[1], key[0], key[2], self.constants, cubic=True)
        return self[key]


def residuals(runs, theory: Theory, c0: float, c1: float, gammas, kappas, quintic=(), *, cases) -> list:
    """Per stored branch of ``cases`` (``(support, L, faces)`` keys): the worst residuals for
    ``h <= 0.05`` (own offset), with the degree-3 term at each ``gamma``, with the outer cubic
    energy at each ``kappa_3`` and, for each ``(kappa3, lambda4, l4)`` of ``quintic``, with the
    degree-4 term too; also ``h2_over_alpha``, ``h**2/|alpha|`` at the deepest point (the unit),
    and ``absolute``, the worst ``|eps_0 - law|`` for the resummed two terms, each ``h**4`` and
    each ``h**5`` law."""
    constants = theory.constants
    rows = []
    for k in sorted(runs):
        if (k[0], k[1], k[2]) not in cases:
            continue
        th = theory[k[:3]]
        h, _, eps0, _ = arrays(runs[k])
        t = resolved_table([k], [th], [(h, eps0, th.alpha, th.kappa_energy_route)], constants.eps_c)
        r0 = t["rows"][0]
        m = h <= 0.05
        hm, y = h[m], eps0[m] - t["offset"]
        u = hm**2 / abs(th.alpha)
        base = th.energy_zero_strain(hm, constants.eps_c, resummed=True)
        deg3 = [float(np.max(np.abs((y - base - th.degree3_term(hm, c0, c1, g * scale(k[1]))) / u))) for g in gammas]
        d4 = [y - base - th.quartic_term(hm, q, c1) for q in kappas]
        d5 = [y - base - th.quartic_term(hm, q, c1) - th.quintic_term(hm, lam, l4) for q, lam, l4 in quintic]
        rows.append({"key": k, "fan": record_fan(runs[k]), "leading": r0["worst_leading"],
                     "two_term": r0["worst_two_term"], "resummed": r0["worst_resummed"], "degree3": deg3,
                     "quartic": [float(np.max(np.abs(d / u))) for d in d4],
                     "quintic": [float(np.max(np.abs(d / u))) for d in d5], "h2_over_alpha": float(u.max()),
                     "absolute": [float(np.max(np.abs(d))) for d in [y - base] + d4 + d5]})
    return rows

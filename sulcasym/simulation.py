"""Nonlinear slab simulations compared with the matching theory.

Scaling: lengths by the reference slab thickness; ``h`` the top tip depth; energies per period
(the cell energies of :mod:`inner.slab` doubled) unless said otherwise.

Notes
-----
From a branch (:func:`inner.slab_run.simulate`) the near-threshold fit ``eps = eps_c_fe +
h**2 / alpha_fe`` (:func:`inner.slab_branch.fit_alpha`) is compared with ``alpha(L)`` of the
theory (:func:`sulcasym.theory.alpha`) and ``eps_c_fe`` with the inner ``eps_c``. The energy
``Delta E`` per period is compared with ``Delta E~ L delta**2`` through the least-squares ratio
``E~_fe = sum(E delta**2) / (L sum(delta**4))`` over the points with ``h <= h_energy`` and
``delta = eps - eps_c_fe`` (the FE's own threshold, so that the comparison tests the quadratic
law and its coefficient rather than the threshold).
"""

from __future__ import annotations

import logging
import math
from dataclasses import asdict

import numpy as np

from inner.slab_branch import fit_alpha
from outer.errors import ParameterError

from .constants import InnerConstants
from .theory import alpha as theory_alpha

__all__ = ["compare", "run_comparison", "window_spread"]

log = logging.getLogger(__name__)


def _theory(spec, constants: InnerConstants):
    try:
        r = theory_alpha(spec.L, spec.support, spec.faces, constants)
        return r.alpha, r.reduced_energy, None
    except ParameterError as exc:  # e.g. a free slab already buckled at eps_c
        return float("nan"), float("nan"), str(exc)


def window_spread(h, eps, fit_range) -> list:
    """``[min, max]`` of ``alpha_fe`` over the fits a reader might equally choose: the cubic
    model on ``[lo, hi]`` with ``lo`` the default or doubled and ``hi`` = 0.1, 0.07 or 0.05,
    and the linear model on ``[lo, 0.05]`` (windows with too few points are skipped). It is
    the honest size of the fit-model uncertainty of ``alpha_fe`` (see docs/slab_simulations.md)."""
    lo = fit_range[0]
    fits = [(l, hi, 2) for l in (lo, 2 * lo) for hi in (fit_range[1], 0.07, 0.05)] + [(lo, 0.05, 1)]
    vals = []
    for l, hi, order in fits:
        m = (h >= l) & (h <= hi)
        if m.sum() >= order + 3:
            vals.append(fit_alpha(h, eps, l, hi, order=order).alpha)
    return [float(min(vals)), float(max(vals))] if vals else [float("nan"), float("nan")]


def compare(result, constants: InnerConstants, h_energy: float = 0.15) -> dict:
    """The comparison record (the JSON of ``sulcasym simulate``) of a :class:`SimulationResult`."""
    spec, fit = result.spec, result.fit
    a_th, e_th, why = _theory(spec, constants)
    h = np.array([p.h for p in result.points])
    eps = np.array([p.eps for p in result.points])
    E = 2.0 * np.array([p.energy_excess for p in result.points])
    m = (h >= fit.h_range[0]) & (h <= h_energy)
    d = eps[m] - fit.eps_c
    e_fe = float(np.sum(E[m] * d**2) / (spec.L * np.sum(d**4))) if m.sum() else float("nan")
    on_grid = np.min(np.abs(np.log(h[:, None] / result.grid[None, :])), axis=1) < 1e-9
    lin = fit_alpha(h[on_grid], eps[on_grid], fit.h_range[0], min(fit.h_range[1], 0.05), order=1)
    spread = window_spread(h[on_grid], eps[on_grid], spec.fit_range)
    return {
        "support": spec.support, "L": spec.L, "faces": spec.faces, "quick": spec.quick,
        "alpha_fe": fit.alpha, "alpha_fe_stderr": fit.alpha_stderr, "alpha_theory": a_th,
        "alpha_rel_error": (fit.alpha - a_th) / a_th if math.isfinite(a_th) else float("nan"),
        "eps_c_fe": fit.eps_c, "eps_c_fe_stderr": fit.eps_c_stderr,
        "eps_c": constants.eps_c, "a": constants.a, "constants_source": constants.source,
        "reduced_energy_fe": e_fe, "reduced_energy_theory": e_th, "theory_note": why,
        "fit_h_range": list(fit.h_range), "fit_points": fit.n_points, "fit_order": fit.order,
        "alpha_fe_linear_fit": lin.alpha, "eps_c_fe_linear_fit": lin.eps_c,
        "alpha_fe_window_spread": spread,
        "linear_fit_h_range": list(lin.h_range),
        "n_dofs": result.n_dofs, "smallest_element": result.tip_size,
        "mesh": asdict(result.cell.mesh), "seconds": result.seconds,
        "l_r": spec.l_r,
        "regularisation": (f"surface bending energy, l_r = {spec.l_r:g}" if spec.l_r > 0
                           else "mesh only (no surface bending energy)"),
        "continuation": "tip-depth control (bordered Newton in eps)",
        "branch": [asdict(p) | {"energy_per_period": 2.0 * p.energy_excess} for p in result.points],
    }


def run_comparison(spec, constants: InnerConstants, progress=None):
    """Simulate ``spec`` and compare; returns ``(result, record)``."""
    from inner.slab_run import simulate

    result = simulate(spec, progress=progress)
    return result, compare(result, constants)

"""Nonlinear slab simulations compared with the matching theory.

Scaling: lengths by the reference slab thickness; ``h`` the top tip depth; energies per period
(the cell energies of :mod:`inner.slab.cell` doubled) unless said otherwise.

Notes
-----
From a branch (:func:`inner.slab.simulation.simulate`) the near-threshold fit ``eps = eps_c_fe +
h**2 / alpha_fe`` (:func:`inner.slab.branch.fit_alpha`) is compared with ``alpha(L)`` of the
theory (:func:`sulcasym.theory.alpha`) and ``eps_c_fe`` with the inner ``eps_c``. The energy
``Delta E`` per period is compared with ``Delta E~ L delta**2`` through the least-squares ratio
``E~_fe = sum(E delta**2) / (L sum(delta**4))`` over the points with ``h <= h_energy`` and
``delta = eps - eps_c`` with the FE's own threshold, so that the comparison tests the quadratic
law and its coefficient rather than the threshold: the energy route's ``eps_c_fe_energy``
(within a few 1e-6 of the inner ``eps_c`` on every mesh, where the direct fit's carries the
contact front's ~5e-5), or with ``l_r > 0`` the direct ``eps_c_fe``. The law is leading order,
with relative corrections ``O(h)``; ``h_energy = 0.07`` by default, and
``reduced_energy_fe_by_h_max`` reports the ratio for ``h_energy`` = 0.05, 0.07, 0.1 and 0.15
(docs/slab_simulations.md: the wide cells come out ~5 % high with 0.07, ~17 % with 0.15).

The energy route (:func:`inner.slab.branch.fit_alpha_energy`) gives ``alpha`` a second way,
from the strains at which each branch point's crease costs no energy; it is reported as
``alpha_fe_energy`` with its own window spread, and ``a_fe_energy`` is the dipole strength of
the slab's crease from the same energy slope (the inner ``a`` at leading order).

At finite depth (:mod:`sulcasym.fe.fits`, :mod:`sulcasym.theory.next_order`) the record also
carries ``kappa_theory`` (and ``kappa_energy_route_theory``), the FE's own cubic coefficients
``kappa_fe`` / ``kappa_fe_energy`` with their window spreads, and ``alpha_fe_constrained``
(``_energy``): the one-parameter fit with ``eps_c`` and the cubic held at the theory's.
"""

from __future__ import annotations

import logging
import math
from dataclasses import asdict

import numpy as np

from inner.sulcus.multipole import dipole_from_energy_slope
from inner.slab.branch import fit_alpha, fit_alpha_energy
from outer.errors import ParameterError
from outer.validate import check_callable, check_instance, check_tip_depth

from ..constants import InnerConstants
from ..theory.patterns import alpha as theory_alpha
from .fits import simulation_keys
from .spec import spec_problem

__all__ = ["compare", "run_comparison", "flat_check", "window_spread", "branch_row"]

def branch_row(p) -> dict:
    """One branch point (a :class:`inner.slab.branch.SlabBranchPoint`) as a record row, with
    the energy per period (the cell holds half a period)."""
    return asdict(p) | {"energy_per_period": 2.0 * p.energy_excess}

log = logging.getLogger(__name__)


def _theory(spec, constants: InnerConstants):
    try:
        p = spec_problem(spec)
        r = theory_alpha(spec.L, p.support, p.faces, constants, loading=p.loading)
        return r.alpha, r.reduced_energy, None
    except ParameterError as exc:  # e.g. a free slab already buckled at eps_c
        return float("nan"), float("nan"), str(exc)


def window_spread(h, eps, fit_range, fit=fit_alpha) -> list:
    """``[min, max]`` of ``alpha_fe`` over the fits a reader might equally choose: the cubic
    model on ``[lo, hi]`` with ``lo`` the default or doubled and ``hi`` = 0.1, 0.07 or 0.05,
    and the linear model on ``[lo, 0.05]`` (windows with too few points are skipped). It is
    the honest size of the fit-model uncertainty of ``alpha_fe`` (see docs/slab_simulations.md).
    ``fit=fit_alpha_energy`` with the energy-zero strains as ``eps`` does the same for the
    energy route."""
    lo = fit_range[0]
    fits = [(l, hi, 2) for l in (lo, 2 * lo) for hi in (fit_range[1], 0.07, 0.05)] + [(lo, 0.05, 1)]
    vals = []
    for l, hi, order in fits:
        m = (h >= l) & (h <= hi)
        if m.sum() >= order + 3:
            vals.append(fit(h, eps, l, hi, order=order).alpha)
    return [float(min(vals)), float(max(vals))] if vals else [float("nan"), float("nan")]


def compare(result, constants: InnerConstants, h_energy: float = 0.07) -> dict:
    """The comparison record (the JSON of ``sulcasym simulate``) of a :class:`SimulationResult`
    (``h_energy``: the deepest point of the energy comparison, ``0 < h_energy <= 1``)."""
    from inner.slab.simulation import SimulationResult

    check_instance(result, "result", SimulationResult)
    check_instance(constants, "constants", InnerConstants, "an InnerConstants")
    h_energy = check_tip_depth(h_energy, "h_energy")
    spec, fit = result.spec, result.fit
    a_th, e_th, why = _theory(spec, constants)
    h = np.array([p.h for p in result.points])
    eps = np.array([p.eps for p in result.points])
    E = 2.0 * np.array([p.energy_excess for p in result.points])
    fe = result.fit_energy
    note = _energy_route_note(spec.l_r)
    eps_c_energy = fit.eps_c if note else fe.eps_c

    def reduced_energy(h_max):
        m = (h >= fit.h_range[0]) & (h <= h_max)
        d = eps[m] - eps_c_energy
        return float(np.sum(E[m] * d**2) / (spec.L * np.sum(d**4))) if m.sum() else float("nan")

    on_grid = np.min(np.abs(np.log(h[:, None] / result.grid[None, :])), axis=1) < 1e-9
    lin = fit_alpha(h[on_grid], eps[on_grid], fit.h_range[0], min(fit.h_range[1], 0.05), order=1)
    spread = window_spread(h[on_grid], eps[on_grid], spec.fit_range)
    eps0 = np.array([p.eps_energy_zero for p in result.points])
    spread_e = window_spread(h[on_grid], eps0[on_grid], spec.fit_range, fit=fit_alpha_energy)
    a_fe = _dipole_from_branch(h[on_grid], np.array([p.energy_slope for p in result.points])[on_grid],
                               spec.fit_range, fe.eps_c, n_creases=2 if spec.faces == "both" else 1)
    record = {
        **spec_problem(spec).to_json(), "L": spec.L, "quick": spec.quick,
        "alpha_fe": fit.alpha, "alpha_fe_stderr": fit.alpha_stderr, "alpha_theory": a_th,
        "alpha_rel_error": (fit.alpha - a_th) / a_th if math.isfinite(a_th) else float("nan"),
        "eps_c_fe": fit.eps_c, "eps_c_fe_stderr": fit.eps_c_stderr,
        "eps_c": constants.eps_c, "a": constants.a, "constants_source": constants.source,
        "reduced_energy_fe": reduced_energy(h_energy), "reduced_energy_h_max": h_energy,
        "reduced_energy_eps_c": eps_c_energy,
        "reduced_energy_fe_by_h_max": {f"{x:g}": reduced_energy(x) for x in (0.05, 0.07, 0.1, 0.15)},
        "reduced_energy_theory": e_th, "theory_note": why,
        "fit_h_range": list(fit.h_range), "fit_points": fit.n_points, "fit_order": fit.order,
        "alpha_fe_linear_fit": lin.alpha, "eps_c_fe_linear_fit": lin.eps_c,
        "alpha_fe_window_spread": spread,
        "alpha_fe_energy": fe.alpha, "alpha_fe_energy_stderr": fe.alpha_stderr,
        "alpha_energy_rel_error": (fe.alpha - a_th) / a_th if math.isfinite(a_th) else float("nan"),
        "eps_c_fe_energy": fe.eps_c, "alpha_fe_energy_window_spread": spread_e,
        "a_fe_energy": a_fe, "energy_route_note": note,
        **simulation_keys(spec, constants, h[on_grid], eps[on_grid], eps0[on_grid]),  # next order
        "linear_fit_h_range": list(lin.h_range),
        "n_dofs": result.n_dofs, "smallest_element": result.tip_size,
        "mesh": asdict(result.cell.mesh), "seconds": result.seconds,
        "l_r": spec.l_r,
        "regularisation": (f"surface bending energy, l_r = {spec.l_r:g}" if spec.l_r > 0
                           else "mesh only (no surface bending energy)"),
        "continuation": "tip-depth control (bordered Newton in eps)",
        "branch": [branch_row(p) for p in result.points],
    }
    notes = record.pop("notes", {})
    if why is None:
        del record["theory_note"]
    else:  # the theory is not computed for this cell: its keys are null, with the reason
        notes.update({k: why for k in ("alpha_theory", "alpha_rel_error", "alpha_energy_rel_error",
                                       "reduced_energy_theory") if not _finite(record[k])})
    if notes:
        record["notes"] = notes
    return record


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def _energy_route_note(l_r: float) -> str:
    """Why the energy route is no estimate of ``alpha`` with a bending regularisation."""
    if l_r == 0:
        return ""
    return (f"l_r = {l_r:g} > 0: the fold's bending energy (about l_r**2, independent of h) is part of "
            "Delta E and moves eps_0 by about l_r**2 / h**2, so alpha_fe_energy is not an estimate of "
            "alpha; run with l_r = 0 for the energy route (the direct fit alpha_fe sees only its "
            "h-derivative)")


def _dipole_from_branch(h, slope, fit_range, eps_c, n_creases: int = 1) -> float:
    """The slab's own dipole strength: ``k = -(d Delta E / d eps) / (n_creases h**2)`` per half
    sulcus (the cell holds half of each crease, like the inner quarter disc), extrapolated
    linearly in ``h`` to 0 over the fit window, through
    :func:`inner.sulcus.multipole.dipole_from_energy_slope` (compare the inner ``a``)."""
    m = (h >= fit_range[0]) & (h <= fit_range[1])
    if m.sum() < 3:
        return float("nan")
    k0 = np.polyfit(h[m], -slope[m] / (n_creases * h[m] ** 2), 1)[1]
    return dipole_from_energy_slope(float(k0), eps_c)


def flat_check(spec, progress=None) -> dict:
    """The first instability of the flat cell of ``spec`` up to its nucleation strain, by the
    FE (:func:`inner.slab.flat.flat_instability` on the fine mesh, to 1e-5 in strain), against
    the theory's wrinkling strain of the periods the mirror cell admits (``L/n``,
    :meth:`outer.problem.Problem.wrinkling_strain`) for the substrate's depth at that strain.
    Keys ``flat_instability_fe`` (None: stable up to ``eps_nucleate``), its growth ratio, the
    bracket, the modes counted, ``wrinkling_theory``, its period and the relative difference."""
    from dataclasses import replace

    from inner.slab.cell import SlabCell
    from inner.slab.flat import flat_instability

    cell = SlabCell(spec.support, spec.fine_mesh(), spec.faces, **spec.cell_options)
    say = progress or (lambda m: None)
    say(f"flat cell's stability up to eps = {spec.eps_nuc:g} ({cell.n_dofs} dofs)")
    fi = flat_instability(cell, spec.eps_nuc)
    out = {"flat_instability_fe": fi.eps, "flat_instability_bracket": [fi.eps_stable, fi.eps_unstable],
           "flat_instability_modes": fi.modes, "flat_stable_up_to": spec.eps_nuc}
    if fi.eps is None:
        return out | {"flat_instability_growth_ratio_fe": None}
    problem = spec_problem(spec)
    s = problem.substrate
    if s is not None:  # the depth at that strain (a grown film's cell is meshed in its grown frame)
        problem = replace(problem, support=type(s)(s.modulus, cell.substrate_depth_at(fi.eps)))
    n_max = max(1, int(spec.L / 0.25))
    strains = [(e, spec.L / n) for n in range(1, n_max + 1)
               if math.isfinite(e := problem.wrinkling_strain(spec.L / n))]
    eps_w, period = min(strains) if strains else (float("nan"), float("nan"))
    say(f"the flat cell first loses stability at eps = {fi.eps:.6f} (theory: wrinkles of period "
        f"{period:g} at {eps_w:.6f})")
    return out | {"flat_instability_growth_ratio_fe": 1.0 / (1.0 - fi.eps), "wrinkling_theory": eps_w,
                  "wrinkling_theory_period": period, "wrinkling_theory_depth": problem.substrate.depth,
                  "flat_instability_rel_error": fi.eps / eps_w - 1.0}


def run_comparison(spec, constants: InnerConstants, progress=None, on_point=None):
    """Simulate ``spec`` and compare; returns ``(result, record)``.

    ``progress(message)`` reports stages; ``on_point(row)`` receives each branch point as it
    converges (a :func:`branch_row` dict, in the order traced), so a caller can write the
    branch incrementally; an exception raised there (e.g. ``KeyboardInterrupt``) ends the run.
    A grown film's flat cell is checked first (:func:`flat_check`); when it loses stability
    below the crease threshold ``eps_c`` there is no crease branch: ``result`` is None and the
    record says what the film does instead (``first_instability``: ``'wrinkle'``).
    """
    from inner.slab.simulation import SimulationSpec, simulate

    check_instance(spec, "spec", SimulationSpec)
    check_instance(constants, "constants", InnerConstants, "an InnerConstants")
    check_callable(progress, "progress")
    check_callable(on_point, "on_point")
    flat = {}
    if spec.loading == "growth":
        flat = flat_check(spec, progress)
        if flat["flat_instability_fe"] is not None and flat["flat_instability_fe"] < constants.eps_c:
            return None, {**spec_problem(spec).to_json(), "L": spec.L, "quick": spec.quick,
                          "first_instability": "wrinkle", "eps_c": constants.eps_c,
                          "constants_source": constants.source,
                          "growth_ratio_c": 1.0 / (1.0 - constants.eps_c), **flat, "branch": []}
    tap = None if on_point is None else (lambda p: on_point(branch_row(p)))
    result = simulate(spec, progress=progress, on_point=tap)
    record = compare(result, constants)
    if spec.loading == "growth":
        record = record | {"first_instability": "crease", **flat,
                           "growth_ratio_c": 1.0 / (1.0 - constants.eps_c),
                           "growth_ratio_c_fe_energy": 1.0 / (1.0 - record["eps_c_fe_energy"]),
                           "depth_strain": spec.depth_strain}
    return result, record

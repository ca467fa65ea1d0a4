"""Sulcus branches of the slab cell: nucleation, mesh transfer, tip-depth continuation, fits.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus. ``h`` is the
top tip depth, ``Delta E`` the energy excess per cell (half a period).

Notes
-----
*Nucleation* (:func:`inner.core.continuation.nucleate`, shared with the isolated sulcus):
damped pseudo-time steps with a normal surface pressure near the crease(s) pushed up, held,
released and relaxed, on a mildly graded mesh; the creased state is then
interpolated to the fine mesh (:func:`transfer`) and relaxed by the tip-depth controlled
Newton. *Continuation*: the tip depth ``h`` is prescribed and ``eps`` solved for (bordered
Newton), which follows stable and unstable parts alike and passes turning points in ``eps``
(the branches met here are monotone in ``h``); the fits use it because its depths can be
placed on the mesh-commensurate grid. :func:`trace_arclength` is the paper's pseudo-arclength
continuation (in the ``(h, eps)`` plane), which also passes turning points in ``h``; a test
checks that both give the same discrete branch.

*Fit*: near threshold ``h**2 = alpha (eps - eps_c)``; :func:`fit_alpha` fits
``eps = eps_c + h**2 / alpha + c h**3`` (``c = 0`` with ``order=1``) by least squares over the
points with ``h_lo <= h <= h_hi``.

*Energy route* (:func:`fit_alpha_energy`): near threshold the energy of a crease of depth
``h`` is ``Pi(h, eps) = h**2 (G' (eps - eps_c) + K h**2) + O(h**5)``. The branch is
``dPi/dh = 0``, i.e. ``eps - eps_c = h**2 / alpha`` with ``alpha = -G' / (2 K)``; the strain at
which the crease costs nothing, ``Pi = 0``, is ``eps_0 - eps_c = h**2 / (2 alpha)``. Each branch
point gives ``eps_0 = eps - Delta E / (d Delta E / d eps)`` (one Newton step; the derivative
is the reactions' work, :meth:`inner.slab.cell.SlabCell.energy_strain_derivative`), so fitting
``eps_0`` gives ``alpha`` a second way. The difference matters: a discretisation error of the
crease that varies with ``h`` (``e(h)``, e.g. when the contact front gains a node) enters the
branch strain as ``e + h e'/2`` but ``eps_0`` only as ``e``, as the inner solver found for
``eps_c`` (:mod:`inner.sulcus.inner_constants`).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace

import numpy as np

from outer.errors import ConvergenceError, ParameterError

from ..core.continuation import BranchPoint, nucleate
from ..core.continuation import transfer as transfer_state
from ..core.newton import NewtonOptions
from .cell import CellState, SlabCell

__all__ = ["SlabBranchPoint", "nucleate", "transfer", "branch_point", "trace_depths", "trace_arclength", "fit_alpha",
           "fit_alpha_energy", "AlphaFit"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SlabBranchPoint(BranchPoint):
    """One equilibrium of the cell at prescribed top tip depth ``h``, with the energy slope
    ``d Delta E / d eps``, the energy-zero strain, the bottom tip height, the outer field's
    shift of the surface at the far mirror, the unstable-mode count (-1: not counted) and the
    solve time."""

    energy_slope: float
    eps_energy_zero: float
    h_bottom: float
    far_shift: float
    unstable_modes: int
    seconds: float
    newton_floor: bool = False  # the solve was accepted at the residual's floor (inner.core.newton)


def transfer(state: CellState, src: SlabCell, dst: SlabCell, depth: float | None = None) -> CellState:
    """Interpolate a state to another cell mesh (:func:`inner.core.continuation.transfer`): the
    pressure is read at the element centroids, and a contact node starts active if its gap is
    below ``1e-9``. With ``depth``, the crease is scaled to that tip depth as it is
    transferred (:func:`crease_scaling`)."""
    s = dst.space
    xc = np.einsum("ieq,eq->ie", s.xq, s.dx) / s.elem_area
    scaling = None if depth is None else crease_scaling(dst, float(depth) / src.h(state))
    z, active = transfer_state(state, src, dst, centroids=xc, gap_tol=1e-9, scaling=scaling)
    return CellState(z, state.eps, active)


def crease_scaling(cell: SlabCell, rho: float):
    """The scaling of :func:`inner.core.continuation.transfer` that makes the crease(s) of a
    state ``rho`` times deeper: ``X -> C + (X - C) / rho`` about the nearer crease point ``C``
    (the top one; for ``faces='both'`` also the bottom one, whose sulcus is the top one's
    image), the perturbation times ``rho``; source points outside the cell read its nearest
    point."""
    corners = [np.array([0.0, 0.0])] + ([np.array([cell.w, -1.0])] if cell.faces == "both" else [])
    lo, hi = cell.fe_mesh.p.min(axis=1)[:, None], cell.fe_mesh.p.max(axis=1)[:, None]
    lo, hi = lo + 1e-12 * (hi - lo), hi - 1e-12 * (hi - lo)  # strictly inside: the finder needs it

    def scaling(X):
        d = np.stack([np.hypot(X[0] - c[0], X[1] - c[1]) for c in corners])
        C = np.stack(corners, axis=1)[:, np.argmin(d, axis=0)]
        return np.clip(C + (X - C) / rho, lo, hi), rho
    return scaling


def branch_point(cell: SlabCell, st: CellState, seconds: float = 0.0, stability: bool = False) -> SlabBranchPoint:
    """Diagnostics of a converged branch state."""
    r = st.result
    de = cell.energy_excess(st)
    slope = cell.energy_strain_derivative(st)
    return SlabBranchPoint(
        h=cell.h(st), eps=st.eps, energy_excess=de, energy_slope=slope,
        eps_energy_zero=st.eps - de / slope, h_bottom=cell.h_bottom(st), far_shift=cell.far_surface_shift(st),
        n_active=int(st.active.sum()), max_penetration=r.max_penetration if r else 0.0,
        iterations=r.iterations if r else 0,
        unstable_modes=cell.unstable_modes(st) if stability else -1, seconds=seconds,
        newton_floor=bool(r.floor) if r else False)


def trace_depths(cell: SlabCell, st: CellState, depths, stab_every: int = 0, progress=None,
                 max_halvings: int = 5, strict: bool = True, stop=None, prev: CellState | None = None,
                 predictor=None):
    """Tip-depth continuation through ``depths`` from the converged state ``st`` (and
    ``prev``, a converged state at another depth, if there is one).

    ``predictor(st, prev, h)`` gives the first guess at depth ``h`` (``prev`` may be None) or
    None; then, and by default, the secant of the last two states (without ``prev``: the
    perturbation scaled by the depth ratio). A crease's branch uses the self-similar predictor
    (:class:`inner.slab.similarity.SimilarityPredictor`). Step halving on failure: at most
    ``max_halvings`` failures between two consecutive entries of ``depths`` (the count is reset
    only when an entry of ``depths`` is reached, so an approach to a limit point cannot go on
    forever); then raise, or with ``strict=False`` stop and report. ``stop(point, state)``
    returning True ends the trace after that point. Returns ``(points, states)``.
    """
    out_p, out_s = [], []
    targets = list(depths)
    n_grid = len(targets)
    opt = NewtonOptions(max_iter=25)
    k = halvings = 0
    while targets:
        h = float(targets[0])
        t0 = time.perf_counter()
        guess = st
        hc = cell.h(st)
        if prev is not None and abs(hc - cell.h(prev)) == 0:
            prev = None
        predicted = predictor(st, prev, h) if predictor is not None else None
        if predicted is not None:
            guess = predicted
        elif prev is not None:
            t = (h - hc) / (hc - cell.h(prev))
            guess = CellState(st.z + t * (st.z - prev.z), st.eps + t * (st.eps - prev.eps), st.active)
        elif hc > 0:  # no secant yet: scale the perturbation (pinning the tip alone inverts tiny elements)
            zr = cell.reference_field(st.eps)
            guess = CellState(zr + (h / hc) * (st.z - zr), st.eps, st.active)
        try:
            try:
                new = cell.solve(guess, depth=h, options=opt)
            except ConvergenceError:
                new = cell.solve(st, depth=h, options=opt)
        except ConvergenceError:
            if halvings >= max_halvings:
                if strict:
                    raise
                log.warning("branch stopped at h = %.4f (no convergence towards %.4f)", hc, h)
                if progress is not None:
                    progress(f"branch stopped at h = {hc:.4f}: no convergence towards {h:.4f}")
                break
            halvings += 1
            targets.insert(0, 0.5 * (h + hc))
            log.info("depth step to %.5f failed; inserting %.5f", h, targets[0])
            continue
        targets.pop(0)
        if len(targets) < n_grid:  # an entry of depths was reached (not an inserted midpoint)
            n_grid = len(targets)
            halvings = 0
        prev, st = st, new
        k += 1
        if _record(cell, st, t0, stab_every > 0 and (k - 1) % stab_every == 0, progress, "", out_p, out_s, stop):
            break
    return out_p, out_s


def _record(cell, st, t0, stability, progress, tag, out_p, out_s, stop) -> bool:
    """Append the branch point of ``st``, report it; True if ``stop`` says the trace ends."""
    p = branch_point(cell, st, time.perf_counter() - t0, stability)
    if progress is not None:
        progress(f"{tag}h={p.h:.5f} eps={p.eps:.6f} dE={p.energy_excess:.3e} its={p.iterations} ({p.seconds:.1f}s)")
    out_p.append(p)
    out_s.append(st)
    return stop is not None and bool(stop(p, st))


def trace_arclength(cell: SlabCell, prev: CellState, st: CellState, n_steps: int, ds: float,
                    progress=None, max_halvings: int = 4, stop=None):
    """Pseudo-arclength continuation from two converged states ``prev``, ``st``.

    The arclength is measured in the plane ``(h, eps / sigma)``, with ``sigma = |d eps / d h|``
    of the initial secant so that both coordinates count alike. Each step predicts along the
    secant of the last two points, and solves the cell equations with the line
    ``t . ((h, eps / sigma) - P) = ds`` (``t`` the unit secant, ``P`` the last point) closing
    the system (:meth:`SlabCell.solve` with ``arc``), so turning points in either ``h`` or
    ``eps`` are passed. A failed step is retried with half the step (at most ``max_halvings``
    in a row, then the trace stops and reports). ``stop(point, state)`` ends it early.
    Returns ``(points, states)`` (excluding ``prev`` and ``st``).
    """
    h0, h1 = cell.h(prev), cell.h(st)
    if h1 == h0:
        raise ParameterError("the two starting states must differ in tip depth")
    sigma = abs(st.eps - prev.eps) / abs(h1 - h0) or 1.0
    out_p, out_s = [], []
    opt = NewtonOptions(max_iter=25)
    step, halvings = float(ds), 0
    while len(out_p) < n_steps:
        hp, hc = cell.h(prev), cell.h(st)
        th, te = hc - hp, (st.eps - prev.eps) / sigma
        n = float(np.hypot(th, te))
        th, te = th / n, te / n
        s_target = th * hc + te * st.eps / sigma + step
        f = step / n
        guess = CellState(st.z + f * (st.z - prev.z), st.eps + f * (st.eps - prev.eps), st.active)
        t0 = time.perf_counter()
        try:
            new = cell.solve(guess, arc=(th, te / sigma, s_target), options=opt)
        except ConvergenceError:
            if halvings >= max_halvings:
                log.warning("arclength trace stopped at h = %.4f, eps = %.6f", hc, st.eps)
                if progress is not None:
                    progress(f"arclength trace stopped at h = {hc:.4f}: no convergence")
                break
            halvings += 1
            step *= 0.5
            continue
        halvings = 0
        prev, st = st, new
        if _record(cell, st, t0, False, progress, "arc ", out_p, out_s, stop):
            break
    return out_p, out_s


@dataclass(frozen=True)
class AlphaFit:
    """``eps = eps_c + h**2 / alpha (+ c h**3)`` fitted on ``h_lo <= h <= h_hi``."""

    alpha: float
    eps_c: float
    alpha_stderr: float
    eps_c_stderr: float
    h_range: tuple
    n_points: int
    order: int


def fit_alpha(h, eps, h_lo: float = 0.0, h_hi: float = np.inf, order: int = 1) -> AlphaFit:
    """Least-squares fit of the near-threshold branch (see the module notes)."""
    h, eps = np.asarray(h, float), np.asarray(eps, float)
    m = (h >= h_lo) & (h <= h_hi)
    h, eps = h[m], eps[m]
    cols = [np.ones_like(h), h**2] + ([h**3] if order >= 2 else [])
    V = np.column_stack(cols)
    if len(h) < V.shape[1]:
        raise ParameterError(f"need at least {V.shape[1]} branch points in [{h_lo}, {h_hi}], got {len(h)}")
    coef, *_ = np.linalg.lstsq(V, eps, rcond=None)
    dof = max(1, len(h) - V.shape[1])
    r = eps - V @ coef
    cov = (float(r @ r) / dof) * np.linalg.pinv(V.T @ V)
    a = 1.0 / coef[1]
    return AlphaFit(alpha=float(a), eps_c=float(coef[0]), alpha_stderr=float(np.sqrt(cov[1, 1]) * a * a),
                    eps_c_stderr=float(np.sqrt(cov[0, 0])), h_range=(float(h.min()), float(h.max())),
                    n_points=int(len(h)), order=order)


def fit_alpha_energy(h, eps_zero, h_lo: float = 0.0, h_hi: float = np.inf, order: int = 1) -> AlphaFit:
    """``alpha`` from the energy-zero strains: ``eps_0 = eps_c + h**2 / (2 alpha) (+ c h**3)``
    (see the module notes); ``eps_c`` is the energy threshold of the mesh."""
    f = fit_alpha(h, eps_zero, h_lo, h_hi, order)
    return replace(f, alpha=0.5 * f.alpha, alpha_stderr=0.5 * f.alpha_stderr)

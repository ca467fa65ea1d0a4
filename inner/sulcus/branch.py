"""Workflow for the isolated sulcus: nucleation, transfer between meshes, depth-controlled
branch, and the critical strain two ways.

Scaling: computational unit = domain radius ``R = 1`` (tip depths ``h`` are fractions of R;
the inner domain size is ``R/h``); shear modulus 1.

Notes
-----
*Nucleation* (static Newton cannot cross the multiple bifurcation of the symmetric path):
damped pseudo-time steps ``R(z) - f(t) + eta L (u - u_prev) = 0`` with a normal surface load
``f`` near the origin pushed up, held, released and relaxed (``eta`` raised when a step
fails), on a mildly graded mesh. The state is then interpolated to finer meshes
(:func:`transfer`) and relaxed by the bordered (tip-depth controlled) Newton.

*Branch*: with ``h`` prescribed and ``eps`` unknown, the equilibria ``eps(h)`` of the finite
domain satisfy ``h^2 = alpha (eps - eps_c) + O(h^4)``; a fit in ``h^2`` gives ``eps_c``.

*Energy*: the excess energy of a crease of depth ``h`` held at strain ``eps`` (tip pinned, no
bordering) is ``dE = h^2 g(eps) + m h^4 + ...`` with ``g(eps_c) = 0`` (paper Eq. inner_energy:
the scale-free sulcus at ``eps_c`` costs nothing); its zero ``eps_E(h)`` tends to ``eps_c`` as
``h -> 0``, linearly in ``h^2``, independently of the branch condition.
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass

import numpy as np

from outer.errors import ConvergenceError

from ..core.newton import NewtonOptions, newton
from .domain import SulcusDomain, SulcusState

__all__ = [
    "BranchPoint", "nucleate", "transfer", "relax", "follow_branch", "pinned_solve",
    "energy_zero_strain", "energy_strain_derivative", "energy_zero_estimate", "fit_eps_c",
    "surface_penetration",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BranchPoint:
    """One equilibrium of the finite domain at prescribed tip depth."""

    h: float
    eps: float
    energy_excess: float
    n_active: int
    max_penetration: float
    iterations: int


def nucleate(
    dom: SulcusDomain,
    eps: float,
    ell: float = 0.05,
    q_max: float = 1.5,
    n_push: int = 30,
    n_hold: int = 5,
    n_release: int = 15,
    n_relax: int = 20,
    eta: float = 5.0,
    max_eta: float = 500.0,
) -> SulcusState:
    """Create a crease by push / hold / release / relax of a damped normal surface load.

    Raises :class:`ConvergenceError` if no crease (no active contact) remains after release.
    """
    sched = list(np.linspace(q_max / n_push, q_max, n_push)) + [q_max] * n_hold
    sched += list(np.linspace(q_max, 0.0, n_release + 1)[1:]) + [0.0] * n_relax
    st = dom.homogeneous(eps)
    opt = NewtonOptions(max_iter=30)
    k = 0
    while k < len(sched):
        q = sched[k]
        cons = dom.constraints(eps, st.active, load=dom.surface_load(q, ell) if q > 0 else None)
        try:
            r = newton(dom.model, cons, st.z, eps, st.active, opt, eta=eta, z_prev=st.z,
                       laplacian=dom.laplacian, solver=dom.solver)
        except ConvergenceError:
            eta *= 4.0
            log.info("nucleation step %d failed; eta -> %g", k, eta)
            if eta > max_eta:
                raise
            continue
        st = SulcusState(r.z, eps, r.active, r)
        if k % 10 == 0:
            log.info("nucleation step %d/%d: load %.3f, h %.4g, contacts %d", k, len(sched), q, st.h, r.active.sum())
        k += 1
    if not st.active.any():
        raise ConvergenceError("nucleation left no crease (no contact after release)", {"h": st.h})
    return st


def transfer(state: SulcusState, src: SulcusDomain, dst: SulcusDomain) -> SulcusState:
    """Interpolate a state to another mesh (displacement perturbation and mean pressure)."""
    eps = state.eps
    w = state.z - src.reference_field(eps)
    ws = src.space.u_of(w)
    X = dst.space.node_x.copy()
    r = np.hypot(X[0], X[1])
    shrink = np.minimum(1.0, 0.97 * src.spec.R / np.maximum(r, 1e-300))
    P = src.space.basis.probes(X * shrink)
    wd = np.vstack([P @ ws[0], P @ ws[1]])
    z = dst.reference_field(eps)
    z[: dst.space.n_u] += wd.T.ravel()
    # mean pressure of each destination element from the source pressure at its centroid
    xc = dst.space.xq.mean(axis=2)
    pc_src = _pressure_at(src, state.z, xc)
    z[dst.space.p_dofs[:, 0]] = pc_src
    gap = X[0][dst.contact_nodes] + z[2 * dst.contact_nodes]
    active = gap < 0.5 * dst.space.node_h[dst.contact_nodes] * 1e-3
    return SulcusState(z, eps, active)


def _pressure_at(dom: SulcusDomain, z: np.ndarray, pts: np.ndarray) -> np.ndarray:
    mesh = dom.mesh
    finder = mesh.element_finder()
    r = np.hypot(pts[0], pts[1])
    pts = pts * np.minimum(1.0, 0.97 * dom.spec.R / np.maximum(r, 1e-300))
    e = finder(pts[0], pts[1])
    s = dom.space
    area = s.elem_area[e]
    cent = np.einsum("ieq,eq->ie", s.xq[:, e], s.dx[e]) / area
    hk = s.elem_h[e]
    pe = z[s.p_dofs[e]]
    return pe[:, 0] + pe[:, 1] * (pts[0] - cent[0]) / hk + pe[:, 2] * (pts[1] - cent[1]) / hk


def relax(dom: SulcusDomain, state: SulcusState, h: float | None = None, options=NewtonOptions()) -> SulcusState:
    """Static bordered solve at depth ``h`` (default: the state's own depth)."""
    return dom.solve(state, depth=state.h if h is None else h, options=options)


def follow_branch(dom: SulcusDomain, state: SulcusState, depths, options=NewtonOptions()):
    """Depth-controlled continuation through ``depths``; returns (points, states)."""
    pts, states = [], []
    st = state
    for h in depths:
        st = dom.solve(st, depth=float(h), options=options)
        r = st.result
        p = BranchPoint(h=float(h), eps=st.eps, energy_excess=dom.energy_excess(st), n_active=int(st.active.sum()),
                        max_penetration=surface_penetration(dom, st), iterations=r.iterations)
        log.info("branch h=%.4g eps=%.6f dE=%.3e contacts=%d", p.h, p.eps, p.energy_excess, p.n_active)
        pts.append(p)
        states.append(st)
    return pts, states


def surface_penetration(dom: SulcusDomain, st: SulcusState, n_sample: int = 7) -> float:
    """Largest ``-x1`` over points sampled along the surface edges (0 if none penetrates)."""
    from skfem import FacetBasis, ElementQuad2

    fb = FacetBasis(dom.mesh, ElementQuad2(), facets=dom.mesh.boundaries["surface"], intorder=n_sample)
    u1 = st.z[0 : dom.space.n_u : 2]
    x1 = np.asarray(fb.interpolate(u1)) + np.asarray(fb.global_coordinates())[0]
    return float(max(0.0, -x1.min()))


def pinned_solve(dom: SulcusDomain, st: SulcusState, eps: float, h: float, options=NewtonOptions()) -> SulcusState:
    """Equilibrium at fixed ``eps`` with the tip held at depth ``h`` (a tip force is allowed)."""
    cons = dom.constraints(eps, st.active)
    base = cons.values
    cons = dataclasses.replace(cons, dirichlet=np.append(cons.dirichlet, 1), g0=np.append(cons.g0, -h),
                               g1=np.append(cons.g1, 0.0), values_fn=lambda e: np.append(base(e), -h))
    z = st.z + (eps - st.eps) * dom.eps_direction(st.eps, st.active)  # homogeneous predictor
    r = newton(dom.model, cons, z, eps, st.active, options, solver=dom.solver)
    return SulcusState(r.z, eps, r.active, r)


def energy_zero_strain(dom: SulcusDomain, st: SulcusState, h: float, deps: float = 3e-4, max_iter: int = 8) -> float:
    """Strain ``eps_E(h)`` at which a crease of depth ``h`` (tip held) has zero excess energy.

    Secant iteration on ``dE(eps)`` starting from the branch state ``st`` (bounded; raises
    :class:`ConvergenceError` with the history if it does not converge to 1e-8 in eps).

    Warning: holding the tip by pinning one node is a weak (logarithmic) constraint in 2D, so
    at fixed ``eps`` the tangent is nearly singular along the sulcus' scale mode and Newton
    often fails on fine meshes. :func:`energy_zero_estimate` (no extra solve) is the robust
    route and is what :mod:`inner.sulcus.inner_constants` uses.
    """
    e0, e1 = st.eps, st.eps - deps
    s0 = pinned_solve(dom, st, e0, h)
    f0 = dom.energy_excess(s0)
    hist = [(e0, f0)]
    cur = s0
    for _ in range(max_iter):
        s1 = pinned_solve(dom, cur, e1, h)
        f1 = dom.energy_excess(s1)
        hist.append((e1, f1))
        if abs(e1 - e0) < 1e-8:
            return float(e1)
        e2 = e1 - f1 * (e1 - e0) / (f1 - f0)
        e0, f0, e1, cur = e1, f1, e2, s1
    raise ConvergenceError("energy-zero strain did not converge", hist)


def energy_strain_derivative(dom: SulcusDomain, st: SulcusState) -> float:
    """``d(dE)/d eps`` at fixed tip depth: far-field reaction work minus the flat state's.

    Envelope theorem: with all constraints held, ``dPi/d eps = R(z) . d`` where ``d`` moves the
    Dirichlet values with ``eps`` (free rows of ``R`` vanish; ``d`` is zero on the tip and on
    active contact dofs), so no extra solve is needed.
    """
    d = dom.eps_direction(st.eps, st.active)
    zf = dom.reference_field(st.eps)
    d0 = dom.eps_direction(st.eps)
    return float(dom.model.residual(st.z) @ d - dom.model.residual(zf) @ d0)


def energy_zero_estimate(dom: SulcusDomain, st: SulcusState) -> float:
    """Strain at which the crease of the branch state's depth has zero excess energy.

    One Newton step in ``eps`` on ``dE(eps; h)`` from the branch point (error ``O(h^4)``):
    ``eps_E = eps - dE / (d dE / d eps)``.
    """
    return float(st.eps - dom.energy_excess(st) / energy_strain_derivative(dom, st))


def fit_eps_c(h: np.ndarray, eps: np.ndarray, degree: int = 1) -> tuple[float, float, np.ndarray]:
    """Least-squares ``eps = eps_c + c1 h^2 (+ c2 h^4)``; returns ``(eps_c, std error, coeffs)``."""
    h2 = np.asarray(h) ** 2
    V = np.vander(h2, degree + 1, increasing=True)
    coef, res, *_ = np.linalg.lstsq(V, eps, rcond=None)
    dof = max(1, len(h2) - degree - 1)
    r = eps - V @ coef
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.inv(V.T @ V)
    return float(coef[0]), float(np.sqrt(cov[0, 0])), coef

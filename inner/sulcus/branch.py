"""Workflow for the isolated sulcus: nucleation, transfer between meshes, depth-controlled
branch, and the critical strain two ways.

Scaling: computational unit = domain radius ``R = 1`` (tip depths ``h`` are fractions of R;
the inner domain size is ``R/h``); shear modulus 1.

Notes
-----
*Nucleation* (:func:`inner.core.continuation.nucleate`, shared with the slab cell): damped
pseudo-time steps with a normal surface load near the origin pushed up, held, released and
relaxed, on a mildly graded mesh. The state is then interpolated to finer meshes
(:func:`transfer`) and relaxed by the bordered (tip-depth controlled) Newton.

*Branch*: with ``h`` prescribed and ``eps`` unknown, the equilibria ``eps(h)`` of the finite
domain satisfy ``h^2 = alpha (eps - eps_c) + O(h^4)``; a fit in ``h^2`` gives ``eps_c``.

*Energy*: the excess energy of a crease of depth ``h`` held at strain ``eps`` (tip pinned, no
bordering) is ``dE = h^2 g(eps) + m h^4 + ...`` with ``g(eps_c) = 0`` (paper Eq. inner_energy:
the scale-free sulcus at ``eps_c`` costs nothing); its zero ``eps_E(h)`` tends to ``eps_c`` as
``h -> 0``, linearly in ``h^2``, independently of the branch condition.
"""

from __future__ import annotations

import logging

import numpy as np

from ..core.newton import NewtonOptions
from ..core.continuation import BranchPoint, energy_strain_derivative, nucleate
from ..core.continuation import transfer as transfer_state
from .domain import SulcusDomain, SulcusState

__all__ = [
    "BranchPoint", "nucleate", "transfer", "relax", "follow_branch", "energy_strain_derivative",
    "energy_zero_estimate", "fit_eps_c", "surface_penetration",
]

log = logging.getLogger(__name__)


def transfer(state: SulcusState, src: SulcusDomain, dst: SulcusDomain) -> SulcusState:
    """Interpolate a state to another mesh (:func:`inner.core.continuation.transfer`): the
    pressure is read at the mean of each element's quadrature points, and a contact node starts
    active if its gap is below ``5e-4`` of its element size."""
    z, active = transfer_state(state, src, dst, centroids=src.inside(dst.space.xq.mean(axis=2)),
                               gap_tol=0.5 * dst.space.node_h[dst.contact_nodes] * 1e-3)
    return SulcusState(z, state.eps, active)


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

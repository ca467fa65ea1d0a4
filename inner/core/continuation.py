"""What the isolated sulcus and the slab cell do alike: the homogeneous state, the crease's
nucleation, the transfer of a state between meshes, and the energy's strain derivative.

Scaling: shear modulus 1, reference coordinates, lengths in the mesh unit (the domain radius
for :mod:`inner.sulcus`, the slab thickness for :mod:`inner.slab`).

Notes
-----
Both problems are a :class:`Domain`: a mesh and mixed space with the material, constraints
exact in the applied strain ``eps`` (far field or mirrors and supports), a contact set and a
monitored tip dof. The functions here use only that protocol.

*Nucleation* (static Newton cannot cross the multiple bifurcation of the flat path): damped
pseudo-time steps ``R(z) - f(t) + eta L (u - u_prev) = 0`` with a normal surface pressure near
the crease(s) pushed up, held, released and relaxed; a step that fails is retried with
``eta *= 4`` (up to ``max_eta``).

*Transfer*: the displacement perturbation ``u - u_r`` is interpolated at the new nodes and the
element-mean pressure is taken from the source's P1disc pressure at the new elements'
centroids; the contact set starts from the gaps.

*Energy slope* (envelope theorem): with all constraints held, ``dPi/d eps = R(z) . d`` where
``d`` moves the prescribed values with ``eps`` (Dirichlet dofs and active contact dofs on
moving planes); at equilibrium only those rows of ``R`` are nonzero, so no extra solve is
needed. Where ``eps`` enters the energy itself (a reference that moves with it,
:class:`inner.core.neohooke.MovingReference`) its partial derivative at fixed ``z`` is added.
The flat state's slope is subtracted to give ``d(Delta E)/d eps``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from outer.errors import ConvergenceError
from outer.fe.space import MixedSpace

from .newton import Constraints, ContactSet, NewtonOptions, NewtonResult

__all__ = ["BranchPoint", "Domain", "State", "homogeneous_field", "homogeneous_direction", "homogeneous_constraints",
           "face_pressure_load", "nucleate", "transfer", "pressure_at", "energy_strain_derivative"]

log = logging.getLogger(__name__)


@dataclass
class State:
    """A state of a domain (usually a converged equilibrium) and the solve that produced it."""

    z: np.ndarray
    eps: float
    active: np.ndarray
    result: NewtonResult | None = None


@dataclass(frozen=True)
class BranchPoint:
    """One equilibrium of a domain at prescribed tip depth ``h``."""

    h: float
    eps: float
    energy_excess: float
    n_active: int
    max_penetration: float
    iterations: int


class Domain(Protocol):
    """What :func:`nucleate`, :func:`transfer` and :func:`energy_strain_derivative` need."""

    space: MixedSpace
    model: object
    contact: ContactSet

    def homogeneous(self, eps: float) -> State: ...

    def reference_field(self, eps: float) -> np.ndarray: ...

    def constraints(self, load: np.ndarray | None = None) -> Constraints: ...

    def surface_load(self, q: float, ell: float) -> np.ndarray: ...

    def h(self, state: State) -> float: ...

    def solve(self, state: State, eps: float | None = None, depth: float | None = None,
              options: NewtonOptions = NewtonOptions(), load=None, eta: float = 0.0, z_prev=None) -> State: ...

    def interpolate(self, values: np.ndarray, points: np.ndarray) -> np.ndarray:
        """The Q2 field(s) ``values`` (k, n_nodes) at ``points`` (2, m): (k, m)."""

    def locate(self, points: np.ndarray) -> np.ndarray:
        """The element of each point (2, m)."""


# ---------------------------------------------------------------------- homogeneous state
def homogeneous_field(space: MixedSpace, eps: float) -> np.ndarray:
    """The homogeneous state ``x_r = A X`` (``A = diag(lam, 1/lam)``), ``p = lam**-2``."""
    lam = 1.0 - eps
    z = np.zeros(space.n)
    X = space.node_x
    z[: space.n_u] = np.column_stack([(lam - 1.0) * X[0], (1.0 / lam - 1.0) * X[1]]).ravel()
    z[space.p_dofs[:, 0]] = lam**-2
    return z


def homogeneous_direction(space: MixedSpace, eps: float) -> np.ndarray:
    """``d z_r / d eps`` of :func:`homogeneous_field`."""
    lam = 1.0 - eps
    d = np.zeros(space.n)
    X = space.node_x
    d[: space.n_u] = np.column_stack([-X[0], X[1] / lam**2]).ravel()
    d[space.p_dofs[:, 0]] = 2.0 / lam**3
    return d


def homogeneous_constraints(space: MixedSpace, dirichlet: np.ndarray, contact: ContactSet,
                            load: np.ndarray | None = None) -> Constraints:
    """The dofs ``dirichlet`` held at the homogeneous state (exact in ``eps``), with ``contact``
    and an optional dead ``load``: the constraints of both domains."""
    return Constraints(
        dirichlet=dirichlet,
        values=lambda e: homogeneous_field(space, e)[dirichlet],
        dvalues=lambda e: homogeneous_direction(space, e)[dirichlet],
        direction=lambda e: homogeneous_direction(space, e),
        contact=contact,
        load=load,
    )


def face_pressure_load(mesh, space: MixedSpace, faces, q: float, ell: float) -> np.ndarray:
    """Dead load ``sign q w`` on ``u2`` of the named ``faces``, ``w = (1 - d/ell)^2`` for the
    distance ``d = |X1 - x0| < ell`` along the face from its crease.

    ``faces`` is a sequence of ``(boundary name, x0, sign)`` (``sign = -1`` pushes a top face
    down, ``+1`` a bottom face up).
    """
    from skfem import ElementQuad2, FacetBasis, LinearForm, asm

    f = np.zeros(space.n)
    for name, x0, sign in faces:
        fb = FacetBasis(mesh, ElementQuad2(), facets=mesh.boundaries[name], intorder=6)

        @LinearForm
        def lf(v, w, x0=x0):
            d = np.abs(w.x[0] - x0)
            return np.where(d < ell, (1 - d / ell) ** 2, 0.0) * v

        f[1: space.n_u: 2] += sign * q * asm(lf, fb)
    return f


# ---------------------------------------------------------------------- nucleation
def nucleate(dom: Domain, eps: float, ell: float = 0.05, q_max: float = 1.5, n_push: int = 30,
             n_hold: int = 5, n_release: int = 15, n_relax: int = 20, eta: float = 5.0,
             max_eta: float = 500.0, progress=None) -> State:
    """Create crease(s) at ``eps`` by push / hold / release / relax of a damped surface pressure
    (module notes); ``progress(k, n, message)`` is called after each step.

    Raises :class:`ConvergenceError` if a step fails with ``eta > max_eta`` or if no contact
    remains after the release.
    """
    sched = list(np.linspace(q_max / n_push, q_max, n_push)) + [q_max] * n_hold
    sched += list(np.linspace(q_max, 0.0, n_release + 1)[1:]) + [0.0] * n_relax
    st = dom.homogeneous(eps)
    opt = NewtonOptions(max_iter=30)
    loads = {}
    k = 0
    while k < len(sched):
        q = sched[k]
        if q not in loads:
            loads[q] = dom.surface_load(q, ell) if q > 0 else None
        try:
            new = dom.solve(st, eps, options=opt, load=loads[q], eta=eta, z_prev=st.z)
        except ConvergenceError:
            eta *= 4.0
            log.info("nucleation step %d failed; eta -> %g", k, eta)
            if eta > max_eta:
                raise
            continue
        st = new
        if k % 10 == 0:
            log.info("nucleation step %d/%d: load %.3f, h %.4g, contacts %d", k, len(sched), q, dom.h(st),
                     st.active.sum())
        k += 1
        if progress is not None:
            progress(k, len(sched), f"nucleate q={q:.3f} h={dom.h(st):.4f} contacts={int(st.active.sum())}")
    if not st.active.any():
        raise ConvergenceError("nucleation left no crease (no contact after release)", {"h": dom.h(st)})
    return st


# ---------------------------------------------------------------------- transfer
def pressure_at(dom: Domain, z: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """The P1disc pressure of the state ``z`` of ``dom`` at the points ``pts`` (2, m)."""
    s = dom.space
    e = dom.locate(pts)
    cent = np.einsum("ieq,eq->ie", s.xq[:, e], s.dx[e]) / s.elem_area[e]
    hk = s.elem_h[e]
    pe = z[s.p_dofs[e]]
    return pe[:, 0] + pe[:, 1] * (pts[0] - cent[0]) / hk + pe[:, 2] * (pts[1] - cent[1]) / hk


def transfer(state: State, src: Domain, dst: Domain, centroids, gap_tol,
             scaling=None) -> tuple[np.ndarray, np.ndarray]:
    """Interpolate a state to another mesh of the same problem (module notes).

    ``centroids`` are the points of ``dst``'s elements where the source pressure is read, and
    ``gap_tol`` the gap (array over the contact nodes, or scalar) below which a contact node
    starts active. ``scaling(X)``, if given, returns ``(P, f)``: the points of ``src`` where
    the points ``X`` of ``dst`` read the state and the factor of the displacement perturbation
    there (a crease scaled about its tip: ``P = X / rho``, ``f = rho``). Returns ``(z,
    active)`` on ``dst``.
    """
    eps = state.eps
    ws = src.space.u_of(state.z - src.reference_field(eps))
    X = dst.space.node_x
    if scaling is None:
        wd = src.interpolate(ws, X)
        pc = pressure_at(src, state.z, centroids)
    else:
        P, f = scaling(X)
        wd = f * src.interpolate(ws, P)
        pc = pressure_at(src, state.z, scaling(np.asarray(centroids))[0])
    z = dst.reference_field(eps)
    z[: dst.space.n_u] += wd.T.ravel()
    z[dst.space.p_dofs[:, 0]] = pc
    cs = dst.contact
    gap = cs.gap(X[0][cs.nodes] + z[2 * cs.nodes], eps)
    return z, gap < gap_tol


# ---------------------------------------------------------------------- energy
def energy_strain_derivative(dom: Domain, state: State) -> float:
    """``d(Delta E)/d eps`` of an equilibrium: the reactions' work, creased minus flat.

    Envelope theorem (module notes): ``dPi/d eps = R(z) . d`` with ``d`` the ``eps``-derivative
    of the prescribed values (Dirichlet dofs, and ``x1`` of active contact nodes on planes
    moving with ``eps``); no extra solve. Along a branch of equilibria it is also
    ``d(Delta E)/d eps`` at fixed ``h``.
    """
    c = dom.constraints()
    dd = c.dirichlet
    d = np.zeros(dom.space.n)
    d[dd] = c.dvalues(state.eps)
    cs = c.contact
    on = cs.nodes[state.active]
    d[2 * on] = cs.o1[state.active]
    zr = dom.reference_field(state.eps)
    dr = np.zeros(dom.space.n)
    dr[dd] = d[dd]
    m, e = dom.model, state.eps  # the equations' own dependence on eps (a moving reference), if any
    return float(m.residual(state.z, e) @ d + m.strain_energy(state.z, e)
                 - m.residual(zr, e) @ dr - m.strain_energy(zr, e))

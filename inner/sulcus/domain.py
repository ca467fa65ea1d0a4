"""The isolated sulcus: a quarter disc ``|X| < R`` of the compressed half-space, mirror plane
``X1 = 0``, crease tip at the origin, far field ``x = A(eps) X`` imposed on ``|X| = R``.

Scaling: shear modulus 1; the computational unit is the domain radius ``R = 1``; the inner
(sulcus) unit is the tip depth ``h`` (lengths ``Y = X / h``).

The free surface ``X2 = 0`` may touch the mirror plane (``x1 >= 0``, frictionless). The tip
depth is ``h = -u2(0)`` (the origin stays on the mirror and is the deepest point of the fold).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.linear import LinearSolver
from outer.fe.space import MixedSpace
from outer.prestress import HomogeneousState

from ..core.neohooke import NeoHookeMixed
from ..core.newton import Constraints, NewtonOptions, NewtonResult, newton

__all__ = ["SulcusDomain", "SulcusState"]

log = logging.getLogger(__name__)


@dataclass
class SulcusState:
    """A converged sulcus equilibrium (or any state of :class:`SulcusDomain`)."""

    z: np.ndarray
    eps: float
    active: np.ndarray
    result: NewtonResult | None = None

    @property
    def h(self) -> float:
        """Tip depth (the origin is node 0; its u2 dof is 1)."""
        return float(-self.z[1])


@dataclass
class SulcusDomain:
    """Mesh, model and constraints of the isolated-sulcus problem.

    Parameters
    ----------
    spec
        Mesh parameters (``R`` is the domain radius).
    """

    spec: QuarterDiscSpec
    mesh: object = field(init=False, repr=False)

    def __post_init__(self):
        self.mesh = graded_quarter_disc(self.spec)
        self.space = MixedSpace(self.mesh)
        self.model = NeoHookeMixed(self.space)
        s = self.space
        X = s.node_x
        far = s.boundary_nodes("far")
        mirror = s.boundary_nodes("mirror")
        surface = s.boundary_nodes("surface")
        self.far_nodes, self.mirror_nodes, self.surface_nodes = far, mirror, surface
        mirror_only = np.setdiff1d(mirror, far)
        dir_dofs = np.concatenate([2 * far, 2 * far + 1, 2 * mirror_only])
        self._dir = dir_dofs
        self.contact_nodes = np.setdiff1d(surface, np.concatenate([mirror, far]))
        self.laplacian = self.model.laplacian()
        self.solver = LinearSolver(rtol=1e-6)  # inexact Newton: 1e-6 keeps convergence fast
        assert np.allclose(X[:, 0], 0.0), "node 0 must be the origin"

    # ------------------------------------------------------------------ states
    def reference_field(self, eps: float) -> np.ndarray:
        """Homogeneous state ``u = (A - I) X``, ``p = p0`` as a state vector."""
        st = HomogeneousState(eps)
        s = self.space
        z = np.zeros(s.n)
        z[: s.n_u] = ((st.A - np.eye(2)) @ s.node_x).T.ravel()
        z[s.p_dofs[:, 0]] = st.p0
        return z

    def eps_direction(self, eps: float, active: np.ndarray | None = None) -> np.ndarray:
        """d state / d eps of the homogeneous field, zero on active contact and tip dofs."""
        st = HomogeneousState(eps)
        s = self.space
        d = np.zeros(s.n)
        d[: s.n_u] = st.dx_deps(s.node_x).T.ravel()
        d[s.p_dofs[:, 0]] = 2.0 / st.lam**3
        d[1] = 0.0
        if active is not None:
            d[2 * self.contact_nodes[active]] = 0.0
        return d

    def constraints(self, eps: float, active=None, load=None) -> Constraints:
        """Far field ``A(eps) X`` on ``|X| = R``, ``u1 = 0`` on the mirror, contact on the surface.

        The Dirichlet values are linearised about ``eps`` (exact at ``eps``; the bordered solve
        re-linearises until the far values are exact at the converged ``eps``).
        """
        d = self.eps_direction(eps, active)
        g1 = d[self._dir]
        return Constraints(
            dirichlet=self._dir,
            g0=self.reference_field(eps)[self._dir] - eps * g1,
            g1=g1,
            eps_direction=d,
            contact_nodes=self.contact_nodes,
            load=load,
            values_fn=lambda e: self.reference_field(e)[self._dir],
            direction_fn=self.eps_direction,
        )

    def surface_load(self, q: float, ell: float) -> np.ndarray:
        """Dead normal load ``-q w(X1) e2`` on the surface, ``w = (1 - X1/ell)^2`` for X1 < ell."""
        from skfem import FacetBasis, ElementQuad2, LinearForm, asm

        fb = FacetBasis(self.mesh, ElementQuad2(), facets=self.mesh.boundaries["surface"], intorder=6)

        @LinearForm
        def lf(v, w):
            x1 = w.x[0]
            return np.where(x1 < ell, (1 - x1 / ell) ** 2, 0.0) * v

        b = asm(lf, fb)
        f = np.zeros(self.space.n)
        f[1 : self.space.n_u : 2] = -q * b
        return f

    def solve(
        self,
        state: SulcusState,
        eps: float | None = None,
        depth: float | None = None,
        options: NewtonOptions = NewtonOptions(),
        load=None,
        eta: float = 0.0,
        z_prev=None,
    ) -> SulcusState:
        """Newton solve at fixed ``eps`` (``depth=None``) or at fixed tip depth (bordered)."""
        eps = state.eps if eps is None else eps
        bordered = depth is not None
        eps_now = eps
        z = state.z.copy()
        active = state.active.copy()
        # bordered: re-linearise the far values until they are exact at the converged eps
        for _ in range(3 if bordered else 1):
            cons = self.constraints(eps_now, active, load)
            res = newton(
                self.model, cons, z, eps_now, active, options,
                depth_dof=1 if bordered else None, depth_value=-depth if bordered else 0.0,
                eta=eta, z_prev=z_prev, laplacian=self.laplacian if eta > 0 else None,
                solver=self.solver,
            )
            z, active = res.z, res.active
            if not bordered:
                break
            far_err = np.max(np.abs(z[self._dir] - self.reference_field(res.eps)[self._dir]))
            eps_now = res.eps
            if far_err < 1e-12:
                break
        return SulcusState(z=z, eps=res.eps, active=active, result=res)

    def homogeneous(self, eps: float) -> SulcusState:
        """The flat state at ``eps``."""
        return SulcusState(self.reference_field(eps), eps, np.zeros(self.contact_nodes.size, bool))

    def energy_excess(self, state: SulcusState) -> float:
        """``Pi(state) - Pi(flat)`` at the same ``eps`` (pointwise difference, no cancellation)."""
        m = self.model
        w = m.energy_density(state.z) - m.energy_density(self.reference_field(state.eps))
        return float(np.sum(w * self.space.dx))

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

from outer.fe.linear import LinearSolver
from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.space import MixedSpace

from ..core.continuation import (State, face_pressure_load, homogeneous_constraints, homogeneous_direction,
                                 homogeneous_field)
from ..core.neohooke import NeoHookeMixed
from ..core.newton import Constraints, ContactSet, NewtonOptions, newton

__all__ = ["SulcusDomain", "SulcusState"]

log = logging.getLogger(__name__)

DEPTH_DOF = 1  # u2 of node 0, the origin (the crease tip)


@dataclass
class SulcusState(State):
    """A state of :class:`SulcusDomain` (usually a converged equilibrium)."""

    @property
    def h(self) -> float:
        """Tip depth (the origin is node 0; its u2 dof is 1)."""
        return float(-self.z[DEPTH_DOF])


@dataclass
class SulcusDomain:
    """Mesh, model and constraints of the isolated-sulcus problem (an
    :class:`inner.core.continuation.Domain`).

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
        self.dirichlet = np.concatenate([2 * far, 2 * far + 1, 2 * mirror_only])
        self.contact_nodes = np.setdiff1d(surface, np.concatenate([mirror, far]))
        self.contact = ContactSet.mirror(self.contact_nodes)
        self.laplacian = self.model.laplacian()
        self.solver = LinearSolver(rtol=1e-6, matching=True)  # inexact Newton: 1e-6 keeps convergence fast
        self.depth_dof = DEPTH_DOF
        assert np.allclose(X[:, 0], 0.0), "node 0 must be the origin"

    # ------------------------------------------------------------------ states
    def reference_field(self, eps: float) -> np.ndarray:
        """Homogeneous state ``u = (A - I) X``, ``p = p0`` as a state vector."""
        return homogeneous_field(self.space, eps)

    def direction(self, eps: float) -> np.ndarray:
        """``d z_r / d eps`` of the homogeneous state."""
        return homogeneous_direction(self.space, eps)

    def constraints(self, load=None) -> Constraints:
        """Far field ``A(eps) X`` on ``|X| = R`` (exact in ``eps``), ``u1 = 0`` on the mirror,
        contact ``x1 >= 0`` of the surface."""
        return homogeneous_constraints(self.space, self.dirichlet, self.contact, load)

    def surface_load(self, q: float, ell: float) -> np.ndarray:
        """Dead normal load ``-q w(X1) e2`` on the surface, ``w = (1 - X1/ell)^2`` for X1 < ell."""
        return face_pressure_load(self.mesh, self.space, [("surface", 0.0, -1.0)], q, ell)

    def h(self, state: SulcusState) -> float:
        """Tip depth of ``state``."""
        return state.h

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
        """Newton solve at fixed ``eps`` (``depth=None``) or at fixed tip depth (bordered).

        The far values are imposed exactly in ``eps`` at every iterate of the one Newton
        (:func:`inner.core.newton.newton`), so a bordered solve needs no re-linearisation.
        """
        eps = state.eps if eps is None else eps
        bordered = depth is not None
        res = newton(
            self.model, self.constraints(load), state.z, eps, state.active, options,
            depth_dof=self.depth_dof if bordered else None, depth_value=-depth if bordered else 0.0,
            eta=eta, z_prev=z_prev, laplacian=self.laplacian if eta > 0 else None,
            solver=self.solver,
        )
        return SulcusState(z=res.z, eps=res.eps, active=res.active, result=res)

    def homogeneous(self, eps: float) -> SulcusState:
        """The flat state at ``eps``."""
        return SulcusState(self.reference_field(eps), eps, np.zeros(self.contact_nodes.size, bool))

    def energy_excess(self, state: SulcusState) -> float:
        """``Pi(state) - Pi(flat)`` at the same ``eps`` (pointwise difference, no cancellation)."""
        m = self.model
        w = m.energy_density(state.z) - m.energy_density(self.reference_field(state.eps))
        return float(np.sum(w * self.space.dx))

    # ------------------------------------------------------------------ fields at points
    def inside(self, pts: np.ndarray) -> np.ndarray:
        """Points pulled radially inside ``0.97 R`` (the polygonal arc lies inside ``|X| = R``)."""
        r = np.hypot(pts[0], pts[1])
        return pts * np.minimum(1.0, 0.97 * self.spec.R / np.maximum(r, 1e-300))

    def interpolate(self, values: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Nodal Q2 fields ``values`` (k, n_nodes) at ``points`` (pulled inside the disc)."""
        P = self.space.basis.probes(self.inside(points))
        return np.vstack([P @ v for v in values])

    def locate(self, points: np.ndarray) -> np.ndarray:
        """The element of each point (pulled inside the disc)."""
        q = self.inside(points)
        return self.mesh.element_finder()(q[0], q[1])

"""The compressed slab cell with sulci: mirror sides, bottom support, crease contact.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; reference
coordinates, top face ``X2 = 0``, bottom ``X2 = -1``; ``L`` the reference period. Energies are
per cell (half a period): double them for a full period.

Notes
-----
The cell ``0 <= X1 <= L/2`` has mirror sides, so the mean strain is displacement-controlled:

- ``X1 = 0`` (the plane of the top sulcus): ``u1 = 0``; top-surface nodes ``X1 > 0`` may touch
  it, frictionless and unilateral (``x1 >= 0``).
- ``X1 = L/2``: ``x1 = lam L/2`` (``u1 = -eps L/2``). For ``faces='both'`` the bottom sulcus
  sits here: bottom-face nodes ``X1 < L/2`` satisfy ``x1 <= lam L/2``.
- bottom ``X2 = -1``: ``sliding`` -- ``x2 = -1/lam`` (``u2`` fixed, no shear); ``bonded`` --
  ``x = A X`` (the rigid substrate is compressed with the slab); ``free`` -- traction-free,
  with the vertical rigid translation removed by pinning ``u2`` at the cell centre
  ``(L/4, -1/2)`` to its homogeneous value (the flexural mode of period ``L`` has a node
  there, so the pin does not suppress it). The bottom is held at the homogeneous position
  ``x_r = A X``; the more common ``u2 = 0`` at ``X2 = -1`` differs by a rigid translation
  only, and this choice keeps ``x_r = (lam X1, X2/lam)`` an exact solution of every variant.

``h = x_r2(0) - x_s2(0) = -u2(0, 0)`` (the top crease tip is node ``tip``), and
``Delta E = Pi[z_s] - Pi[z_r]`` at the same ``eps`` (the mirrors and supports do no work).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from outer.errors import ParameterError
from outer.fe.linear import LinearSolver
from outer.fe.space import MixedSpace
from outer.fe.supports import support_dofs
from outer.pattern import Pattern

from .bending import SurfaceBending
from ..core.continuation import (State, energy_strain_derivative, face_pressure_load, homogeneous_constraints,
                                 homogeneous_direction, homogeneous_field)
from ..core.neohooke import MovingReference, NeoHookeMixed
from ..core.newton import Constraints, ContactSet, NewtonOptions, newton
from .mesh import SlabMeshSpec, slab_cell_mesh

__all__ = ["SlabCell", "CellState", "mesh_substrate_depth"]

log = logging.getLogger(__name__)


CellState = State  # a state of a SlabCell (usually a converged equilibrium)


def mesh_substrate_depth(depth: float, growth: float | None) -> float:
    """The depth of the substrate layer in the cell's mesh: ``depth``, or for a grown film,
    meshed in its grown frame, ``depth (1 - eps_D)`` with ``eps_D = growth`` (the strain at
    which the layer is ``depth`` deep; :class:`SlabCell`)."""
    return depth * (1.0 if growth is None else 1.0 - growth)


@dataclass
class SlabCell:
    """Mesh, model and boundary conditions of the slab cell.

    Parameters
    ----------
    support
        ``'sliding'``, ``'bonded'`` or ``'free'`` (bottom face).
    faces
        ``'one'`` (a sulcus at the top of ``X1 = 0``) or ``'both'`` (and one at the bottom of
        ``X1 = L/2``; the top and bottom meshes are then graded alike).
    mesh
        Mesh parameters (its ``L`` is the period).
    contact_reach
        Fraction of the face (from the crease) whose nodes carry the contact condition.
    l_r
        Surface bending regularisation length (:mod:`inner.slab.bending`) on the traction-free faces
        (the top, and the bottom of a free slab); 0 for none (the mesh alone regularises).
    substrate
        ``(R, D)``: the slab is a film bonded to a substrate layer of modulus ratio ``R`` and
        depth ``D`` on a rigid base (``support='bonded'``, ``faces='one'``).
    growth
        With a substrate: ``None`` (film and substrate compressed together by ``eps``), or the
        film strain ``eps_D`` at which the substrate's depth is ``D``: the film grows by ``g =
        1/(1 - eps)`` on an unstressed substrate (:mod:`outer.growth`). Lengths are then by the
        grown film's thickness and the cell is meshed in the grown film's frame, where the
        substrate's stress-free state is ``Y = A(eps) X`` (a moving reference,
        :class:`inner.core.neohooke.MovingReference`, with the base pressure ``p = R``): its
        depth ``D (1 - eps_D) / (1 - eps)`` equals ``D`` at ``eps_D``.
    """

    support: str
    mesh: SlabMeshSpec
    faces: str = "one"
    contact_reach: float = 0.5
    l_r: float = 0.0
    substrate: tuple | None = None  # (R, D): the slab is a film on a substrate, bonded base
    growth: float | None = None  # eps_D: the film grows on an unstressed substrate (see above)
    space: MixedSpace = field(init=False, repr=False)

    def __post_init__(self):
        self.pattern = Pattern(self.support, self.mesh.L, self.faces)
        self.L = float(self.mesh.L)
        self.w = 0.5 * self.L
        self.fe_mesh = slab_cell_mesh(self.mesh)
        modulus = reference = None
        if self.growth is not None and self.substrate is None:
            raise ParameterError("growth needs a substrate: a film grows on a substrate")
        if self.substrate is not None:  # film on a substrate layer (outer.substrate_fe)
            from outer.substrate_fe import element_modulus, with_substrate

            if self.support != "bonded" or self.faces != "one":
                raise ParameterError("a substrate needs support='bonded' (its base) and faces='one'")
            self.fe_mesh = with_substrate(self.fe_mesh, mesh_substrate_depth(self.substrate[1], self.growth))
            modulus = element_modulus(self.fe_mesh, self.substrate[0])
            if self.growth is not None:
                reference = MovingReference(self.fe_mesh.p[1, self.fe_mesh.t].mean(axis=0) < -1.0)
        self.space = s = MixedSpace(self.fe_mesh)
        X = s.node_x
        nodes = {k: s.boundary_nodes(k) for k in ("mirror0", "mirror1", "top", "bottom")}
        self.nodes = nodes
        if not (np.isfinite(self.l_r) and self.l_r >= 0):
            raise ParameterError(f"l_r = {self.l_r!r} must be a finite length >= 0")
        bending = None
        if self.l_r > 0:
            free = ["top"] + (["bottom"] if self.support == "free" else [])
            faces = tuple(nodes[k][np.argsort(X[0, nodes[k]])] for k in free)
            bending = SurfaceBending(self.l_r, faces, X, s.n)
        self.model = NeoHookeMixed(s, bending, modulus, reference)
        self.solver = LinearSolver(matching=True)  # measured faster here (outer.fe.linear)
        self.laplacian = self.model.laplacian()
        tip = np.flatnonzero((np.abs(X[0]) < 1e-14) & (np.abs(X[1]) < 1e-14))
        self.tip = int(tip[0])
        self.depth_dof = 2 * self.tip + 1
        self.pin = None
        if self.support == "free":
            c = np.flatnonzero((np.abs(X[0] - 0.5 * self.w) < 1e-12) & (np.abs(X[1] + 0.5) < 1e-12))
            if c.size != 1:
                raise ParameterError("the mesh has no node at the cell centre (n_seg must be even)")
            self.pin = int(c[0])
        self.dirichlet = support_dofs(s, self.support, self.pin)
        side = np.concatenate([nodes["mirror0"], nodes["mirror1"]])
        top = np.setdiff1d(nodes["top"], side)
        top = top[X[0, top] < self.contact_reach * self.w]
        sign, o0, o1 = [np.ones(top.size)], [np.zeros(top.size)], [np.zeros(top.size)]
        cnodes = [top]
        if self.faces == "both":
            bot = np.setdiff1d(nodes["bottom"], side)
            bot = bot[X[0, bot] > (1 - self.contact_reach) * self.w]
            cnodes.append(bot)
            sign.append(-np.ones(bot.size))
            o0.append(np.full(bot.size, self.w))
            o1.append(np.full(bot.size, -self.w))
        self.contact = ContactSet(np.concatenate(cnodes), np.concatenate(sign), np.concatenate(o0), np.concatenate(o1))
        self.far_top = int(np.flatnonzero((np.abs(X[0] - self.w) < 1e-12) & (np.abs(X[1]) < 1e-12))[0])
        self.bottom_tip = None
        if self.faces == "both":
            self.bottom_tip = int(np.flatnonzero((np.abs(X[0] - self.w) < 1e-12) & (np.abs(X[1] + 1) < 1e-12))[0])

    # ------------------------------------------------------------------ states
    def substrate_depth_at(self, eps: float) -> float:
        """The substrate's depth at the strain ``eps``: ``D``, or for a grown film (meshed in its
        grown frame) ``D (1 - eps_D) / (1 - eps)``."""
        if self.substrate is None:
            raise ParameterError("the cell has no substrate")
        return mesh_substrate_depth(self.substrate[1], self.growth) / (1.0 if self.growth is None else 1.0 - eps)

    @property
    def n_dofs(self) -> int:
        return self.space.n

    def reference_field(self, eps: float) -> np.ndarray:
        """The homogeneous state ``x_r = A X``, ``p = lam**-2`` (times each material's modulus;
        a grown film's substrate is unstressed there: ``p = R``)."""
        z = homogeneous_field(self.space, eps)
        p0 = self.space.p_dofs[:, 0]
        z[p0] *= self.model.mu  # each material its own base pressure
        if self.model.reference is not None:
            z[p0[self.model.reference.elements]] = self.model.mu[self.model.reference.elements]
        return z

    def direction(self, eps: float) -> np.ndarray:
        """``d z_r / d eps``."""
        d = homogeneous_direction(self.space, eps)
        p0 = self.space.p_dofs[:, 0]
        d[p0] *= self.model.mu
        if self.model.reference is not None:
            d[p0[self.model.reference.elements]] = 0.0
        return d

    def constraints(self, load: np.ndarray | None = None) -> Constraints:
        """Boundary conditions (values exact in ``eps``) and the contact set."""
        return homogeneous_constraints(self.space, self.dirichlet, self.contact, load)

    def homogeneous(self, eps: float) -> CellState:
        """The flat state at ``eps``."""
        return CellState(self.reference_field(eps), float(eps), np.zeros(self.contact.nodes.size, bool))

    def h(self, state: CellState) -> float:
        """Depth of the top crease tip below the uniformly compressed surface."""
        return float(-state.z[self.depth_dof])

    def far_surface_shift(self, state: CellState) -> float:
        """``u2 - u_r2`` of the top surface at the far mirror ``(L/2, 0)`` (the outer field there;
        for a free slab it includes the flexural response, which shifts the reference of ``h``)."""
        return float(state.z[2 * self.far_top + 1] - self.reference_field(state.eps)[2 * self.far_top + 1])

    def energy_strain_derivative(self, state: CellState) -> float:
        """``d(Delta E)/d eps`` of an equilibrium: the reactions' work, creased minus flat.

        (:func:`inner.core.continuation.energy_strain_derivative`, the envelope theorem).
        """
        return energy_strain_derivative(self, state)

    def h_bottom(self, state: CellState) -> float:
        """Height of the bottom crease tip above the compressed bottom face (both faces)."""
        if self.bottom_tip is None:
            return 0.0
        lam = 1.0 - state.eps
        return float(state.z[2 * self.bottom_tip + 1] - (1.0 / lam - 1.0) * -1.0)

    # ------------------------------------------------------------------ loads, energy
    def surface_load(self, q: float, ell: float) -> np.ndarray:
        """Dead normal pressure ``q w`` pushing into the slab near each crease,
        ``w = (1 - d/ell)^2`` for distance ``d < ell`` along the face from the crease."""
        faces = [("top", 0.0, -1.0)] + ([("bottom", self.w, 1.0)] if self.faces == "both" else [])
        return face_pressure_load(self.fe_mesh, self.space, faces, q, ell)

    def energy_density_excess(self, state: CellState) -> np.ndarray:
        """``W(F_s) - W(F_r)`` at the quadrature points (the constraint term vanishes weakly)."""
        m = self.model
        return m.energy_density(state.z, state.eps) - m.energy_density(self.reference_field(state.eps), state.eps)

    def energy_excess(self, state: CellState) -> float:
        """``Delta E = Pi[z_s] - Pi[z_r]`` per cell (pointwise bulk difference, no cancellation,
        plus the surface bending energy, which vanishes on ``z_r``)."""
        bulk = float(np.sum(self.energy_density_excess(state) * self.space.dx))
        return bulk + self.model.bending_energy(state.z)

    # ------------------------------------------------------------------ solves
    def solve(self, state: CellState, eps: float | None = None, depth: float | None = None,
              options: NewtonOptions = NewtonOptions(), load=None, eta: float = 0.0,
              z_prev=None, arc: tuple | None = None) -> CellState:
        """Newton at fixed ``eps``, or (``depth`` given) at fixed tip depth with ``eps`` unknown,
        or (``arc = (t_h, t_eps, s)``) on the line ``t_h h + t_eps eps = s`` of the
        ``(h, eps)`` plane with both unknown (pseudo-arclength)."""
        eps = state.eps if eps is None else float(eps)
        monitored = depth is not None or arc is not None
        r = newton(self.model, self.constraints(load), state.z, eps, state.active, options,
                   depth_dof=self.depth_dof if monitored else None,
                   depth_value=-depth if depth is not None else 0.0,
                   eta=eta, z_prev=z_prev, laplacian=self.laplacian if eta > 0 else None,
                   solver=self.solver, arc=arc, label="cell newton")
        return CellState(r.z, r.eps, r.active, r)

    # ------------------------------------------------------------------ fields at points
    def _by_corner(self, X: np.ndarray):
        """Split points by the nearer crease corner and express them relative to it (inverse
        mappings of tiny elements far from the origin lose accuracy in absolute coordinates)."""
        corners = [np.array([0.0, 0.0]), np.array([self.w, -1.0])]
        d = np.stack([np.hypot(X[0] - c[0], X[1] - c[1]) for c in corners])
        near = np.argmin(d, axis=0)
        for k, c in enumerate(corners):
            idx = np.flatnonzero(near == k)
            if idx.size:
                yield k, idx, X[:, idx] - c[:, None]

    def _mesh_about(self, corner: int):
        from skfem import MeshQuad

        c = np.array([[0.0], [0.0]]) if corner == 0 else np.array([[self.w], [-1.0]])
        return MeshQuad(self.fe_mesh.p - c, self.fe_mesh.t)

    def _basis_about(self, corner: int):
        from skfem import CellBasis, ElementQuad2

        if corner == 0:
            return self.space.basis
        return CellBasis(self._mesh_about(corner), ElementQuad2(), intorder=self.space.intorder)

    def interpolate(self, values: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Nodal Q2 fields ``values`` (k, n_nodes) at ``points`` (2, m), evaluated about the
        nearer crease corner."""
        out = np.zeros((len(values), points.shape[1]))
        for corner, idx, pts in self._by_corner(points):
            P = self._basis_about(corner).probes(pts)
            out[:, idx] = np.vstack([P @ v for v in values])
        return out

    def locate(self, points: np.ndarray) -> np.ndarray:
        """The element of each point (2, m), found about the nearer crease corner."""
        e = np.zeros(points.shape[1], int)
        for corner, idx, q in self._by_corner(points):
            e[idx] = self._mesh_about(corner).element_finder()(q[0], q[1])
        return e

    def unstable_modes(self, state: CellState) -> int:
        """Number of unstable modes of the constrained tangent (contact-active dofs fixed)."""
        from outer.fe.stability import count_unstable_modes

        s = self.space
        fixed = np.concatenate([self.dirichlet, 2 * self.contact.nodes[state.active]])
        return count_unstable_modes(self.model.tangent(state.z, state.eps), s.p_dofs.ravel(), fixed)

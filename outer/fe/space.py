"""The Q2/P1disc mixed space on quadrilaterals: 9-node Q2 displacement, discontinuous P1 pressure.

Scaling: the mesh's units.

The displacement uses scikit-fem's ``ElementQuad2`` (9-node Lagrange, vertex + edge + centre
dofs), two components. The pressure is the *unmapped* discontinuous linear space: on element
``K`` with centroid ``c_K`` and size ``h_K = sqrt(|K|)`` the basis is
``{1, (x1 - c1)/h_K, (x2 - c2)/h_K}`` in physical coordinates. (The mapped variant loses
accuracy on non-affine quads; the unmapped one keeps the inf-sup stable Q2/P1disc pair of
optimal order.) scikit-fem's ``ElementQuadP`` / ``ElementQuadDG`` do not provide this space, so
it is evaluated here directly at the quadrature points.

Global dof numbering: ``u`` dofs interleaved ``2 * n + c`` for scalar Q2 dof ``n`` and
component ``c``; pressure dofs follow, ``n_u + 3 * e + k``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from skfem import CellBasis, ElementQuad2, MeshQuad

__all__ = ["MixedSpace"]


@dataclass
class MixedSpace:
    """Quadrature-point data of Q2/P1disc on a quad mesh (built once, reused every assembly).

    Parameters
    ----------
    mesh
        A ``MeshQuad`` (4-node geometry; the Q2 dofs are created by scikit-fem).
    intorder
        Quadrature order (5 gives 3x3 Gauss, exact for the Q2 stiffness on parallelograms).

    Attributes
    ----------
    basis : skfem.CellBasis of the scalar Q2 element.
    dphi : (nel, 9, 2, nq) physical gradients of the scalar Q2 shape functions.
    psi : (nel, 3, nq) pressure shape functions.
    dx : (nel, nq) quadrature weights times Jacobian.
    u_dofs : (nel, 18) global displacement dofs, ``p_dofs`` : (nel, 3), ``dofs`` : (nel, 21).
    n_u, n_p, n : numbers of displacement, pressure and all dofs.
    node_x : (2, n_scalar) coordinates of the scalar Q2 dofs (nodes).
    node_h : (n_scalar,) a local mesh size at each node (smallest adjacent element size).
    """

    mesh: MeshQuad
    intorder: int = 5
    basis: CellBasis = field(init=False, repr=False)

    def __post_init__(self):
        b = CellBasis(self.mesh, ElementQuad2(), intorder=self.intorder)
        self.basis = b
        nb = b.Nbfun
        self.dphi = np.stack([b.basis[a][0].grad for a in range(nb)], axis=0).transpose(2, 0, 1, 3).copy()  # (nel, 9, 2, nq)
        self.dx = b.dx
        xq = b.mapping.F(b.X)  # (2, nel, nq)
        self.xq = xq
        area = self.dx.sum(axis=1)
        cent = np.einsum("ieq,eq->ie", xq, self.dx) / area
        hk = np.sqrt(area)
        self.elem_h = hk
        self.elem_area = area
        self.psi = np.stack(
            [np.ones_like(self.dx), (xq[0] - cent[0][:, None]) / hk[:, None], (xq[1] - cent[1][:, None]) / hk[:, None]],
            axis=1,
        )
        sd = b.element_dofs.T  # (nel, 9) scalar dofs
        self.scalar_dofs = sd
        self.n_scalar = b.N
        self.n_u = 2 * b.N
        nel = sd.shape[0]
        self.n_p = 3 * nel
        self.n = self.n_u + self.n_p
        self.u_dofs = np.stack([2 * sd, 2 * sd + 1], axis=2).reshape(nel, 18)  # (a, c) -> 2a + c
        self.p_dofs = self.n_u + 3 * np.arange(nel)[:, None] + np.arange(3)[None, :]
        self.dofs = np.hstack([self.u_dofs, self.p_dofs])
        self.node_x = b.doflocs
        nh = np.full(b.N, np.inf)
        np.minimum.at(nh, sd.ravel(), np.repeat(hk, sd.shape[1]))
        self.node_h = nh

    # ------------------------------------------------------------------ helpers
    def boundary_nodes(self, name: str) -> np.ndarray:
        """Scalar Q2 dofs (nodes) on a named boundary (vertices and edge midpoints)."""
        return np.unique(self.basis.get_dofs(self.mesh.boundaries[name]).flatten())

    def u_of(self, z: np.ndarray) -> np.ndarray:
        """Displacement as (2, n_scalar) from a global vector."""
        return z[: self.n_u].reshape(-1, 2).T

    def element_u(self, z: np.ndarray) -> np.ndarray:
        """Element displacement dofs as (nel, 9, 2)."""
        return z[self.u_dofs].reshape(-1, 9, 2)

    def grad_u(self, z: np.ndarray) -> np.ndarray:
        """Displacement gradient ``du_i/dX_j`` at quadrature points, (2, 2, nel, nq)."""
        ue = self.element_u(z)  # one batched product (3.6x the einsum at 2e5 dofs, same to 1e-14)
        nel, _, _, nq = self.dphi.shape
        g = ue.transpose(0, 2, 1) @ self.dphi.reshape(nel, 9, 2 * nq)  # (nel, i, j q)
        return g.reshape(nel, 2, 2, nq).transpose(1, 2, 0, 3)

    def pressure(self, z: np.ndarray) -> np.ndarray:
        """Pressure at quadrature points, (nel, nq)."""
        return np.einsum("ek,ekq->eq", z[self.p_dofs], self.psi)

    def dof_scale(self) -> np.ndarray:
        """A natural size of each residual entry: local mesh size for force dofs (nodal force
        ~ traction x size) and element area for pressure dofs (``int (J-1) psi``)."""
        return np.concatenate([np.repeat(self.node_h, 2), np.repeat(self.elem_area, 3)])

"""Unstable modes of the discrete incremental tangent of the homogeneous state on a mirror cell.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; reference
coordinates, top face ``X2 = 0`` traction-free, ``L`` the reference period.

The tangent of the uniformly compressed state ``A(eps)`` is the saddle-point matrix
``[[K, Bp], [Bp^T, 0]]`` of :func:`outer.linear_fe.saddle_matrix`: ``K = int grad v : C :
grad w`` with ``C(B) = B - p0 cof B`` and ``Bp = -int r cof A : grad v``. Its unstable modes
(negative directions of ``K`` on the discrete incompressible fields) are counted with
:func:`outer.fe.count_unstable_modes`. The exact flat slab has none below Biot's threshold for a
sliding or bonded bottom, and for a free bottom none below its flexural buckling strain, so any
mode counted there is spurious (a property of the element and the mesh).

Two discretisations:

- Q2/P1disc on the tensor-product cell mesh of :mod:`outer.cell_mesh` (the element used by
  :mod:`outer.linear_fe`);
- Taylor-Hood P2/P1 on a structured triangle mesh (assembled here with scikit-fem forms, for
  the contrast the literature reports: spurious mesh-scale surface modes well below ``eps_c``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from skfem import (Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector, MeshTri,
                   asm, bmat)

from .cell_mesh import CellSpec, cell_mesh
from .fe import FixedPattern, MixedSpace, count_unstable_modes
from .linear_fe import dirichlet_dofs, saddle_matrix
from .prestress import HomogeneousState

__all__ = ["q2p1disc_unstable_modes", "taylor_hood_unstable_modes", "taylor_hood_tangent"]


def q2p1disc_unstable_modes(spec: CellSpec, eps_values) -> list[int]:
    """Unstable-mode counts of the Q2/P1disc tangent on the cell of ``spec``, one per strain.

    Examples
    --------
    >>> q2p1disc_unstable_modes(CellSpec(L=2.0, n=16), [0.2, 0.354])
    [0, 0]
    """
    space = MixedSpace(cell_mesh(spec))
    pattern = FixedPattern(space.dofs, space.n)
    fixed = dirichlet_dofs(space, spec)
    p_index = np.arange(space.n_u, space.n)
    return [int(count_unstable_modes(saddle_matrix(space, pattern, e), p_index, fixed))
            for e in eps_values]


def taylor_hood_tangent(mesh: MeshTri, eps: float) -> tuple[sp.csr_matrix, Basis, Basis]:
    """P2/P1 saddle-point tangent ``[[K, Bp], [Bp^T, 0]]`` of the homogeneous state."""
    lam = HomogeneousState(eps).lam
    p0 = lam**-2
    ub = Basis(mesh, ElementVector(ElementTriP2()))
    pb = Basis(mesh, ElementTriP1(), quadrature=ub.quadrature)

    @BilinearForm
    def stiffness(w, v, _):
        gw, gv = w.grad, v.grad  # [i, j] = d_j u_i
        cof = np.array([[gw[1, 1], -gw[1, 0]], [-gw[0, 1], gw[0, 0]]])
        return np.einsum("ij...,ij...->...", gw - p0 * cof, gv)

    @BilinearForm
    def coupling(r, v, _):
        return -r * (v.grad[0, 0] / lam + lam * v.grad[1, 1])

    K = asm(stiffness, ub)
    B = asm(coupling, pb, ub)  # rows: u test functions, columns: pressures
    return sp.csr_matrix(bmat([[K, B], [B.T, None]], "csr")), ub, pb


def taylor_hood_unstable_modes(L: float, n: int, eps_values, bottom: str = "sliding",
                               aspect: float = 1.0) -> list[int]:
    """Unstable-mode counts of P2/P1 on a structured right-triangle mesh of the cell.

    Same cell and conditions as :func:`q2p1disc_unstable_modes` (mirror sides, free top,
    ``sliding`` or ``bonded`` bottom): ``n`` rows of rectangles of height ``1/n`` and width
    ``aspect / n``, each split by one diagonal.
    """
    if bottom not in ("sliding", "bonded"):
        raise ValueError(f"bottom = {bottom!r}: the contrast is implemented for supported slabs")
    nx = max(1, int(np.ceil(n * L / (2 * aspect) - 1e-9)))
    mesh = MeshTri.init_tensor(np.linspace(0, L / 2, nx + 1), np.linspace(-1, 0, n + 1))
    counts = []
    for eps in eps_values:
        M, ub, pb = taylor_hood_tangent(mesh, eps)
        x = ub.doflocs
        tol = 1e-10
        ux, uy = ub.split_indices()
        mirror = (np.abs(x[0, ux]) < tol) | (np.abs(x[0, ux] - L / 2) < tol)
        fixed = [ux[mirror]]
        bot = np.abs(x[1, uy] + 1) < tol
        fixed.append(uy[bot])
        if bottom == "bonded":
            fixed.append(ux[np.abs(x[1, ux] + 1) < tol])
        p_index = np.arange(ub.N, ub.N + pb.N)
        counts.append(int(count_unstable_modes(M, p_index, np.concatenate(fixed))))
    return counts

"""Surface bending energy: the regularisation of the slab simulations (zero surface tension).

Scaling: shear modulus 1, reference coordinates, lengths by the slab thickness; ``l_r`` is the
regularisation length (a bending modulus ``l_r**3`` in units of the shear modulus).

Notes
-----
On a face that is flat in the reference configuration, with reference arclength ``S`` along it
and deformed position ``x(S)``::

    E_b = (l_r**3 / 2) int |d^2 x / dS^2|^2 dS,

which for a locally uniform surface stretch ``lam_s`` is ``(l_r**3 / 2) int lam_s**4 kappa**2 dS``
(``kappa`` the curvature): a bending energy whose balance with the bulk energy ``~ rho**2``
rounds a fold to a radius ``rho ~ l_r``. It vanishes on every homogeneous state (``x`` linear
in ``S``), so it changes neither ``x_r`` nor the linear thresholds and adds no surface tension.

Discretisation: the face's Q2 nodes (vertices and edge midpoints) ordered by ``S``; at node
``i`` with spacings ``h-`` and ``h+`` the second difference
``d_i = 2/(h- + h+) [(x_{i+1} - x_i)/h+ - (x_i - x_{i-1})/h-]`` carries the weight
``(h- + h+)/2``. At a mirror end (the cell sides) the missing neighbour is the mirror image of
the inner one, ``(2 x1_end - x1_nbr, x2_nbr)``, and the weight is halved (half of that node's
stencil lies in the cell). ``d = D x`` is linear, so ``E_b = 1/2 x^T B x`` with the constant
positive semi-definite ``B = l_r**3 D^T W D``; residual ``B x`` and tangent ``B``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from outer.errors import ParameterError

__all__ = ["SurfaceBending"]


@dataclass(frozen=True)
class SurfaceBending:
    """``E_b = 1/2 x^T B x`` on the displacement dofs of some faces (see the module notes).

    Parameters
    ----------
    l_r
        Regularisation length (> 0).
    faces
        Node index arrays (scalar Q2 dofs), one per reference-flat face, each ordered by ``S``.
    node_x
        (2, n_nodes) reference node coordinates.
    n
        Length of the global state vector (u dofs interleaved ``2 * node + c`` first).
    """

    l_r: float
    faces: tuple
    node_x: np.ndarray = field(repr=False)
    n: int = 0
    matrix: sp.csr_matrix = field(init=False, repr=False)

    def __post_init__(self):
        if not (np.isfinite(self.l_r) and self.l_r > 0):
            raise ParameterError(f"l_r = {self.l_r!r} must be a finite positive length")
        blocks = [self._face_operator(np.asarray(f, int)) for f in self.faces]
        B = sum((D.T @ sp.diags(w) @ D for D, w in blocks), sp.csr_matrix((self.n, self.n)))
        object.__setattr__(self, "matrix", (self.l_r**3 * B).tocsr())

    def _face_operator(self, nodes: np.ndarray):
        """``D`` (2 m x n) and weights ``w`` (2 m) of one face's second differences."""
        X = self.node_x[:, nodes]
        t = X[:, -1] - X[:, 0]
        rel = X - X[:, :1]
        S = rel.T @ (t / np.linalg.norm(t))
        off_line = np.abs(t[0] * rel[1] - t[1] * rel[0])
        if np.any(np.diff(S) <= 0) or off_line.max() > 1e-9 * np.linalg.norm(t) ** 2:
            raise ParameterError("bending faces must be straight in the reference state and ordered by arclength")
        m = nodes.size
        rows, cols, vals, wts = [], [], [], []
        hs = np.diff(S)
        for i in range(m):
            hm = hs[i - 1] if i > 0 else hs[0]
            hp = hs[i] if i < m - 1 else hs[-1]
            cm, c0, cp = 2 / (hm * (hm + hp)), -2 / (hm * hp), 2 / (hp * (hm + hp))
            w = 0.5 * (hm + hp) * (0.5 if i in (0, m - 1) else 1.0)
            for c in (0, 1):
                row = 2 * i + c
                terms = [(nodes[i], c, c0)]
                if 0 < i < m - 1:
                    terms += [(nodes[i - 1], c, cm), (nodes[i + 1], c, cp)]
                else:  # mirror end: ghost = (2 x1_end - x1_nbr, x2_nbr), nbr the inner node
                    nbr = nodes[1] if i == 0 else nodes[-2]
                    cg, cb = (cm, cp) if i == 0 else (cp, cm)  # ghost and inner-neighbour weights
                    terms += [(nodes[i], 0, 2 * cg), (nbr, 0, cb - cg)] if c == 0 else [(nbr, 1, cg + cb)]
                for node, comp, v in terms:
                    rows.append(row)
                    cols.append(2 * node + comp)
                    vals.append(v)
                wts.append(w)
        D = sp.csr_matrix((vals, (rows, cols)), shape=(2 * m, self.n))
        return D, np.asarray(wts)

    def positions(self, z: np.ndarray) -> np.ndarray:
        """Deformed positions ``x = X + u`` as a full-length vector (zero on pressure dofs)."""
        x = np.zeros(self.n)
        nu = 2 * self.node_x.shape[1]
        x[:nu] = self.node_x.T.ravel() + z[:nu]
        return x

    def energy(self, z: np.ndarray) -> float:
        """``E_b`` of the state ``z``."""
        x = self.positions(z)
        return 0.5 * float(x @ (self.matrix @ x))

    def residual(self, z: np.ndarray) -> np.ndarray:
        """``dE_b/dz = B x``."""
        return self.matrix @ self.positions(z)

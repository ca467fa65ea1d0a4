"""Vectorised assembly into a fixed sparsity pattern.

``skfem.asm`` drops explicit zeros, so the pattern of an assembled matrix can change between
Newton iterations (and a sparse factorisation's symbolic analysis could not be reused). Here
the CSR pattern is built once from the element dof map; element matrices are scattered into
its data array with a precomputed index map (``np.bincount``), and every dof keeps a diagonal
entry, so the pattern never changes. Constraints are imposed by editing data in place
(:meth:`FixedPattern.constrain`), which keeps the pattern too.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["FixedPattern"]


class FixedPattern:
    """A CSR pattern with the couplings of all dofs of each element (plus the diagonal).

    Parameters
    ----------
    dofs
        (nel, nd) global dofs of each element.
    n
        Total number of dofs.
    extra
        Optional constant sparse matrix (e.g. a surface term coupling nodes of neighbouring
        elements) whose entries join the pattern and are added by every :meth:`assemble`.
    """

    def __init__(self, dofs: np.ndarray, n: int, extra: sp.spmatrix | None = None):
        dofs = np.asarray(dofs)
        nel, nd = dofs.shape
        self.n, self.nd = n, nd
        self.dofs = dofs
        rows = np.repeat(dofs, nd, axis=1).ravel()
        cols = np.tile(dofs, (1, nd)).ravel()
        diag = np.arange(n)
        ex = sp.coo_matrix((n, n)) if extra is None else sp.coo_matrix(extra)
        r = np.concatenate([rows, diag, ex.row])
        c = np.concatenate([cols, diag, ex.col])
        key = r.astype(np.int64) * n + c
        ukey, inv = np.unique(key, return_inverse=True)
        self.indices = (ukey % n).astype(np.int32)
        ur = (ukey // n).astype(np.int64)
        self.indptr = np.searchsorted(ur, np.arange(n + 1)).astype(np.int32)
        self.rows = ur.astype(np.int32)
        self.nnz = ukey.size
        self._map = inv[: rows.size]
        self.diag_pos = inv[rows.size : rows.size + n]
        self._extra = np.bincount(inv[rows.size + n :], weights=ex.data, minlength=self.nnz)

    def assemble(self, ke: np.ndarray, with_extra: bool = True) -> sp.csr_matrix:
        """Sum element matrices ``ke`` (nel, nd, nd) (and the constant ``extra`` matrix unless
        ``with_extra`` is False) into a CSR matrix with the fixed pattern."""
        data = np.bincount(self._map, weights=np.asarray(ke).ravel(), minlength=self.nnz)
        if with_extra:
            data += self._extra
        return sp.csr_matrix((data, self.indices.copy(), self.indptr.copy()), shape=(self.n, self.n))

    def assemble_vector(self, fe: np.ndarray) -> np.ndarray:
        """Sum element vectors ``fe`` (nel, nd) into a global vector."""
        return np.bincount(self.dofs.ravel(), weights=np.asarray(fe).ravel(), minlength=self.n)

    def same_pattern(self, A: sp.csr_matrix) -> bool:
        """True if ``A`` has exactly this pattern."""
        return A.nnz == self.nnz and np.array_equal(A.indices, self.indices) and np.array_equal(A.indptr, self.indptr)

    def constrain(self, A: sp.csr_matrix, fixed: np.ndarray) -> sp.csr_matrix:
        """Return a copy of ``A`` with rows and columns of ``fixed`` dofs replaced by identity.

        The pattern is kept (entries are zeroed, not removed), so factorisations can reuse it.
        """
        mask = np.zeros(self.n, dtype=bool)
        mask[np.asarray(fixed, dtype=np.int64)] = True
        data = A.data.copy()
        data[mask[self.rows] | mask[self.indices]] = 0.0
        data[self.diag_pos[mask]] = 1.0
        return sp.csr_matrix((data, self.indices.copy(), self.indptr.copy()), shape=A.shape)

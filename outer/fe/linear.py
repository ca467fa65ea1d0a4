"""Sparse direct solves: PARDISO with symmetric diagonal scaling, reused symbolic analysis,
a residual check of every solve and a SuperLU fallback.

Graded meshes make the raw saddle-point matrices badly scaled (condition ~1e13); the symmetric
scaling ``S A S`` with ``S = diag(1 / sqrt(max_j |A_ij|))`` removes most of it (the pressure
rows have a zero diagonal, hence row maxima rather than diagonals). PARDISO's symbolic analysis
(phase 11) is redone only when the CSR pattern changes; numeric factorisation (22) and solve
(33) are done per matrix. Symmetric matrices (the constrained tangents of the mixed problems)
use PARDISO's symmetric indefinite mode (``mtype = -2``, Bunch-Kaufman pivoting, upper
triangle): on the graded Q2/P1disc meshes the unsymmetric mode (``mtype = 11``) perturbed about
10 pivots that no refinement repaired (residual ~50 on the both-faces slab cell), while the
symmetric mode reaches 1e-11 after one or two refinement sweeps and factorises 2-3x faster. If PARDISO is missing, raises, or returns a solution whose scaled
residual exceeds ``rtol``, SuperLU is used instead; the choice is recorded in ``last``.
"""

from __future__ import annotations

import hashlib
import logging

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ConvergenceError

__all__ = ["LinearSolver", "solve", "symmetric_scaling"]

log = logging.getLogger(__name__)

try:  # pragma: no cover - availability depends on the platform
    import pypardiso as _pypardiso
except Exception:  # noqa: BLE001
    _pypardiso = None


def symmetric_scaling(A: sp.csr_matrix) -> np.ndarray:
    """Scaling vector ``s`` with ``s_i = 1/sqrt(max_j |A_ij|)`` (1 for empty rows)."""
    m = abs(A).max(axis=1).toarray().ravel()
    m[m == 0] = 1.0
    return 1.0 / np.sqrt(m)


def _is_symmetric(A: sp.csr_matrix, rtol: float = 1e-12) -> bool:
    """``max |A - A^T| <= rtol max |A|``."""
    d = abs(A - A.T)
    return d.nnz == 0 or float(d.max()) <= rtol * float(abs(A).max())


def _pattern_key(A: sp.csr_matrix) -> str:
    return hashlib.sha1(A.indptr.tobytes() + A.indices.tobytes()).hexdigest()


class LinearSolver:
    """Reusable direct solver for square sparse systems (symmetric or not).

    Parameters
    ----------
    backend
        ``"pardiso"`` (falls back to SuperLU when needed) or ``"superlu"``.
    rtol
        Largest accepted relative residual ``|S(A x - b)| / |S b|`` of the scaled system.
    refinement_steps
        Extra iterative-refinement sweeps with the PARDISO factors before falling back.

    Attributes
    ----------
    last : dict
        Backend used, residual and whether a fallback happened, for the latest solve.
    n_analyses, n_fallbacks : int
        Counters (symbolic analyses done, fallbacks to SuperLU).
    """

    def __init__(self, backend: str = "pardiso", rtol: float = 1e-8, refinement_steps: int = 8):
        self.refinement_steps = refinement_steps
        self.backend = backend if _pypardiso is not None else "superlu"
        self.rtol = rtol
        self._ps = None
        self._key = None
        self._Ap = None
        self._As = None
        self._s = None
        self._lu = None
        self.last: dict = {}
        self.n_analyses = 0
        self.n_fallbacks = 0

    # ---------------------------------------------------------------- factorisation
    def factorize(self, A: sp.spmatrix) -> None:
        """Scale and factorise ``A`` (analysis reused if the pattern is unchanged)."""
        A = sp.csr_matrix(A)
        A.sort_indices()
        s = symmetric_scaling(A)
        As = sp.csr_matrix(A.multiply(s[:, None]).multiply(s[None, :]))
        As.sort_indices()
        if As.nnz != A.nnz:  # keep the pattern (multiply may drop zeros)
            As = sp.csr_matrix((A.data * s[A.indices] * np.repeat(s, np.diff(A.indptr)), A.indices, A.indptr), A.shape)
        self._As, self._s, self._lu = As, s, None
        if self.backend == "pardiso":
            try:
                key = _pattern_key(As)
                if self._ps is None or key != self._key:
                    if self._ps is not None:
                        self._ps.free_memory(everything=True)
                    self._symmetric = _is_symmetric(As)
                    self._ps = _pypardiso.PyPardisoSolver(mtype=-2 if self._symmetric else 11)
                    self._Ap = self._pardiso_matrix(As)
                    self._ps.set_phase(11)
                    self._ps._call_pardiso(self._Ap, np.zeros((As.shape[0], 1)))
                    self._key = key
                    self.n_analyses += 1
                else:
                    if self._symmetric and not _is_symmetric(As):
                        raise ValueError("matrix lost its symmetry under an unchanged pattern")
                    self._Ap = self._pardiso_matrix(As)
                self._ps.set_phase(22)
                self._ps._call_pardiso(self._Ap, np.zeros((As.shape[0], 1)))
                return
            except Exception as exc:  # noqa: BLE001
                log.warning("PARDISO factorisation failed (%s); using SuperLU", exc)
                self._ps, self._key = None, None
        self._lu = spla.splu(sp.csc_matrix(As))

    def _pardiso_matrix(self, As: sp.csr_matrix) -> sp.csr_matrix:
        """What PARDISO sees: the upper triangle (pattern kept) in symmetric mode."""
        if not self._symmetric:
            return As
        coo = As.tocoo()
        keep = coo.row <= coo.col
        Ap = sp.csr_matrix((coo.data[keep], (coo.row[keep], coo.col[keep])), shape=As.shape)
        Ap.sort_indices()
        return Ap

    def _pardiso_solve(self, bs: np.ndarray) -> np.ndarray:
        # one right-hand side per call (mixing nrhs between calls corrupted MKL's memory here)
        self._ps.set_phase(33)
        B = bs.reshape(bs.shape[0], -1)
        cols = [self._ps._call_pardiso(self._Ap, np.ascontiguousarray(B[:, k])) for k in range(B.shape[1])]
        return np.column_stack(cols).reshape(bs.shape)

    def _superlu(self, bs: np.ndarray) -> np.ndarray:
        if self._lu is None:
            self._lu = spla.splu(sp.csc_matrix(self._As))
        return self._lu.solve(bs)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Solve with the current factorisation; ``b`` of shape (n,) or (n, k)."""
        if self._As is None:
            raise RuntimeError("factorize() must be called before solve()")
        b = np.asarray(b, dtype=float)
        bs = b * (self._s if b.ndim == 1 else self._s[:, None])
        used = "superlu"
        y = None
        if self._lu is None and self._ps is not None:
            try:
                self._ps.set_phase(33)
                y = self._pardiso_solve(bs)
                used = "pardiso"
                for _ in range(self.refinement_steps):  # iterative refinement
                    if self._residual(y, bs) <= self.rtol:
                        break
                    y = y + self._pardiso_solve(bs - self._As @ y)

            except Exception as exc:  # noqa: BLE001
                log.warning("PARDISO solve failed (%s)", exc)
                y = None
        res = self._residual(y, bs)
        if y is None or not res <= self.rtol:
            if y is not None:
                log.info("PARDISO residual %.2e > %.1e; falling back to SuperLU", res, self.rtol)
                self.n_fallbacks += 1
            y = self._superlu(bs)
            used = "superlu"
            res = self._residual(y, bs)
            if not res <= max(self.rtol, 1e-6):
                raise ConvergenceError(f"linear solve inaccurate: scaled residual {res:.2e}", {"residual": res})
        self.last = {"backend": used, "residual": res}
        return y * (self._s if b.ndim == 1 else self._s[:, None])

    def _residual(self, y, bs) -> float:
        if y is None or not np.all(np.isfinite(y)):
            return np.inf
        r = self._As @ y - bs
        nb = np.linalg.norm(bs)
        return float(np.linalg.norm(r) / (nb if nb > 0 else 1.0))


def solve(A: sp.spmatrix, b: np.ndarray, backend: str = "pardiso", rtol: float = 1e-8) -> np.ndarray:
    """One-shot scaled, residual-checked sparse solve ``A x = b`` (see :class:`LinearSolver`)."""
    ls = LinearSolver(backend=backend, rtol=rtol)
    ls.factorize(A)
    return ls.solve(b)

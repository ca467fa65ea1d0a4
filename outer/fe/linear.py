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
symmetric mode reaches 1e-11 after one or two refinement sweeps and factorises 2-3x faster.
If PARDISO is missing, raises, or returns a solution whose scaled residual exceeds ``rtol``,
SuperLU is used instead; the choice is recorded in ``last``.

Cost: everything that depends only on the pattern (entry rows, transpose partners, the upper
triangle, PARDISO's 1-based index arrays) is built once per pattern, so a factorisation with an
unchanged pattern is O(nnz) gathers plus PARDISO's phase 22 (about half the CPU time of the
former per-call symmetry check, scaling by sparse products and COO rebuild, with bit-identical
results; ``docs/performance.md``). PARDISO handles are copied from one per process, so the
library search for ``mkl_rt`` runs once.
"""

from __future__ import annotations

import copy
import ctypes
import functools
import glob
import logging
import os
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ConvergenceError
from .threads import refresh as _refresh_threads
from .threads import single_threaded

__all__ = ["LinearSolver", "pardiso_solver", "solve", "symmetric_scaling"]

log = logging.getLogger(__name__)

def _import_pypardiso():
    """``pypardiso``, or None if it or MKL is missing.

    pypardiso looks for ``mkl_rt`` with ``find_library`` and then under ``sys.prefix`` only; in
    a virtual environment made from an interpreter that has MKL (``--system-site-packages``)
    the library sits under ``sys.base_prefix``, so PARDISO silently went missing there (every
    solve fell back to SuperLU). The base prefix is searched once and the path handed over by
    pypardiso's documented ``PYPARDISO_MKL_RT`` (only when the user has not set it).

    The variable is also set when ``mkl_rt`` sits directly in ``lib/`` of either prefix (where
    pip puts it): pypardiso otherwise walks the whole environment's tree for it, once at import
    (its module-level solver) and again for every solver it builds (2.6 s of a 50 s ``simulate
    --quick`` under load; 0.2-0.4 s each idle).
    """
    ours = False
    if "PYPARDISO_MKL_RT" not in os.environ:
        hits = [h for prefix in dict.fromkeys((sys.prefix, sys.base_prefix))
                for h in sorted(glob.glob(f"{prefix}/lib/libmkl_rt.so*"), key=len)]
        if hits:
            os.environ["PYPARDISO_MKL_RT"], ours = hits[0], True
    try:
        import pypardiso

        return pypardiso
    except ImportError:
        if ours:
            del os.environ["PYPARDISO_MKL_RT"]
            try:
                import pypardiso

                return pypardiso
            except Exception:  # noqa: BLE001
                pass
        if "PYPARDISO_MKL_RT" in os.environ or sys.base_prefix == sys.prefix:
            return None
    except Exception:  # noqa: BLE001
        return None
    hits = sorted(glob.glob(f"{sys.base_prefix}/[Ll]ib*/*mkl_rt*"), key=len) or sorted(
        glob.glob(f"{sys.base_prefix}/[Ll]ib*/**/*mkl_rt*", recursive=True), key=len
    )
    for path in hits:
        os.environ["PYPARDISO_MKL_RT"] = path
        try:
            import pypardiso

            log.debug("PARDISO: mkl_rt found in the base environment (%s)", path)
            return pypardiso
        except Exception:  # noqa: BLE001
            del os.environ["PYPARDISO_MKL_RT"]
    return None


_pypardiso = _import_pypardiso()


def symmetric_scaling(A: sp.csr_matrix) -> np.ndarray:
    """Scaling vector ``s`` with ``s_i = 1/sqrt(max_j |A_ij|)`` (1 for empty rows)."""
    m = abs(A).max(axis=1).toarray().ravel()
    m[m == 0] = 1.0
    return 1.0 / np.sqrt(m)


@functools.cache
def _pardiso_template():
    """The one ``PyPardisoSolver`` built per process: building one searches for ``mkl_rt``
    (find_library, then a glob over the whole environment: 0.2-2 s each time)."""
    ps = _pypardiso.PyPardisoSolver()
    _refresh_threads()  # MKL is loaded now: let the thread limit see it
    return ps


def pardiso_solver(mtype: int, matching: bool = False):
    """A fresh PARDISO handle of matrix type ``mtype`` without a new library search.

    A shallow copy of the cached template shares the loaded library and gets its own
    (zeroed) internal pointer, ``iparm`` and ``perm`` arrays, which is what a new
    ``PyPardisoSolver(mtype)`` holds. ``matching``: symmetric weighted matching and scaling
    (``iparm[10] = iparm[12] = 1``, MKL's other defaults for ``mtype = -2`` spelled out): on
    the saddle-point tangents about 9% of the pivots are perturbed without it, so each solve
    ends near ``1e-8`` and needs a second one; with it about 1 pivot in 5,000 is, and the
    first solve is at ``1e-14`` (docs/performance.md).
    """
    ps = copy.copy(_pardiso_template())
    ps.pt = np.zeros_like(ps.pt)
    ps.iparm = np.zeros_like(ps.iparm)
    ps.perm = np.zeros_like(ps.perm)
    ps.factorized_A = sp.csr_matrix((0, 0))
    ps.set_matrix_type(mtype)
    if matching:
        ps.iparm[[0, 1, 9, 10, 12, 17, 20]] = (1, 2, 8, 1, 1, -1, 1)
    return ps


class _Pattern:
    """Index maps of one CSR pattern, built once and reused for every matrix with it.

    ``rows`` (row of each stored entry), the permutation ``tpos`` taking each entry to its
    transpose partner (None if the pattern is not structurally symmetric), the positions
    ``upper`` of the upper triangle and its 1-based CSR arrays ``ia``, ``ja`` for PARDISO.
    """

    def __init__(self, A: sp.csr_matrix):
        n = A.shape[0]
        self.shape = A.shape
        self.indptr = A.indptr.copy()
        self.indices = A.indices.copy()
        self.rows = np.repeat(np.arange(n, dtype=np.int32), np.diff(A.indptr))
        self.full_rows = bool(np.all(np.diff(A.indptr) > 0))
        key = self.rows.astype(np.int64) * n + self.indices
        tkey = self.indices.astype(np.int64) * n + self.rows
        pos = np.searchsorted(key, tkey)  # sorted indices: key is increasing
        pos = np.minimum(pos, key.size - 1)
        self.tpos = pos if np.array_equal(key[pos], tkey) else None
        self.upper = np.flatnonzero(self.rows <= self.indices)
        ucount = np.bincount(self.rows[self.upper], minlength=n)
        self.ia = np.concatenate([[0], np.cumsum(ucount)]).astype(np.int32) + 1
        self.ja = self.indices[self.upper].astype(np.int32) + 1
        self.ia_full = A.indptr.astype(np.int32) + 1
        self.ja_full = A.indices.astype(np.int32) + 1
        self.has_diag = bool(np.all(np.bincount(self.rows[self.rows == self.indices], minlength=n) == 1))

    def matches(self, A: sp.csr_matrix) -> bool:
        """True if ``A`` (sorted CSR) has exactly this pattern."""
        return (
            A.shape == self.shape
            and A.nnz == self.indices.size
            and (A.indices is self.indices or np.array_equal(A.indices, self.indices))
            and np.array_equal(A.indptr, self.indptr)
        )

    def row_max_abs(self, data: np.ndarray) -> np.ndarray:
        """``max_j |A_ij|`` per row (0 for empty rows)."""
        if self.full_rows:
            return np.maximum.reduceat(np.abs(data), self.indptr[:-1])
        m = np.zeros(self.shape[0])
        np.maximum.at(m, self.rows, np.abs(data))
        return m

    def is_symmetric(self, data: np.ndarray, rtol: float = 1e-12) -> bool:
        """``max |A - A^T| <= rtol max |A|`` for values ``data`` in this pattern."""
        if self.tpos is None:
            return False
        amax = float(np.abs(data).max()) if data.size else 0.0
        return float(np.abs(data - data[self.tpos]).max(initial=0.0)) <= rtol * amax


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
    matching
        PARDISO's symmetric weighted matching (see :func:`pardiso_solver`). Measured per
        factorisation + 1.5 solves (the Newton loops' mix), one process: slab-cell tangents
        (3e4 and 6.3e4 dofs, graded meshes with contact rows) -9% to -29%, isolated-sulcus
        tangents (1e4) -33%, so :class:`inner.slab.cell.SlabCell` and the sulcus domain use it;
        the uniform anchor block +29% at 2e5 dofs (factorisation +77%), so it is not the default.

    Attributes
    ----------
    last : dict
        Backend used, residual and whether a fallback happened, for the latest solve.
    n_analyses, n_fallbacks : int
        Counters (symbolic analyses done, fallbacks to SuperLU).

    Notes
    -----
    Everything that depends only on the CSR pattern (row of each entry, transpose partner,
    upper-triangle positions, PARDISO's 1-based index arrays) is built once per pattern
    (:class:`_Pattern`); a factorisation with an unchanged pattern then costs two gathers for
    the scaling, one for the upper triangle and PARDISO's phase 22. Symmetry is decided once
    per pattern, on the first matrix; a later matrix that is not symmetric under the same
    pattern would fail the residual check of :meth:`solve` and be solved by SuperLU.
    Native libraries run single-threaded during the calls (:mod:`outer.fe.threads`).
    """

    def __init__(self, backend: str = "pardiso", rtol: float = 1e-8, refinement_steps: int = 8,
                 matching: bool = False):
        self.refinement_steps = refinement_steps
        self.matching = matching
        self.backend = backend if _pypardiso is not None else "superlu"
        if self.backend == "pardiso":
            _pardiso_template()  # load MKL now, so the thread limit of the first call covers it
        self.rtol = rtol
        self._ps = None
        self._pat = None
        self._symmetric = False
        self._pdata = None
        self._As = None
        self._s = None
        self._lu = None
        self.last: dict = {}
        self.n_analyses = 0
        self.n_fallbacks = 0

    # ---------------------------------------------------------------- factorisation
    def factorize(self, A: sp.spmatrix) -> None:
        """Scale and factorise ``A`` (analysis reused if the pattern is unchanged)."""
        with single_threaded():
            self._factorize(A)

    def _factorize(self, A: sp.spmatrix) -> None:
        if not (sp.issparse(A) and A.format == "csr"):
            A = sp.csr_matrix(A)
        if not A.has_sorted_indices:
            A = A.copy()
            A.sort_indices()
        new_pattern = self._pat is None or not self._pat.matches(A)
        if new_pattern:
            self._pat = _Pattern(A)
        pat = self._pat
        data = np.asarray(A.data, dtype=float)
        m = pat.row_max_abs(data)
        m[m == 0] = 1.0
        s = 1.0 / np.sqrt(m)
        ds = data * s[pat.rows] * s[pat.indices]
        As = sp.csr_matrix((ds, pat.indices, pat.indptr), shape=A.shape, copy=False)
        self._As, self._s, self._lu = As, s, None
        if self.backend == "pardiso":
            try:
                if new_pattern or self._ps is None:
                    if self._ps is not None:
                        self._ps.free_memory(everything=True)
                    self._symmetric = pat.has_diag and pat.is_symmetric(ds)
                    self._ps = pardiso_solver(-2 if self._symmetric else 11, self.matching)
                    self._pdata = ds[pat.upper] if self._symmetric else ds
                    self._call(11, np.zeros(A.shape[0]))
                    self.n_analyses += 1
                else:
                    self._pdata = ds[pat.upper] if self._symmetric else ds
                self._call(22, np.zeros(A.shape[0]))
                return
            except Exception as exc:  # noqa: BLE001
                log.warning("PARDISO factorisation failed (%s); using SuperLU", exc)
                self._ps = None
        self._lu = spla.splu(sp.csc_matrix(As))

    def _call(self, phase: int, b: np.ndarray) -> np.ndarray:
        """One PARDISO call on the prepared matrix; ``b`` of shape (n,) or (n, k): all ``k``
        right-hand sides in one call (column-major, as PARDISO reads them).

        The prepared 1-based index arrays are passed directly (pypardiso's own call converts
        and copies them every time).
        """
        ps, pat = self._ps, self._pat
        ia, ja = (pat.ia, pat.ja) if self._symmetric else (pat.ia_full, pat.ja_full)
        b = np.asfortranarray(b, dtype=float)
        nrhs = 1 if b.ndim == 1 else b.shape[1]
        x = np.zeros_like(b, order="F")
        err = ctypes.c_int32(0)
        i32p, f64p = ctypes.POINTER(ctypes.c_int32), ctypes.POINTER(ctypes.c_double)
        ps._mkl_pardiso(
            ps.pt.ctypes.data_as(ctypes.POINTER(ps._pt_type[0])),
            ctypes.byref(ctypes.c_int32(1)), ctypes.byref(ctypes.c_int32(1)),  # maxfct, mnum
            ctypes.byref(ctypes.c_int32(ps.mtype)), ctypes.byref(ctypes.c_int32(phase)),
            ctypes.byref(ctypes.c_int32(pat.shape[0])),
            self._pdata.ctypes.data_as(f64p), ia.ctypes.data_as(i32p), ja.ctypes.data_as(i32p),
            ps.perm.ctypes.data_as(i32p), ctypes.byref(ctypes.c_int32(nrhs)),
            ps.iparm.ctypes.data_as(i32p), ctypes.byref(ctypes.c_int32(0)),  # msglvl
            b.ctypes.data_as(f64p), x.ctypes.data_as(f64p), ctypes.byref(err),
        )
        if err.value != 0:
            raise _pypardiso.pardiso_wrapper.PyPardisoError(err.value)
        return x

    def _pardiso_solve(self, bs: np.ndarray) -> np.ndarray:
        # all columns in one call: the bordered Newton's two columns cost 0.65x two calls
        # (3e4-dof slab tangent); one and two columns alternate on the same factors
        # (tests/outer/test_fe_solve.py checks it against separate solves)
        return np.ascontiguousarray(self._call(33, bs))

    def _superlu(self, bs: np.ndarray) -> np.ndarray:
        if self._lu is None:
            self._lu = spla.splu(sp.csc_matrix(self._As))
        return self._lu.solve(bs)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Solve with the current factorisation; ``b`` of shape (n,) or (n, k)."""
        if self._As is None:
            raise RuntimeError("factorize() must be called before solve()")
        with single_threaded():
            return self._solve(b)

    def _solve(self, b: np.ndarray) -> np.ndarray:
        b = np.asarray(b, dtype=float)
        bs = b * (self._s if b.ndim == 1 else self._s[:, None])
        used = "superlu"
        y = None
        res = np.inf
        if self._lu is None and self._ps is not None:
            try:
                y = self._pardiso_solve(bs)
                used = "pardiso"
                for _ in range(self.refinement_steps + 1):  # iterative refinement
                    r = bs - self._As @ y
                    res = self._relative(r, bs, y)
                    if res <= self.rtol or _ == self.refinement_steps:
                        break
                    y = y + self._pardiso_solve(r)
            except Exception as exc:  # noqa: BLE001
                log.warning("PARDISO solve failed (%s)", exc)
                y = None
                res = np.inf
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

    @staticmethod
    def _relative(r, bs, y) -> float:
        if not np.all(np.isfinite(y)):
            return np.inf
        nb = np.linalg.norm(bs)
        return float(np.linalg.norm(r) / (nb if nb > 0 else 1.0))

    def _residual(self, y, bs) -> float:
        if y is None or not np.all(np.isfinite(y)):
            return np.inf
        return self._relative(bs - self._As @ y, bs, y)


def solve(A: sp.spmatrix, b: np.ndarray, backend: str = "pardiso", rtol: float = 1e-8) -> np.ndarray:
    """One-shot scaled, residual-checked sparse solve ``A x = b`` (see :class:`LinearSolver`)."""
    ls = LinearSolver(backend=backend, rtol=rtol)
    ls.factorize(A)
    return ls.solve(b)

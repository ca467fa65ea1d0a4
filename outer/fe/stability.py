"""Stability of a discrete saddle-point tangent: count its unstable modes from its inertia.

For ``M = [[K, B], [B^T, 0]]`` with ``B`` of full column rank ``n_p`` (the discrete
incompressibility constraint), Sylvester's law and the Haynsworth inertia formula give

    n_neg(M) = n_p + n_neg(K restricted to ker B^T),

so the number of unstable (energy-decreasing, incompressible) modes is ``n_neg(M) - n_p``.
The inertia is invariant under the symmetric scaling ``S M S`` used before factorising.
Dirichlet / contact constraints are removed first (rows and columns dropped).

Two routes: PARDISO's symmetric-indefinite factorisation (``mtype=-2``; inertia from
``iparm[21:23]``), and a dense ``scipy.linalg.ldl`` for small systems, which also serves as
the cross-check in the tests.
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .linear import _pypardiso, pardiso_solver, symmetric_scaling

__all__ = ["inertia", "count_unstable_modes"]

log = logging.getLogger(__name__)


def _inertia_dense(A: np.ndarray) -> tuple[int, int, int]:
    _, d, _ = sla.ldl(A, lower=True, hermitian=True)
    ev = np.linalg.eigvalsh(d) if d.shape[0] < 3 else None
    if ev is None:  # d is block diagonal with 1x1 and 2x2 blocks
        ev = []
        i, n = 0, d.shape[0]
        while i < n:
            if i + 1 < n and d[i + 1, i] != 0.0:
                ev.extend(np.linalg.eigvalsh(d[i : i + 2, i : i + 2]))
                i += 2
            else:
                ev.append(d[i, i])
                i += 1
        ev = np.array(ev)
    tol = 1e-13 * max(1.0, np.abs(ev).max())
    return int((ev > tol).sum()), int((ev < -tol).sum()), int((np.abs(ev) <= tol).sum())


def _inertia_pardiso(A: sp.csr_matrix) -> tuple[int, int, int]:
    U = sp.triu(A, format="csr")
    U = U + sp.diags(np.zeros(A.shape[0]))  # explicit diagonal (PARDISO symmetric needs it)
    U = sp.csr_matrix(U)
    U.sort_indices()
    ps = pardiso_solver(-2)
    ps.set_phase(12)
    ps._call_pardiso(U, np.zeros((A.shape[0], 1)))
    npos, nneg = int(ps.iparm[21]), int(ps.iparm[22])
    nperturbed = int(ps.iparm[13])
    ps.set_phase(-1)
    ps._call_pardiso(U, np.zeros((A.shape[0], 1)))
    if nperturbed:
        log.info("PARDISO perturbed %d pivots while computing the inertia", nperturbed)
    return npos, nneg, A.shape[0] - npos - nneg


def inertia(A: sp.spmatrix, method: str = "auto") -> tuple[int, int, int]:
    """Inertia ``(n_pos, n_neg, n_zero)`` of a symmetric sparse matrix.

    Parameters
    ----------
    A
        Symmetric matrix (it is symmetrically scaled first; inertia is unchanged).
    method
        ``"pardiso"``, ``"dense"`` or ``"auto"`` (PARDISO if available and n > 3000).
    """
    A = sp.csr_matrix(A)
    s = symmetric_scaling(A)
    As = sp.csr_matrix(sp.diags(s) @ A @ sp.diags(s))
    if method == "auto":
        method = "pardiso" if (_pypardiso is not None and A.shape[0] > 3000) else "dense"
    if method == "pardiso":
        return _inertia_pardiso(As)
    return _inertia_dense(As.toarray())


def _negative_pivots(A: sp.spmatrix) -> int:
    """Negative pivots of a symmetric LDL^T computed as LU without pivoting (fill-reducing
    symmetric ordering, ``diag_pivot_thresh=0``): by Sylvester's law their number is the
    number of negative eigenvalues as long as no pivot vanishes."""
    lu = spla.splu(
        sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )
    d = lu.U.diagonal()
    if np.any(d == 0) or not np.all(np.isfinite(d)):
        raise np.linalg.LinAlgError("zero pivot in the LDL^T inertia count")
    return int((d < 0).sum())


def count_unstable_modes(
    M: sp.spmatrix,
    p_index: np.ndarray,
    fixed: np.ndarray | None = None,
    method: str = "penalty",
    gamma: float = 1e4,
) -> int:
    """Number of unstable modes of a saddle-point tangent ``[[K, B], [B^T, 0]]``.

    Parameters
    ----------
    M
        Symmetric tangent (any dof order).
    p_index
        The multiplier (pressure) dofs; ``B`` must have full column rank on the free dofs.
    fixed
        Displacement dofs removed before counting (Dirichlet, active contact).
    method
        ``"penalty"`` (default, sparse): negative pivots of the augmented matrix
        ``K + gamma B W B^T`` (``W`` a diagonal normalisation, everything symmetrically
        scaled), whose negative eigenvalues are exactly those of ``K`` on ``ker B^T`` once
        ``gamma`` is large; the count is repeated with ``10 gamma`` and must agree.
        ``"dense"`` / ``"pardiso"``: ``n_neg(M) - n_p`` from the full inertia (dense LDL^T,
        exact but O(n^3); PARDISO with pivot perturbation, fast but unreliable on strongly
        graded meshes, kept for comparison).
    gamma
        Penalty factor relative to the scaled stiffness (entries of order 1).

    Notes
    -----
    For ``Z`` a basis of ``ker B^T`` and ``Y`` a complement, ``v^T (K + g B W B^T) v`` equals
    ``v^T K v`` on ``ker B^T`` and grows like ``g`` on the complement, so for ``g`` beyond
    ``|K| / beta^2`` (``beta`` the discrete inf-sup constant) the negative inertia of the
    augmented matrix equals that of ``Z^T K Z``: the unstable incompressible modes.
    """
    M = sp.csr_matrix(M)
    n = M.shape[0]
    p_index = np.asarray(p_index)
    drop = np.zeros(n, dtype=bool)
    if fixed is not None and len(fixed):
        drop[np.asarray(fixed)] = True
    if method in ("dense", "pardiso"):
        keep = np.flatnonzero(~drop)
        _, nneg, nzero = inertia(M[keep][:, keep], method=method)
        if nzero:
            log.warning("tangent has %d (near-)zero pivots", nzero)
        return nneg - int((~drop[p_index]).sum())
    isp = np.zeros(n, dtype=bool)
    isp[p_index] = True
    u = np.flatnonzero(~drop & ~isp)
    K = M[u][:, u]
    B = sp.csr_matrix(M[u][:, p_index[~drop[p_index]]])
    d = np.abs(K.diagonal())
    d[d == 0] = 1.0
    s = 1.0 / np.sqrt(d)
    Ks = sp.diags(s) @ K @ sp.diags(s)
    Bs = sp.diags(s) @ B
    cn = np.asarray(Bs.multiply(Bs).sum(axis=0)).ravel()
    cn[cn == 0] = 1.0
    P = Bs @ sp.diags(1.0 / cn) @ Bs.T
    counts = [_negative_pivots(Ks + g * P) for g in (gamma, 10.0 * gamma)]
    if counts[0] != counts[1]:
        log.warning("unstable-mode count depends on the penalty: %s; using the larger gamma", counts)
    return counts[1]

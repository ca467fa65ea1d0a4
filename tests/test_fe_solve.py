"""Scaled, residual-checked sparse solves with symbolic-analysis reuse and a SuperLU fallback."""

import numpy as np
import pytest
import scipy.sparse as sp

from outer.fe import linear as fesolve
from outer.fe.linear import LinearSolver


def _saddle(n=300, m=60, seed=0):
    rng = np.random.default_rng(seed)
    K = sp.random(n, n, 0.02, random_state=seed)
    K = K @ K.T + sp.diags(rng.uniform(1e-6, 1e6, n))  # badly scaled SPD block
    B = sp.random(n, m, 0.05, random_state=seed + 1) + sp.eye(n, m)
    return sp.csr_matrix(sp.bmat([[K, B], [B.T, None]])), rng.standard_normal(n + m)


@pytest.mark.parametrize("backend", ["pardiso", "superlu"])
def test_solve_badly_scaled_saddle_point(backend):
    # reason: symmetric scaling makes a 1e12-spread saddle-point system solvable to ~1e-10
    A, b = _saddle()
    x = fesolve.solve(A, b, backend=backend)
    assert np.linalg.norm(A @ x - b) / np.linalg.norm(b) < 1e-8


def test_analysis_reused_for_same_pattern():
    # reason: Newton iterations keep the pattern, so PARDISO's phase 11 must run only once
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    A, b = _saddle()
    ls = LinearSolver()
    for k in range(3):
        A.data *= 1.0 + 0.1 * k
        ls.factorize(A)
        x = ls.solve(b)
        assert np.linalg.norm(A @ x - b) / np.linalg.norm(b) < 1e-8
    assert ls.n_analyses == 1


def test_fallback_when_pardiso_is_wrong(monkeypatch):
    # reason: a wrong PARDISO answer must be caught by the residual check and replaced
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    A, b = _saddle()
    ls = LinearSolver(refinement_steps=0)
    ls.factorize(A)
    monkeypatch.setattr(ls, "_pardiso_solve", lambda bs: np.zeros_like(bs) + 1.0)
    x = ls.solve(b)
    assert ls.last["backend"] == "superlu" and ls.n_fallbacks == 1
    assert np.linalg.norm(A @ x - b) / np.linalg.norm(b) < 1e-8


def test_unsymmetric_matrix_uses_the_general_mode():
    # reason: symmetric mode only reads the upper triangle; an unsymmetric matrix must be solved
    # in full (mtype 11) to the same 1e-8
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    A, b = _saddle()
    A = sp.csr_matrix(A + sp.diags(np.linspace(0, 1, A.shape[0] - 1), 1, shape=A.shape))
    ls = LinearSolver()
    ls.factorize(A)
    x = ls.solve(b)
    assert not ls._symmetric and ls.last["backend"] == "pardiso"
    assert np.linalg.norm(A @ x - b) / np.linalg.norm(b) < 1e-8


def test_both_faces_cell_tangent_is_solved_by_pardiso():
    # reason: the constrained tangent of the both-faces cell (graded at two corners) defeated
    # the unsymmetric PARDISO mode (residual ~50, SuperLU fallback at ~10x the cost); the
    # symmetric indefinite mode must solve it to the 1e-8 acceptance without falling back
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    from inner.slab.cell import SlabCell
    from inner.slab.mesh import SlabMeshSpec

    cell = SlabCell("free", SlabMeshSpec(L=2.4, r_min=1e-4, r_min_bottom=1e-4, n_seg=6), "both")
    K = cell.model.pattern.constrain(cell.model.tangent(cell.reference_field(0.35)), cell.dirichlet)
    b = np.random.default_rng(0).standard_normal(cell.n_dofs)
    b[cell.dirichlet] = 0.0
    ls = LinearSolver()
    ls.factorize(K)
    x = ls.solve(b)
    assert ls._symmetric and ls.n_fallbacks == 0 and ls.last["backend"] == "pardiso"
    assert np.linalg.norm(K @ x - b) / np.linalg.norm(b) < 1e-8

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


def test_cached_pattern_factorisation_equals_a_fresh_one():
    # reason: the index maps (scaling, upper triangle, PARDISO's arrays) are built from the
    # first matrix of a pattern; after the values change, the reused maps must give the same
    # solution as a solver that sees the new matrix first (same arithmetic: to 1e-12)
    A, b = _saddle()
    n = A.shape[0]
    C = A.tocoo()  # explicit (zero) diagonal, as in FixedPattern: PARDISO's symmetric mode needs it
    A = sp.csr_matrix((np.r_[C.data, np.zeros(n)], (np.r_[C.row, np.arange(n)], np.r_[C.col, np.arange(n)])))
    A.sort_indices()
    for backend in ("pardiso", "superlu"):
        reused = LinearSolver(backend=backend)
        reused.factorize(A)
        reused.solve(b)
        A2 = A.copy()
        w = np.random.default_rng(3).uniform(0.5, 2.0, A2.nnz)
        A2.data *= 0.5 * (w + w[fesolve._Pattern(A).tpos])  # new values, still symmetric, same pattern
        assert fesolve._Pattern(A2).matches(A)  # reason: the test is about an unchanged pattern
        reused.factorize(A2)
        x_reused = reused.solve(b)
        fresh = LinearSolver(backend=backend)
        fresh.factorize(A2)
        x_fresh = fresh.solve(b)
        assert np.linalg.norm(x_reused - x_fresh) <= 1e-12 * np.linalg.norm(x_fresh)
        assert np.linalg.norm(A2 @ x_reused - b) / np.linalg.norm(b) < 1e-8  # reason: and it is right
        if backend == "pardiso" and fesolve._pypardiso is not None:
            assert reused.n_analyses == 1 and reused._symmetric  # reason: analysis reused, mode -2


def test_pattern_maps_scaling_and_symmetry():
    # reason: the per-pattern maps replace the row maxima of |A|, the transpose and the upper
    # triangle; they must reproduce them exactly (same values, no tolerance needed beyond 0)
    A, _ = _saddle()
    pat = fesolve._Pattern(A)
    assert np.array_equal(pat.row_max_abs(A.data), abs(A).max(axis=1).toarray().ravel())
    assert pat.is_symmetric(A.data)
    assert np.array_equal(A.data[pat.tpos], sp.csr_matrix(A.T).data)  # same pattern, sorted
    U = sp.triu(A, format="csr")
    assert np.array_equal(pat.ja - 1, U.indices) and np.array_equal(pat.ia - 1, U.indptr)
    B = A.copy()
    off = np.flatnonzero(pat.rows != pat.indices)[0]
    B.data[off] += 1e-6 * np.abs(A.data).max()  # one off-diagonal entry: no longer symmetric
    assert not pat.is_symmetric(B.data)


def test_pardiso_handles_are_independent():
    # reason: handles copied from the cached template must not share PARDISO's internal state:
    # two solvers factorising different matrices, used in turn, both stay right to 1e-8
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    (A1, b1), (A2, b2) = _saddle(seed=0), _saddle(n=200, m=40, seed=5)
    s1, s2 = LinearSolver(), LinearSolver()
    s1.factorize(A1)
    s2.factorize(A2)
    for _ in range(2):
        x1, x2 = s1.solve(b1), s2.solve(b2)
        assert np.linalg.norm(A1 @ x1 - b1) / np.linalg.norm(b1) < 1e-8
        assert np.linalg.norm(A2 @ x2 - b2) / np.linalg.norm(b2) < 1e-8
    assert s1._ps.pt is not s2._ps.pt and s1.last["backend"] == s2.last["backend"] == "pardiso"


def test_single_threaded_limits_and_restores():
    # reason: the solves must run with one thread per native library (the MKL/OpenBLAS clash)
    # and leave the process's own settings as they were afterwards (exact counts)
    threadpoolctl = pytest.importorskip("threadpoolctl")
    from outer.fe import threads

    LinearSolver()  # loads MKL (with PARDISO) before the controller is built
    threads.refresh()
    before = [lib["num_threads"] for lib in threadpoolctl.threadpool_info()]
    with threads.single_threaded():
        inside = [lib["num_threads"] for lib in threadpoolctl.threadpool_info()]
    after = [lib["num_threads"] for lib in threadpoolctl.threadpool_info()]
    assert inside and all(n == 1 for n in inside)
    assert after == before


def test_columns_in_one_call_mixed_with_single_columns():
    # reason: the bordered Newton solves two columns in one PARDISO call and other solves one;
    # alternating widths on the same factors (and refactorisations in between) must give the
    # separate solves' answers to round-off (1e-10 relative: the solves' rtol is 1e-8 and the
    # system is scaled, so a real mix-up of columns would be O(1))
    if fesolve._pypardiso is None:
        pytest.skip("pypardiso not available")
    A, _ = _saddle(n=400, m=80, seed=3)
    rng = np.random.default_rng(7)
    s = LinearSolver()
    for k in range(6):
        Ak = A.copy()
        Ak.data = Ak.data * (1.0 + 0.1 * k)
        s.factorize(Ak)
        B = rng.standard_normal((A.shape[0], 3))
        both = s.solve(B[:, :2])
        one = s.solve(B[:, 2])
        three = s.solve(B)
        sep = np.column_stack([s.solve(B[:, j]) for j in range(3)])
        scale = np.abs(sep).max()
        assert np.abs(both - sep[:, :2]).max() < 1e-10 * scale
        assert np.abs(one - sep[:, 2]).max() < 1e-10 * scale
        assert np.abs(three - sep).max() < 1e-10 * scale
        assert np.linalg.norm(Ak @ three - B) / np.linalg.norm(B) < 1e-8
    # PARDISO did every solve itself: a wrong multi-column call would be caught by the residual
    # check and solved by SuperLU, which the comparisons above alone would not notice
    assert s.n_fallbacks == 0 and s.last["backend"] == "pardiso"

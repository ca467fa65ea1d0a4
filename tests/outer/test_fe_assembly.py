"""Fixed-pattern assembly: same matrix as a COO sum, pattern independent of the values."""

import numpy as np
import scipy.sparse as sp

from outer.fe.assembly import FixedPattern


def _coo(dofs, ke, n):
    nd = dofs.shape[1]
    return sp.coo_matrix(
        (ke.ravel(), (np.repeat(dofs, nd, axis=1).ravel(), np.tile(dofs, (1, nd)).ravel())), shape=(n, n)
    ).toarray()


def test_assembly_matches_coo_sum():
    # reason: scattering via the precomputed map must equal summing duplicates (round-off only)
    rng = np.random.default_rng(1)
    dofs = np.array([[0, 1, 2], [2, 3, 1], [4, 5, 0]])
    ke = rng.standard_normal((3, 3, 3))
    P = FixedPattern(dofs, 7)
    assert np.abs(P.assemble(ke).toarray() - _coo(dofs, ke, 7)).max() < 1e-14
    fe = rng.standard_normal((3, 3))
    ref = np.bincount(dofs.ravel(), fe.ravel(), minlength=7)
    assert np.abs(P.assemble_vector(fe) - ref).max() < 1e-14


def test_pattern_survives_zeros_and_constraints():
    # reason: skfem.asm drops explicit zeros; the fixed pattern must not change (PARDISO reuses it)
    dofs = np.array([[0, 1, 2], [2, 3, 1]])
    P = FixedPattern(dofs, 5)
    A0 = P.assemble(np.zeros((2, 3, 3)))
    A1 = P.assemble(np.ones((2, 3, 3)))
    assert P.same_pattern(A0) and P.same_pattern(A1) and A0.nnz == A1.nnz == P.nnz
    C = P.constrain(A1, [1])
    assert P.same_pattern(C)
    dense = C.toarray()
    assert dense[1, 1] == 1.0 and np.count_nonzero(dense[1]) == 1 and np.count_nonzero(dense[:, 1]) == 1

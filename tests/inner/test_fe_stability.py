"""Unstable modes of the Q2/P1disc tangent along the homogeneous compression path.

The tangent at ``x = A(eps) X`` is the incremental operator; the continuum half-space is stable
below Biot's threshold (0.456), so every unstable mode below it is a spurious discrete mode.
"""

import numpy as np
import pytest

from inner.core.neohooke import NeoHookeMixed
from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.space import MixedSpace
from outer.fe.stability import count_unstable_modes
from outer.prestress import HomogeneousState


def _tangent(spec, eps):
    s = MixedSpace(graded_quarter_disc(spec))
    st = HomogeneousState(eps)
    z = np.zeros(s.n)
    z[: s.n_u] = ((st.A - np.eye(2)) @ s.node_x).T.ravel()
    z[s.p_dofs[:, 0]] = st.p0
    model = NeoHookeMixed(s)
    far, mirror = s.boundary_nodes("far"), s.boundary_nodes("mirror")
    fixed = np.concatenate([2 * far, 2 * far + 1, 2 * mirror])
    return model.tangent(z), np.arange(s.n_u, s.n), fixed, model.residual(z), fixed


def test_penalty_count_equals_dense_inertia():
    # reason: the sparse penalty count must equal n_neg(M) - n_p from a dense LDL^T exactly,
    # also when unstable modes exist (aspect 1 mesh at eps = 0.42 has some)
    spec = QuarterDiscSpec(R=1.0, r_min=0.2, n_theta=4, aspect=1.0)
    for eps in (0.30, 0.42):
        K, pidx, fixed, *_ = _tangent(spec, eps)
        dense = count_unstable_modes(K, pidx, fixed, method="dense")
        assert count_unstable_modes(K, pidx, fixed) == dense
    assert dense > 0


@pytest.mark.parametrize("r_min", [1e-3, 1e-5])
def test_q2p1disc_no_spurious_mode_up_to_038(r_min):
    # reason: Q2/P1disc on the split-triangle graded mesh (aspect 1.5) must be free of spurious
    # surface modes through eps_c (~0.354) with margin; measured: none up to 0.38, some at 0.40
    spec = QuarterDiscSpec(R=1.0, r_min=r_min, n_theta=4, aspect=1.5)
    for eps in (0.20, 0.30, 0.354, 0.36, 0.38):
        K, pidx, fixed, r, _ = _tangent(spec, eps)
        r[fixed] = 0.0
        assert np.abs(r).max() < 1e-12  # the homogeneous state is an exact discrete solution
        assert count_unstable_modes(K, pidx, fixed) == 0, eps


def test_spurious_modes_appear_beyond_the_window():
    # reason: documents the limit of the element pair (count grows with the number of rings,
    # i.e. mesh-scale modes): at eps = 0.42 on aspect 1 meshes modes exist well below Biot
    n = []
    for r_min in (1e-2, 1e-4):
        K, pidx, fixed, *_ = _tangent(QuarterDiscSpec(R=1.0, r_min=r_min, n_theta=4, aspect=1.0), 0.42)
        n.append(count_unstable_modes(K, pidx, fixed))
    assert 0 < n[0] < n[1]

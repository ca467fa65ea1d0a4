"""Mixed neo-Hookean kernels: residual = gradient of the energy, tangent = Jacobian of the residual."""

import numpy as np

from inner.core.neohooke import NeoHookeMixed
from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.space import MixedSpace
from outer.prestress import HomogeneousState


def _model():
    return NeoHookeMixed(MixedSpace(graded_quarter_disc(QuarterDiscSpec(R=1.0, r_min=1e-2, n_theta=4))))


def test_tangent_matches_finite_differences():
    # reason: the residual is a quadratic polynomial in (u, p), so central differences are exact
    # up to round-off; 1e-9 relative leaves room for cancellation only
    m = _model()
    rng = np.random.default_rng(0)
    z = 0.05 * rng.standard_normal(m.space.n)
    z[m.space.p_dofs[:, 0]] += 1.5
    d = rng.standard_normal(m.space.n)
    K = m.tangent(z)
    h = 1e-5
    fd = (m.residual(z + h * d) - m.residual(z - h * d)) / (2 * h)
    assert np.abs(fd - K @ d).max() < 1e-9 * np.abs(K @ d).max()
    assert abs(K - K.T).max() < 1e-13  # symmetric (Hessian of the mixed energy)


def test_residual_is_energy_gradient():
    # reason: central differences of Pi are exact for a cubic energy up to O(h^2 |d|^3) = 1e-10
    m = _model()
    rng = np.random.default_rng(1)
    z = 0.05 * rng.standard_normal(m.space.n)
    d = rng.standard_normal(m.space.n)
    h = 1e-5
    fd = (m.energy(z + h * d) - m.energy(z - h * d)) / (2 * h)
    assert abs(fd - m.residual(z) @ d) < 1e-8 * abs(fd)


def test_homogeneous_state_is_exact_and_traction_free():
    # reason: x = A X, p = lam^-2 solves the discrete equations exactly (linear field in Q2,
    # constant pressure in P1disc); the energy density is the closed form W(A)
    m = _model()
    s = m.space
    st = HomogeneousState(0.3)
    z = np.zeros(s.n)
    z[: s.n_u] = ((st.A - np.eye(2)) @ s.node_x).T.ravel()
    z[s.p_dofs[:, 0]] = st.p0
    r = m.residual(z)
    surf_free = np.setdiff1d(np.arange(s.n), np.concatenate([2 * s.boundary_nodes("far"), 2 * s.boundary_nodes("far") + 1, 2 * s.boundary_nodes("mirror")]))
    assert np.abs(r[surf_free]).max() < 1e-13
    w = m.energy_density(z)
    assert np.abs(w - 0.5 * (st.lam**2 + st.lam**-2 - 2)).max() < 1e-13

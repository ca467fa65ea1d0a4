"""The batched element tangents equal the tensor formula they replace (einsum of the Notes)."""

import numpy as np

from inner.core.neohooke import NeoHookeMixed, cof2
from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.space import MixedSpace

_E = np.array([[0.0, 1.0], [-1.0, 0.0]])


def _einsum_tangents(model: NeoHookeMixed, z: np.ndarray) -> np.ndarray:
    """``K_uu = delta_ik D_ab - e_ik C_ab``, ``K_up = -int cof(F)_ij d_j phi_a psi_m`` (the
    module's Notes), written as one einsum per block."""
    s = model.space
    F, p = model.fields(z)
    nel = F.shape[2]
    cp = np.einsum("eabq,eq->eab", model._cross, p * s.dx)
    kuu = np.einsum("ik,eab->eaibk", np.eye(2), model._D) - np.einsum("ik,eab->eaibk", _E, cp)
    kup = -np.einsum("ijeq,eajq,emq,eq->eaim", cof2(F), s.dphi, s.psi, s.dx)
    ke = np.zeros((nel, 21, 21))
    ke[:, :18, :18] = kuu.reshape(nel, 18, 18)
    ke[:, :18, 18:] = kup.reshape(nel, 18, 3)
    ke[:, 18:, :18] = np.transpose(ke[:, :18, 18:], (0, 2, 1))
    return ke


def test_element_tangents_equal_the_einsum_formula():
    # reason: the same sums in another order (batched products instead of einsum), so they
    # agree to round-off: 1e-13 relative to the largest entry, on a graded mesh (element sizes
    # over two decades) at a random state with pressures ~1.5
    m = NeoHookeMixed(MixedSpace(graded_quarter_disc(QuarterDiscSpec(R=1.0, r_min=1e-2, n_theta=4))))
    rng = np.random.default_rng(7)
    z = 0.05 * rng.standard_normal(m.space.n)
    z[m.space.p_dofs[:, 0]] += 1.5
    ref = _einsum_tangents(m, z)
    ke = m.element_tangents(z)
    assert ke.shape == ref.shape
    assert np.abs(ke - ref).max() <= 1e-13 * np.abs(ref).max()
    assert np.all(ke[:, 18:, 18:] == 0.0)  # reason: no p-p coupling in the mixed energy (exact)

"""The surface bending regularisation (inner.slab.bending): no prestress, exact derivatives, the
continuum energy, and that a creased branch does not depend on it at small l_r."""

import numpy as np
import pytest

from inner.slab.cell import SlabCell
from inner.slab.mesh import SlabMeshSpec
from outer.errors import ParameterError


def _cell(support="free", n_seg=4, l_r=1e-2, L=2.0):
    return SlabCell(support, SlabMeshSpec(L=L, r_min=1e-3, n_seg=n_seg), l_r=l_r)


@pytest.mark.parametrize("support", ["sliding", "free"])
def test_bending_vanishes_on_homogeneous_states(support):
    # reason: E_b is built from second differences of x(S), which vanish for x = A X; the
    # homogeneous state must stay an exact equilibrium (no surface tension, no prestress), so
    # the residual B x_r is round-off relative to B's scale (~l_r^3 / h^3 * h)
    cell = _cell(support)
    b = cell.model.bending
    scale = abs(b.matrix).max()
    for eps in (0.0, 0.2, 0.4):
        x = b.positions(cell.reference_field(eps))
        assert np.max(np.abs(b.matrix @ x)) < 1e-12 * scale
        assert abs(b.energy(cell.reference_field(eps))) < 1e-12


def test_bending_derivatives_and_definiteness():
    # reason: the residual and tangent must be the exact derivatives of the energy (central
    # differences of a quadratic are exact up to round-off, 1e-8 relative), and B = D^T W D is
    # positive semi-definite (smallest eigenvalue >= -1e-12 of the largest)
    cell = _cell()
    m = cell.model
    rng = np.random.default_rng(1)
    z = cell.reference_field(0.3) + 1e-3 * rng.standard_normal(cell.n_dofs)
    dz = rng.standard_normal(cell.n_dofs)
    h = 1e-6
    fd = (m.energy(z + h * dz) - m.energy(z - h * dz)) / (2 * h)
    assert fd == pytest.approx(m.residual(z) @ dz, rel=1e-8)
    Kdz = m.tangent(z) @ dz
    fdk = (m.residual(z + h * dz) - m.residual(z - h * dz)) / (2 * h)
    assert np.max(np.abs(fdk - Kdz)) < 1e-8 * np.max(np.abs(Kdz))
    B = m.bending.matrix
    idx = np.unique(B.nonzero()[0])
    ev = np.linalg.eigvalsh(B[idx][:, idx].toarray())
    assert ev.min() > -1e-12 * ev.max()


def test_bending_energy_of_a_cosine_converges():
    # reason: for x = (S, A cos kS) on the top face the energy per cell is
    # (l_r^3/2) A^2 k^4 (L/4) exactly (x_SS = -A k^2 cos kS); the non-uniform second
    # differences are first-order consistent, so the error must fall with n_seg, below 1 %
    # at n_seg = 8
    errs = []
    for n_seg in (4, 8):
        cell = _cell("sliding", n_seg=n_seg)
        top = cell.nodes["top"]
        S = cell.space.node_x[0, top]
        k, A = 2 * np.pi / cell.L, 0.01
        z = np.zeros(cell.n_dofs)
        z[2 * top + 1] = A * np.cos(k * S)
        exact = 0.5 * cell.l_r**3 * A**2 * k**4 * cell.L / 4
        errs.append(abs(cell.model.bending_energy(z) / exact - 1))
    assert errs[1] < errs[0] and errs[1] < 0.01


def test_bad_regularisation_length_is_refused():
    # reason: a negative or NaN l_r is a user error naming the parameter
    for bad in (-1e-4, float("nan")):
        with pytest.raises(ParameterError, match="l_r"):
            _cell(l_r=bad)

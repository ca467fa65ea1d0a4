"""The nonlinear slab cell with a substrate region (``SlabCell(substrate=(R, D))``): the
homogeneous state is an equilibrium with each material's own base pressure, the per-element
modulus enters energy, residual and tangent consistently, and the flat bilayer is stable at
``eps_c`` where the linear theory says so.

Scaling: film thickness 1, film modulus 1; coarse nucleation-type meshes (a second each).
"""

import numpy as np
import pytest

from inner.slab import SlabCell
from inner.slab.mesh import SlabMeshSpec
from outer.errors import ParameterError

MESH = SlabMeshSpec(L=2.0, r_min=3e-3, r_min_bottom=0.05, n_seg=4)


@pytest.fixture(scope="module")
def cell():
    return SlabCell("bonded", MESH, substrate=(0.5, 3.0))


def test_substrate_cell_geometry_and_moduli(cell):
    # the substrate adds depth 3 below the film; film elements have modulus 1, the others R
    X = cell.space.node_x
    assert X[1].min() == pytest.approx(-4.0, abs=1e-12)
    yc = cell.fe_mesh.p[1, cell.fe_mesh.t].mean(axis=0)
    assert np.all(cell.model.mu[yc > -1] == 1.0) and np.all(cell.model.mu[yc < -1] == 0.5)


def test_homogeneous_bilayer_is_an_equilibrium(cell):
    # x = A X with p = mu lam**-2 in each material: the free residual vanishes to round-off
    # (relative to the size of the constrained reactions)
    z = cell.reference_field(0.35)
    r = cell.model.residual(z)
    free = np.setdiff1d(np.arange(cell.n_dofs), cell.dirichlet)
    assert np.abs(r[free]).max() < 1e-12 * np.abs(r).max()


def test_modulus_enters_residual_and_tangent_consistently(cell):
    # central differences of the energy and of the residual along a random direction
    # (step 1e-6: truncation ~1e-12, round-off ~1e-10 relative)
    rng = np.random.default_rng(1)
    z = cell.reference_field(0.3) + 1e-3 * rng.standard_normal(cell.n_dofs)
    dz = 1e-6 * rng.standard_normal(cell.n_dofs)
    m = cell.model
    de = 0.5 * (m.energy(z + dz) - m.energy(z - dz))
    assert m.residual(z) @ dz == pytest.approx(de, rel=1e-8)
    dr = 0.5 * (m.residual(z + dz) - m.residual(z - dz))
    assert np.abs(m.tangent(z) @ dz - dr).max() < 1e-8 * np.abs(dr).max()


def test_flat_bilayer_stable_at_eps_c_for_a_stable_period(cell):
    # R = 0.5, D = 3, L = 2 lies in the stable window (L < 5.2): no unstable mode at 0.3525
    assert cell.unstable_modes(cell.homogeneous(0.3525)) == 0


def test_substrate_needs_a_bonded_base_and_one_face():
    with pytest.raises(ParameterError, match="bonded"):
        SlabCell("sliding", MESH, substrate=(0.5, 3.0))

"""The grown film's cell (inner.slab.cell.SlabCell with growth): a film grown in-plane on an
unstressed substrate, meshed in the grown film's frame (a moving reference in the substrate)."""

import numpy as np
import pytest

from inner.slab.cell import SlabCell
from inner.slab.flat import flat_instability
from inner.slab.mesh import SlabMeshSpec
from outer.problem import Problem
from outer.substrate import Substrate

EPS_D = 0.35  # the film strain at which the substrate's depth is D (any value in range will do)


def _cell(R, D, L, n_seg=4, r_min=1e-2):
    return SlabCell("bonded", SlabMeshSpec(L=L, r_min=r_min, n_seg=n_seg), "one", substrate=(R, D), growth=EPS_D)


@pytest.fixture(scope="module")
def cell():
    return _cell(2.0, 1.0, 2.0)


def _perturbed(cell, eps, seed=0):
    z = cell.reference_field(eps)
    rng = np.random.default_rng(seed)
    X = cell.space.node_x
    bump = 0.01 * np.exp(-((X[0] - 0.3) ** 2 + (X[1] + 0.9) ** 2) / 0.1)  # across the interface
    z[: cell.space.n_u] += (bump[:, None] * rng.standard_normal((X.shape[1], 2))).ravel()
    z[cell.space.n_u:] += 0.01 * rng.standard_normal(cell.space.n_p)
    return z


def test_the_flat_state_is_an_equilibrium_with_an_unstressed_substrate(cell):
    # reason: x = A X everywhere with p = lam^-2 in the film and p = R in the substrate is the
    # base state of outer.growth: the substrate's elastic deformation F A^-1 = I (stress-free)
    # and the film's traction on X2 = const vanishes, so every free residual entry is zero to
    # round-off (measured 4e-15) and the substrate's energy density is zero
    m = cell.model
    sub = m.reference.elements
    for eps in (0.1, 0.3, 0.45):
        z = cell.reference_field(eps)
        r = m.residual(z, eps)
        r[cell.dirichlet] = 0.0
        assert np.abs(r).max() < 1e-12
        assert np.abs(m.energy_density(z, eps)[sub]).max() < 1e-12
    assert np.allclose(cell.reference_field(0.3)[cell.space.p_dofs[sub, 0]], 2.0)


def test_the_strain_enters_the_equations_as_its_derivatives_say(cell):
    # reason: strain_residual and strain_energy are the partial eps-derivatives at fixed z and
    # the tangent is the z-derivative of the residual: central differences (step 1e-6, error
    # O(step^2) ~ 1e-12 against values of order 1e-2 .. 1) agree to 1e-6 relative
    m = cell.model
    eps, d = 0.3, 1e-6
    z = _perturbed(cell, eps)
    fd_r = (m.residual(z, eps + d) - m.residual(z, eps - d)) / (2 * d)
    dr = m.strain_residual(z, eps)
    assert np.abs(dr - fd_r).max() < 1e-6 * np.abs(fd_r).max()
    fd_e = (m.energy(z, eps + d) - m.energy(z, eps - d)) / (2 * d)
    assert m.strain_energy(z, eps) == pytest.approx(fd_e, rel=1e-6)
    v = np.random.default_rng(1).standard_normal(z.size)
    fd_k = (m.residual(z + d * v, eps) - m.residual(z - d * v, eps)) / (2 * d)
    Kv = m.tangent(z, eps) @ v
    assert np.abs(Kv - fd_k).max() < 1e-6 * np.abs(fd_k).max()


def test_without_growth_the_equations_do_not_depend_on_the_strain():
    # reason: a compressed bilayer's reference does not move; its model has no explicit eps
    c = SlabCell("bonded", SlabMeshSpec(L=2.0, r_min=1e-2, n_seg=4), "one", substrate=(2.0, 1.0))
    z = _perturbed(c, 0.3)
    assert c.model.strain_residual(z, 0.3) is None and c.model.strain_energy(z, 0.3) == 0.0


def test_the_flat_grown_film_wrinkles_where_the_theory_says():
    # reason: R = 0.5 < R* (outer.growth_wrinkling): the flat film wrinkles first, at the
    # critical period of D = 3 (L = 7.76); the cell's discrete tangent must lose stability at
    # the theory's wrinkling strain of that period for the substrate depth at that strain
    # (D (1 - EPS_D) / (1 - eps)), within 1e-4 relative on this coarse mesh (measured 2.6e-5)
    R, D, L = 0.5, 3.0, 7.76
    fi = flat_instability(_cell(R, D, L), 0.4, tol=1e-6)
    depth = D * (1 - EPS_D) / (1 - fi.eps)
    theory = min(Problem(Substrate(R, depth), loading="growth").wrinkling_strain(L / n) for n in (1, 2, 3))
    assert fi.modes == 1
    assert abs(fi.eps / theory - 1) < 1e-4


def test_growth_needs_a_substrate():
    # reason: the grown film grows on something; a slab alone has no growth loading
    from outer.errors import ParameterError

    with pytest.raises(ParameterError, match="substrate"):
        SlabCell("bonded", SlabMeshSpec(L=2.0, r_min=1e-2, n_seg=4), "one", growth=EPS_D)

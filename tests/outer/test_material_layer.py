"""The compressed layer of a law W(I1) (Gent): its modes, boundary rows and thresholds against the
neo-Hookean slab (outer.thresholds) and the Gent half-space (outer.material_biot)."""

import math

import numpy as np
import pytest

from outer.material import Gent
from outer.material_biot import mode_determinant, surface_instability
from outer.material_layer import (
    layer_bc_matrix,
    layer_buckling_strain,
    layer_mode_thresholds,
    layer_modes,
)
from outer.modes import Slab
from outer.thresholds import buckling_strain, mode_thresholds

SUPPORTS = ("sliding", "bonded", "free")
PERIODS = (0.5, 2.0, 8.0)


@pytest.mark.parametrize("eps", [0.05, 0.3, 0.5])
def test_neo_hookean_modes_are_the_closed_form(eps):
    # reason: for Jm = inf the roots are m/k = 1, 1/lam**2 and U1/U2 = -lam**2 m/k (outer.modes:
    # U1 = lam m, U2 = -k/lam); the eigenproblem is solved to round-off
    lam = 1 - eps
    m = layer_modes(Gent(math.inf), eps)
    assert np.allclose(m.mu.real, [1.0, lam**-2], rtol=1e-12, atol=0)
    assert np.allclose(m.vectors[0, :, 0].real, -(lam**2) * m.mu.real, rtol=1e-10, atol=0)
    assert np.allclose(m.vectors[1, :, 0], -m.vectors[0, :, 0], rtol=1e-12, atol=0)  # mirror
    assert not m.complex_pair


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("L", PERIODS)
def test_stiff_limit_reproduces_the_neo_hookean_slab(support, L):
    # reason (issue 28): Gent with Jm = 1e8 is the neo-Hookean slab to 1e-8 (its law differs by
    # E/Jm < 4e-9 below Biot's strain); supported slabs have no threshold below eps_B in both
    g, ref = layer_buckling_strain(Gent(1e8), support, L), buckling_strain(Slab(bottom=support), L)
    if ref is None:
        assert g is None
    else:
        assert abs(g.eps - ref.eps) < 1e-8 and g.k == ref.k and g.family == ref.family


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("L", PERIODS)
def test_every_mode_threshold_up_to_eps_07_is_the_neo_hookean_one(support, L):
    # reason: beyond Biot's strain too, each root of the mode determinant k = 2 pi / L is the
    # neo-Hookean slab's: Jm = inf to 1e-12 (same algebra, another basis), Jm = 1e8 to 3e-8
    # (there E = I1 - 3 reaches 4, so the law itself differs by E/Jm ~ 4e-8)
    k = 2 * math.pi / L
    ref = [t.eps for t in mode_thresholds(k, Slab(bottom=support), eps_max=0.7)]
    assert ref  # each has a threshold below 0.7
    for Jm, tol in ((math.inf, 1e-12), (1e8, 3e-8)):
        got = [t.eps for t in layer_mode_thresholds(Gent(Jm), k, support, eps_max=0.7)]
        assert len(got) == len(ref) and np.max(np.abs(np.subtract(got, ref))) < tol


@pytest.mark.parametrize("Jm", [10.0, 1e8])
@pytest.mark.parametrize("support", SUPPORTS)
def test_short_periods_tend_to_the_gent_half_space(Jm, support):
    # reason: at short period the modes live near the top face (coupling exp(-k)); the lowest
    # threshold tends to the half-space's eps_B(Jm) of route (a), to 1e-6 at L = 0.1, and gets
    # closer as L decreases
    eps_B = surface_instability(Gent(Jm)).eps_B
    gaps = [abs(layer_mode_thresholds(Gent(Jm), 2 * math.pi / L, support, eps_max=0.6)[0].eps - eps_B)
            for L in (1.0, 0.5, 0.1)]
    assert gaps[2] < 1e-6 and gaps[0] > gaps[1] > gaps[2]


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.52, 0.6])
def test_top_face_block_is_route_b_half_space_determinant(eps):
    # reason: in the thick-layer limit the top face's rows against the decaying pair are the
    # traction matrix of route (b); with unit columns its determinant is mode_determinant (two
    # codes for the same modes and rows: round-off, 1e-12); and the layer's determinant
    # factorises into the two faces' blocks (coupling exp(-40) ~ 4e-18)
    g = Gent(10.0)
    M = layer_bc_matrix(layer_modes(g, eps), 40.0, "sliding")
    A = M[:2, :2]
    assert abs(np.linalg.det(A / np.linalg.norm(A, axis=0)) - mode_determinant(g, eps)) < 1e-12
    full = np.linalg.det(M)
    assert abs(full - np.linalg.det(A) * np.linalg.det(M[2:, 2:])) < 1e-12 * abs(full)


@pytest.mark.parametrize("eps", [0.1, 0.45, 0.6])
def test_free_layer_splits_into_flexural_and_extensional(eps):
    # reason: the mid-plane mirror maps (a, b) to (-b, -a): det M = -det(A+B) det(A-B) to
    # round-off (1e-12 relative)
    M = layer_bc_matrix(layer_modes(Gent(10.0), eps), 3.0, "free")
    A, B = M[:2, :2], M[:2, 2:]
    full = np.linalg.det(M)
    assert abs(full + np.linalg.det(A + B) * np.linalg.det(A - B)) < 1e-12 * abs(full)


@pytest.mark.parametrize("support", SUPPORTS)
def test_stiffening_raises_the_thresholds(support):
    # reason (Jin & Suo): a stiffening law resists compression: the first threshold of each
    # period 0.5, 2, 8 is higher for Jm = 10 than for the neo-Hookean slab, or absent below
    # lock-up; by more than 1e-6 (both are solved to 1e-13; the smallest rise, the free slab's
    # Euler mode at L = 8 where I1 - 3 ~ 0.01, is ~1e-4)
    g = Gent(10.0)
    for L in PERIODS:
        k = 2 * math.pi / L
        gent = layer_mode_thresholds(g, k, support, eps_max=g.lockup_strain * (1 - 1e-9))
        neo = mode_thresholds(k, Slab(bottom=support), eps_max=0.7)[0].eps
        assert (gent[0].eps if gent else g.lockup_strain) > neo + 1e-6


@pytest.mark.parametrize("support", ["sliding", "bonded"])
def test_a_supported_gent_slab_has_no_threshold_below_eps_B(support):
    # reason: the note "a supported slab has no lower threshold" of the thresholds command: at
    # the periods 0.3, 1, 3 the first root below lock-up is at or above eps_B(10), to round-off
    # (1e-12; at L = 0.3 it is eps_B to 1e-14)
    g = Gent(10.0)
    eps_B = surface_instability(g).eps_B
    for L in (0.3, 1.0, 3.0):
        t = layer_mode_thresholds(g, 2 * math.pi / L, support, eps_max=g.lockup_strain * (1 - 1e-9))
        assert not t or t[0].eps > eps_B - 1e-12

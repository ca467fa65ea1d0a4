"""Finite-element cross-checks of the film-on-substrate theory (:mod:`outer.substrate_fe`):
the flat bilayer's unstable-mode count and the regular surface strain that fixes ``alpha``.

Scaling: film thickness 1, film modulus 1; substrate of depth 3 on a rigid base.
"""

import pytest

from outer.layer import regular_surface_strain
from outer.substrate import Substrate, wrinkling_strain
from outer.substrate_fe import bilayer_cell_mesh, element_modulus, regular_surface_strain_fe, \
    unstable_mode_counts

EPS = 0.3525


def test_bilayer_mesh_has_the_interface_on_element_boundaries():
    # every element lies wholly in the film or in the substrate, and the moduli are assigned
    # accordingly (centroid test vs vertex test must agree)
    mesh = bilayer_cell_mesh(3.0, 3.0, 8)
    y = mesh.p[1, mesh.t]
    film = (y >= -1.0 - 1e-12).all(axis=0)
    sub = (y <= -1.0 + 1e-12).all(axis=0)
    assert (film | sub).all()
    mu = element_modulus(mesh, 0.25)
    assert (mu[film] == 1.0).all() and (mu[sub] == 0.25).all()
    assert mesh.p[1].min() == pytest.approx(-4.0, abs=1e-12)


def test_flat_bilayer_mode_count_flips_at_the_spectral_wrinkling_strain():
    # R = 0.5, D = 3, L = 8: the discrete tangent has no unstable mode 0.003 below the
    # spectral wrinkling strain and exactly one 0.003 above it (the coarse mesh, n = 8, puts
    # its flip within 1e-3 of the spectral strain: validation/substrate_fe.py)
    s = Substrate(0.5, 3.0)
    ew = wrinkling_strain(s, 8.0)
    assert unstable_mode_counts(s, 8.0, [ew - 0.003, ew + 0.003], n=8) == [0, 1]


def test_stiff_substrate_bilayer_has_no_unstable_mode_up_to_040():
    # R = 5: no wrinkling below Biot's strain; the Q2/P1disc tangent (aspect 4) is free of
    # spurious surface modes to ~0.40, so none may be counted at eps_c or at 0.40
    assert unstable_mode_counts(Substrate(5.0, 3.0), 2.0, [EPS, 0.40], n=8) == [0, 0]


def test_fe_regular_surface_strain_of_a_soft_substrate_matches_the_spectral_one():
    # R = 0.5, L = 2 (flat at eps_c): Q2/P1disc with Betti extraction, n = 64 rows in the
    # film, agrees with the spectral solver to 2.5e-5 measured (tolerance 1e-4); alpha = 1 /
    # (a M) inherits the same relative agreement
    s = Substrate(0.5, 3.0)
    ref = regular_surface_strain(s.slab, EPS, 2.0)
    assert regular_surface_strain_fe(s, EPS, 2.0, n=64) == pytest.approx(ref, rel=1e-4)


@pytest.mark.slow
def test_fe_regular_surface_strain_of_a_stiff_substrate_converges_to_the_spectral_one():
    # R = 5: measured errors 4.8e-3 (n = 32) and 1.1e-5 (n = 64): the error falls by more
    # than 2**4 per halving (the extraction converges like h**4 or faster)
    s = Substrate(5.0, 3.0)
    ref = regular_surface_strain(s.slab, EPS, 2.0)
    e = [abs(regular_surface_strain_fe(s, EPS, 2.0, n=n) / ref - 1) for n in (32, 64)]
    assert e[1] < 1e-4 and e[0] / e[1] > 16

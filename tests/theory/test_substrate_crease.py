"""Creases in a film on a compliant substrate (:mod:`sulcasym.theory.film`): the two routes to
``alpha``, the energy, the limits, the refusals and the selected period.

Scaling: film thickness 1, film modulus 1, ``R = mu_substrate / mu_film``. The inner constants
are explicit test values near the package's (the theory is linear in ``1/a``).
"""

import numpy as np
import pytest

from outer.errors import ParameterError
from outer.layer import Source, regular_surface_strains
from outer.substrate import Substrate, stable_periods
from sulcasym.theory.bifurcation import bifurcation_system
from sulcasym.constants import InnerConstants
from sulcasym.theory.energy import reduced_energy_of
from sulcasym.theory import NoSelection, select_wavelength
from sulcasym.theory.film import (
    alpha_poles,
    film_curve,
)
from sulcasym.theory import alpha as slab_alpha

C = InnerConstants(eps_c=0.3525, a=-1.06)


@pytest.mark.parametrize("R, D", [(0.8, None), (5.0, None), (0.8, 3.0)])
def test_batched_alpha_and_energy_equal_the_bifurcation_route(R, D):
    # alpha() goes through bifurcation_system / reduced_energy_of; the batched curve
    # must give the same alpha and Delta E~ to round-off (1e-10)
    s = Substrate(R, D)
    Ls = [1.0, 2.2]
    alpha, energy = film_curve(Ls, s, C)
    for L, a, e in zip(Ls, alpha, energy):
        r = slab_alpha(L, s, "one", C)
        assert r.alpha == pytest.approx(a, rel=1e-10)
        assert r.reduced_energy == pytest.approx(e, rel=1e-10)
        system = bifurcation_system([Source(0.0, "top")], s.slab, C, L)
        assert reduced_energy_of(system, L) == pytest.approx(e, rel=1e-10)


def test_equal_moduli_halfspace_alpha_is_the_image_sum_closed_form():
    # R = 1: alpha = 1 / (a M) with M = -lam**2 pi**2 / (3 L**2) (half-space image sum), so
    # alpha grows like L**2 and no period is preferred (the half-space has no length scale)
    lam = 1.0 - C.eps_c
    for L in (1.0, 3.0):
        exact = -3 * L**2 / (C.a * lam**2 * np.pi**2)
        assert slab_alpha(L, Substrate(1.0), "one", C).alpha == pytest.approx(exact, rel=1e-9)
    # an edge is no selection: the energy still falls toward longer periods at L_max = 12
    with pytest.raises(NoSelection, match="toward longer periods") as none:
        select_wavelength(Substrate(1.0), "one", C)
    assert none.value.edge == "L_max" and none.value.L == pytest.approx(12.0, rel=1e-12)


@pytest.mark.parametrize("support, R", [("bonded", 1e4), ("free", 1e-4)])
def test_stiff_and_soft_limits_of_a_finite_substrate_are_the_bonded_and_free_slabs(support, R):
    # D = 3: R -> inf bonds the film to a rigid base, R -> 0 frees it; alpha at L = 2 (a
    # period at which the free slab is flat at eps_c) converges like R or 1/R (measured
    # ~4e-5 and ~1e-3 at these R): tolerance 3e-3
    ref = slab_alpha(2.0, support=support, constants=C)
    got = slab_alpha(2.0, Substrate(R, 3.0), "one", C)
    assert got.alpha == pytest.approx(ref.alpha, rel=3e-3)
    assert got.reduced_energy == pytest.approx(ref.reduced_energy, rel=3e-3)


def test_period_where_the_flat_bilayer_has_wrinkled_is_refused():
    # R = 0.3: the flat bilayer wrinkles below eps_c for periods beyond ~3.85; the message
    # names the strain and the stable windows
    s = Substrate(0.3)
    (a, b), = stable_periods(s, C.eps_c, 0.25, 12.0)
    with pytest.raises(ParameterError, match="wrinkles at eps"):
        slab_alpha(1.05 * b, s, "one", C)
    slab_alpha(0.95 * b, s, "one", C)  # inside the window: accepted


def test_sign_change_of_alpha_is_refused_and_located():
    # soft substrate (R = 0.5): alpha changes sign inside the stable window; the selection is
    # refused as for the free slab, and alpha_poles finds the period where 1/alpha = a M = 0
    s = Substrate(0.5)
    with pytest.raises(ParameterError, match="alpha changes sign"):
        select_wavelength(s, "one", C)
    poles = alpha_poles(s, C)
    assert len(poles) == 1
    Lp = poles[0]
    M = regular_surface_strains(s.slab, C.eps_c, [Lp * (1 - 1e-3), Lp, Lp * (1 + 1e-3)])
    assert abs(M[1]) < 1e-9 * abs(M[0])  # a zero of M, not a resonance
    assert M[0] * M[2] < 0
    alpha, _ = film_curve([0.9 * Lp, 1.1 * Lp], s, C)
    assert alpha[0] > 0 > alpha[1]  # supercritical below the pole, subcritical above


def test_selected_period_of_a_stiff_substrate_minimises_the_reduced_energy():
    # R = 5: an interior minimum; Delta E~ is larger 1 % to either side (by more than its
    # round-off) and the creases are supercritical
    s = Substrate(5.0)
    sel = select_wavelength(s, "one", C)
    assert sel.nature == "supercritical"
    _, e = film_curve([0.99 * sel.L, sel.L, 1.01 * sel.L], s, C)
    assert e[1] < e[0] - 1e-9 and e[1] < e[2] - 1e-9
    assert sel.reduced_energy == pytest.approx(e[1], rel=1e-12)

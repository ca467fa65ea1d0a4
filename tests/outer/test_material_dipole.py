"""The dipole response of a compressed layer of a law W(I1) (Gent): compliances, the moment per
amplitude and the regular surface strain M(L) against the neo-Hookean outer.layer, the
half-space limit, reciprocity and the effect of stiffening."""

import math

import numpy as np
import pytest

from outer.errors import ParameterError
from outer.layer import halfspace_coefficients
from outer.layer import moment_per_amplitude as nh_moment
from outer.layer import regular_surface_strain as nh_strain
from outer.material import Gent
from outer.material_dipole import (
    halfspace_c11,
    halfspace_compliance,
    moment_per_amplitude,
    outer_alpha,
    regular_surface_strain,
    regular_surface_strains,
    surface_compliance,
)
from outer.material_layer import layer_buckling_strain, layer_modes
from outer.modes import Slab, basis_exponents, component_factors
from outer.problem import Problem
from outer.substrate import Substrate

SUPPORTS = ("sliding", "bonded", "free")
PERIODS = (0.5, 2.0, 8.0)
EPS = 0.35  # near the neo-Hookean crease strain eps_c = 0.354


def _nh_c11(eps):
    lam = 1 - eps
    m = basis_exponents(np.array(1.0), lam)[:2]
    return float(np.sum(halfspace_coefficients(lam, "dipole") * component_factors(1.0, m, lam)["u1"]))


def test_neo_hookean_half_space_and_moment():
    # reason: Jm = inf is the neo-Hookean law exactly (2W' = 1, W'' = 0): c11 and the moments
    # are outer.layer's to round-off (another basis, the same algebra); Jm = 1e8 differs from
    # them by the law itself, O(E/Jm) with E = I1 - 3 = 0.79 at eps = 0.35: linear in 1/Jm
    for kind in ("dipole", "quadrupole"):
        assert moment_per_amplitude(Gent(math.inf), EPS, kind) == pytest.approx(
            nh_moment(EPS, kind), rel=1e-12)
    assert halfspace_compliance(Gent(math.inf), EPS)[0, 0] == pytest.approx(_nh_c11(EPS), rel=1e-12)
    assert halfspace_c11(Gent(math.inf), EPS) == pytest.approx(_nh_c11(EPS), rel=1e-12)
    dev = {Jm: moment_per_amplitude(Gent(Jm), EPS) / nh_moment(EPS) - 1 for Jm in (1e8, 1e6)}
    assert abs(dev[1e8]) < 3e-8
    assert dev[1e8] == pytest.approx(dev[1e6] / 100, rel=1e-3)  # the law's O(1/Jm), not noise


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("L", PERIODS)
def test_stiff_limit_reproduces_the_neo_hookean_regular_strain(support, L):
    # reason (issue 28): Jm = inf reproduces outer.layer.regular_surface_strain to round-off
    # (1e-11: different bases, same physics); at Jm = 1e8 the deviation is the law's own, linear
    # in 1/Jm (the Jm = 1e6 deviation over 100, to 1e-3 of itself), and below 1e-8 times
    # (1 + S), S = d ln M / d(1/Jm) measured at Jm = 1e6 (S ~ 14 for the free slab at L = 8,
    # whose flat state at eps = 0.35 is far past its flexural threshold 0.052)
    ref = nh_strain(Slab(bottom=support), EPS, L)
    assert regular_surface_strain(Gent(math.inf), support, EPS, L) == pytest.approx(ref, rel=1e-11)
    dev = {Jm: regular_surface_strain(Gent(Jm), support, EPS, L) / ref - 1 for Jm in (1e8, 1e6)}
    S = abs(dev[1e6]) * 1e6
    assert abs(dev[1e8]) < 1e-8 * (1 + S)
    assert abs(dev[1e8] - dev[1e6] / 100) < 1e-3 * abs(dev[1e6] / 100) + 1e-12


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("Jm", [30.0, 10.0, 3.0])
def test_thick_layer_limit_is_the_gent_half_space(support, Jm):
    # reason: at k = 40 the bottom's reflection is ~exp(-2 k mu_1) < 1e-20 (mu_1 >= 0.6 here), so
    # k C(k) is the half-space's c, computed from the two decaying modes alone, to 1e-8 and better
    g = Gent(Jm)
    assert layer_modes(g, EPS).mu[0].real > 0.6
    kC = 40.0 * surface_compliance(g, EPS, [40.0], support)[0]
    c = halfspace_compliance(g, EPS)
    assert np.max(np.abs(kC - c)) < 1e-8 * np.max(np.abs(c))


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("Jm", [math.inf, 10.0, 3.0])
def test_short_period_limit_is_the_half_space_row(support, Jm):
    # reason: at L = 0.1 the slab's correction to the half-space row is ~exp(-4 pi mu_1 / L) <
    # 1e-40; M is then the row's m c11 (2/L)(2 pi/L) zeta(-1) = -pi**2 lam**2 / (3 L**2) (module
    # Notes: m c11 = pi lam**2), the same for every law, to 1e-10
    L = 0.1
    expect = -math.pi**2 * (1 - EPS) ** 2 / (3 * L**2)
    assert regular_surface_strain(Gent(Jm), support, EPS, L) == pytest.approx(expect, rel=1e-10)


@pytest.mark.parametrize("Jm", [math.inf, 30.0, 10.0, 3.0, 1.5])
@pytest.mark.parametrize("eps", [0.1, 0.35])
def test_half_space_closed_forms(Jm, eps):
    # reason: c11 from the two decaying modes of the quadratic eigenproblem (numerical roots and
    # null vectors) against the closed form from the moduli (roots of the quadratic in mu**2,
    # the two rows eliminated by hand), and the moment from the modes against m c11 = pi lam**2
    # (module Notes), while m and c11 each change by a factor up to 6 over these laws: round-off
    g = Gent(Jm)
    c11 = halfspace_compliance(g, eps)[0, 0]
    assert c11 == pytest.approx(halfspace_c11(g, eps), rel=1e-12)
    assert moment_per_amplitude(g, eps) * c11 == pytest.approx(math.pi * (1 - eps) ** 2, rel=1e-12)


@pytest.mark.parametrize("support", SUPPORTS)
def test_compliance_is_reciprocal(support):
    # reason: Betti's theorem for the pre-stressed layer (major symmetry of C): the U1 of a unit
    # T2 cos load equals the U2 of a unit T1 sin load, C12 = C21, to round-off
    C = surface_compliance(Gent(10.0), EPS, [0.5, 2.0, 7.0], support)
    assert np.max(np.abs(C[:, 0, 1] - C[:, 1, 0])) < 1e-12 * np.max(np.abs(C))


def test_stiffening_moves_the_free_slabs_pole_away():
    # reason: M(L) has a pole where the flat layer's mode k = 2 pi / L buckles; stiffening raises
    # the free slab's threshold at L = 2 (0.418 neo-Hookean, 0.424 at Jm = 30, 0.440 at Jm = 10),
    # so just below the neo-Hookean threshold (eps = 0.415) M falls monotonically as Jm decreases
    t = {Jm: layer_buckling_strain(Gent(Jm), "free", 2.0).eps for Jm in (math.inf, 30.0, 10.0)}
    assert t[math.inf] < t[30.0] < t[10.0]
    M = [regular_surface_strain(Gent(Jm), "free", 0.415, 2.0) for Jm in (math.inf, 30.0, 10.0)]
    assert M[0] > M[1] > M[2] > 0 and M[0] > 5 * M[2]


def test_batched_periods_and_alpha():
    # reason: the batched solve is the one-period function (same modes, same sums, 1e-13);
    # outer_alpha is 1/M by definition
    g = Gent(10.0)
    Ls = [0.7, 2.0, 5.0]
    M = regular_surface_strains(g, "bonded", EPS, Ls)
    assert np.allclose(M, [regular_surface_strain(g, "bonded", EPS, L) for L in Ls],
                       rtol=1e-13, atol=0)
    assert np.allclose(outer_alpha(g, "bonded", EPS, Ls) * M, 1.0, rtol=1e-15, atol=0)


def test_problem_uses_the_material():
    # reason: a Gent problem's M is the Gent slab's, a neo-Hookean one's outer.layer's (the same
    # numbers, by construction); a Gent film is refused (not computed)
    g = Gent(10.0)
    assert Problem("sliding", material=g).regular_surface_strains(EPS, [2.0])[0] == \
        regular_surface_strain(g, "sliding", EPS, 2.0)
    assert Problem("sliding").regular_surface_strains(EPS, [2.0])[0] == \
        nh_strain(Slab(bottom="sliding"), EPS, 2.0)
    with pytest.raises(ParameterError, match="film"):
        Problem(Substrate(2.0), material=g).regular_surface_strains(EPS, [2.0])


def test_bad_input_is_refused():
    # reason: strains past lock-up, unknown supports and kinds, bad periods name the parameter
    g = Gent(1.0)  # eps_lock = 0.382
    with pytest.raises(ParameterError, match="lock-up"):
        regular_surface_strain(g, "sliding", 0.4, 2.0)
    with pytest.raises(ParameterError, match="support"):
        regular_surface_strain(g, "glued", 0.2, 2.0)
    with pytest.raises(ParameterError, match="kind"):
        moment_per_amplitude(g, 0.2, "octupole")
    with pytest.raises(ParameterError):
        regular_surface_strains(g, "free", 0.2, [-1.0])
    with pytest.raises(ParameterError, match="wavenumbers"):
        surface_compliance(g, 0.2, [0.0], "free")

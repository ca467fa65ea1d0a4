"""Matching theory: bifurcation reduction, alpha, energy consistency, validity.

The inner constants here are explicit test inputs (``TEST``), so these tests check the
mathematics of the theory independently of the inner FE. ``EPS_TEST = 0.354`` is the
literature critical strain used only as a test input (THEORY-NOTES section 2); ``a = -1.0`` is
arbitrary (alpha scales like 1/a, the reduced energy does not depend on a).
"""

import numpy as np
import pytest

from outer.errors import ParameterError
from outer.incremental import constraint, incremental_stress
from outer.layer import Source, regular_surface_strain
from outer.modes import Slab
from sulcasym.theory.bifurcation import bifurcation_system, free_face_gradient_basis
from sulcasym.constants import InnerConstants
from sulcasym.theory.energy import energy_gradient, pattern_energy, reduced_energy_of
from sulcasym.theory import alpha, alpha_curve, longest_stable_period, select_wavelength

EPS_TEST = 0.354
TEST = InnerConstants(eps_c=EPS_TEST, a=-1.0)


def _admissible_q(B, eps):
    """Pressure making dS22 = 0 for gradient B at a top-face point."""
    lam = 1 - eps
    return (B[1, 1] - lam**-2 * B[0, 0]) / lam


@pytest.mark.parametrize("eps", [0.2, EPS_TEST, 0.44])
def test_free_face_gradients_are_stretch_plus_rotation(eps):
    lam = 1 - eps
    basis = free_face_gradient_basis(lam)
    for B in basis:
        q = _admissible_q(B, eps)
        dS = incremental_stress(B, q, eps)
        # incompressible and traction-free on the face X2 = 0 to round-off
        assert abs(constraint(B, eps)) < 1e-14
        assert np.max(np.abs(dS[:, 1])) < 1e-13
    # the rotation basis element is W A with W skew: (B A^-1) antisymmetric
    R = basis[1] @ np.diag([1 / lam, lam])
    assert np.max(np.abs(R + R.T)) < 1e-14
    # any admissible gradient (constraint, dS12 = 0) is a combination of the two, with the
    # stretch coefficient equal to B11: solve the 3 linear conditions and compare
    rng = np.random.default_rng(1)
    B11, B21 = rng.normal(size=2)
    B = np.array([[B11, -B21 / lam**2], [B21, -B11 / lam**2]])
    c = np.linalg.lstsq(basis.reshape(2, 4).T, B.ravel(), rcond=None)[0]
    assert np.allclose(c[0], B11, atol=1e-13)
    assert np.max(np.abs(c[0] * basis[0] + c[1] * basis[1] - B)) < 1e-13


@pytest.mark.parametrize("support", ["sliding", "bonded"])
def test_alpha_is_inverse_of_a_times_regular_strain(support):
    # one sulcus per period: alpha = 1 / (a sigma) with sigma the regular surface strain
    for L in (1.0, 2.0, 5.0):
        sigma = regular_surface_strain(Slab(bottom=support), EPS_TEST, L)
        r = alpha(L, support, "one", TEST)
        assert r.alpha == pytest.approx(1 / (TEST.a * sigma), rel=1e-12)
        r2 = alpha(L, support, "one", InnerConstants(EPS_TEST, a=-2.0))
        # alpha ~ 1/a exactly; the reduced energy does not depend on a
        assert r2.alpha == pytest.approx(r.alpha / 2, rel=1e-12)
        assert r2.reduced_energy == pytest.approx(r.reduced_energy, rel=1e-12)


def test_sliding_slab_supercritical_with_interior_maximum():
    Ls = np.linspace(0.5, 6.0, 56)
    a = np.array([r.alpha for r in alpha_curve(Ls, "sliding", "one", TEST)])
    # paper: alpha > 0 for all L for a supported, freely sliding slab
    assert np.all(a > 0)
    i = int(np.argmax(a))
    # interior maximum (paper: near L = 2.3); ours: within 2..3 thicknesses
    assert 0 < i < len(Ls) - 1 and 2.0 <= Ls[i] <= 3.0, Ls[i]


def test_selected_wavelength_sliding_near_two():
    w = select_wavelength("sliding", "one", TEST)
    # paper: L ~ 2 for the sliding slab; a 10% band allows for eps_c and the paper's rounding
    assert w.L == pytest.approx(2.0, rel=0.1)
    assert w.reduced_energy < 0 and w.alpha > 0  # an edge would have raised NoSelection
    assert w.L_eulerian == pytest.approx((1 - EPS_TEST) * w.L, rel=1e-14)


@pytest.mark.parametrize("faces", ["one", "both"])
def test_unsupported_slab_L24_subcritical(faces):
    # paper Fig. 2: unsupported slab, L = 2.4, alpha < 0 for both patterns
    r = alpha(2.4, "free", faces, TEST)
    assert r.alpha < 0 and r.nature == "subcritical"
    assert r.reduced_energy > 0  # a barrier, not a gain
    if faces == "both":
        assert r.alpha_per_sulcus[0] == pytest.approx(r.alpha_per_sulcus[1], rel=1e-10)


def test_energy_stationarity_reproduces_bifurcation_equations():
    srcs = [Source(0.0, "top"), Source(0.9, "top"), Source(2.0, "bottom")]
    system = bifurcation_system(srcs, Slab(bottom="free"), TEST, 2.4)
    delta = 1e-3
    rng = np.random.default_rng(0)
    h2 = rng.uniform(0, 1e-3, size=3)
    g = energy_gradient(system, h2, delta)
    fd = np.empty(3)
    for i in range(3):
        e = np.zeros(3)
        e[i] = 1e-7
        fd[i] = (pattern_energy(system, h2 + e, delta) - pattern_energy(system, h2 - e, delta)) / 2e-7
    # E is quadratic: central differences are exact up to round-off of E (~1e-16 / 1e-7)
    assert np.max(np.abs(fd - g)) < 1e-7 * np.max(np.abs(g))
    h2_eq = delta * system.depths_squared_per_delta()
    assert np.max(np.abs(energy_gradient(system, h2_eq, delta))) < 1e-13
    assert np.max(np.abs(system.residual_strain(h2_eq, delta))) < 1e-14


def test_reduced_energy_equals_energy_at_equilibrium():
    L, delta = 2.0, 1e-3
    r = alpha(L, "sliding", "one", TEST)
    system = bifurcation_system([Source(0.0)], Slab(), TEST, L)
    E = pattern_energy(system, [r.alpha * delta], delta)
    assert E / (L * delta**2) == pytest.approx(r.reduced_energy, rel=1e-12)
    assert reduced_energy_of(system, L) == pytest.approx(r.reduced_energy, rel=1e-14)


def test_validity_checks():
    # the flat free slab of period 3 is already buckled at eps_c (flexural threshold < eps_c)
    L_max = longest_stable_period("free", EPS_TEST)
    assert 2.4 < L_max < 3.0
    with pytest.raises(ParameterError, match="unstable"):
        alpha(3.0, "free", "one", TEST)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ParameterError, match="L"):
            alpha(bad, "sliding", "one", TEST)
    with pytest.raises(ParameterError, match="support"):
        alpha(2.0, "glued", "one", TEST)
    with pytest.raises(ParameterError, match="faces"):
        alpha(2.0, "sliding", "both", TEST)
    with pytest.raises(ParameterError, match="eps_c"):
        InnerConstants(eps_c=0.5, a=-1.0)


def test_wavelength_refused_where_alpha_changes_sign():
    # unsupported slab: alpha changes sign at some L below the buckling limit, where
    # Delta E~ diverges; the theory refuses to select rather than return a divergent number
    with pytest.raises(ParameterError, match="changes sign"):
        select_wavelength("free", "one", TEST)


@pytest.mark.parametrize("support", ["sliding", "bonded", "free"])
def test_the_ends_of_the_period_range_give_the_limit_laws(support):
    # reason (issue 26, the ends of each valid range): at L -> 0 the slab is a half-space on
    # the period's scale, the only length is L, so alpha = C L**2 and Delta E~ = E1 L with the
    # same C, E1 for every support (to 1e-9 between L = 1e-3 and 1e-2: the bottom's image is
    # exp(-2 pi / L) away); at L -> 1e3 alpha tends to the isolated crease's limit of its
    # support, the bonded slab's within 1e-9 of L = 300, the sliding slab's like 1/L (the
    # change 300 -> 1000 is 2/3 of 100 -> 300 within 5 %)
    from sulcasym import alpha

    small = [alpha(L, support=support, constants=TEST) for L in (1e-3, 1e-2)]
    ref = [alpha(L, support="sliding", constants=TEST) for L in (1e-3, 1e-2)]
    for r, q, L in zip(small, ref, (1e-3, 1e-2)):
        assert r.alpha / L**2 == pytest.approx(small[0].alpha / 1e-6, rel=1e-9)
        assert r.alpha == pytest.approx(q.alpha, rel=1e-9)
        assert r.reduced_energy == pytest.approx(q.reduced_energy, rel=1e-9)
        assert r.reduced_energy / L == pytest.approx(small[0].reduced_energy / 1e-3, rel=1e-9)
    if support == "free":
        return  # a free slab that long has buckled at eps_c (refused, tests/outer)
    big = [alpha(L, support=support, constants=TEST).alpha for L in (100.0, 300.0, 1000.0)]
    if support == "bonded":
        assert big[2] == pytest.approx(big[1], rel=1e-9)
    else:
        assert (big[2] - big[1]) / (big[1] - big[0]) == pytest.approx(
            (1 / 300 - 1 / 1000) / (1 / 100 - 1 / 300), rel=0.05)


@pytest.mark.parametrize("support", ["sliding", "bonded", "free", "film"])
def test_the_batched_curve_is_alpha_period_by_period(support):
    # reason: alpha_curve solves one sulcus a period for all periods at once (alpha = 1/(a M),
    # M batched) and checks their flat stability in one batched determinant; it must give
    # alpha() of each period (to 1e-13: measured identical to the last bit) and refuse a period
    # alpha() refuses with the same message
    from outer.substrate import Substrate
    from sulcasym import alpha, alpha_curve

    s = Substrate(2.0, 3.0) if support == "film" else support
    Ls = [0.3, 0.9, 1.7, 2.6] + ([] if support == "free" else [6.0, 40.0])
    for r, L in zip(alpha_curve(Ls, s, "one", TEST), Ls):
        q = alpha(L, s, "one", TEST)
        assert r.alpha == pytest.approx(q.alpha, rel=1e-13)
        assert r.reduced_energy == pytest.approx(q.reduced_energy, rel=1e-13)
    if support == "free":
        with pytest.raises(ParameterError) as single:
            alpha(3.0, "free", "one", TEST)
        with pytest.raises(ParameterError) as batched:
            alpha_curve([1.0, 3.0], "free", "one", TEST)
        assert str(batched.value) == str(single.value)

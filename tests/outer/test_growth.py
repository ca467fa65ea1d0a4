"""A film grown by ``g`` on an unstressed substrate (:mod:`outer.growth`): the closed-form
impedance route against mode matching with the substrate's stretch taken to 1
(:mod:`outer.growth_modes`) and against an Eulerian (current-configuration) Stroh solution, and
the limits ``R -> 0``, ``R -> inf``, ``g -> 1``, each with a tolerance and a reason.

Scaling: grown film thickness 1, film modulus 1, ``R = mu_substrate / mu_film``.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from outer import growth, growth_modes, growth_wrinkling
from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.layer import regular_surface_strains
from outer.modes import Layer, Slab, bc_matrix
from outer.stack import stack_matrix, top_compliance
from outer.substrate import Substrate
from outer.substrate import critical_modulus_ratio as compression_critical_ratio
from outer.substrate import classical_wrinkling
from outer.substrate import wrinkling_curve as compression_wrinkling_curve
from outer.thresholds import buckling_strain, mode_thresholds
from outer.unstressed import surface_stiffness

EPS_C = 0.35252458177541046  # the package's eps_c (sulcasym.constants), kept out of outer/
SUBSTRATES = [Substrate(R, D) for R in (1e-3, 0.1, 0.5, 1.0, 3.0, 30.0, 1e3)
              for D in (None, 0.5, 3.0)]


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


# --- the unstressed substrate --------------------------------------------------------------

@pytest.mark.parametrize("depth", [None, 0.5, 3.0, 30.0])
def test_closed_form_stiffness_is_the_limit_of_the_prestretched_layer(depth):
    # outer.modes' single layer at stretch lam_s -> 1 (Richardson): the closed form of
    # outer.unstressed. Tolerance 1e-8: the mode basis of a layer loses ~1e-16/(kappa D)**4
    # to round-off (kappa D >= 0.025 here: measured <= 9e-10), elsewhere ~1e-13
    kappa = np.array([0.05, 0.1, 0.5, 1.0, 3.0, 10.0, 30.0])
    K = surface_stiffness(kappa, depth)
    Kb = growth_modes.unstressed_stiffness(kappa, depth)
    scale = np.max(np.abs(K), axis=(1, 2))[:, None, None]
    assert np.max(np.abs(K - Kb) / scale) < 1e-8
    assert np.array_equal(K, np.swapaxes(K, 1, 2))  # reciprocity


def test_stiffness_limits_halfspace_and_lubrication():
    # t = kappa D -> inf: the half-space 2 kappa 1 (to exp(-2t)); t -> 0: a layer with no net
    # flux, K11 -> 4/D and K22 -> 12/(kappa**2 D**3), relative corrections O(t**2) (t = 1e-3)
    deep = surface_stiffness(np.array([2.0]), 50.0)[0]
    assert np.allclose(deep, 4.0 * np.eye(2), rtol=0, atol=1e-13)
    kappa, D = 1e-3, 1.0
    K = surface_stiffness(np.array([kappa]), D)[0]
    assert abs(K[0, 0] * D / 4 - 1) < 1e-6
    assert abs(K[1, 1] * kappa**2 * D**3 / 12 - 1) < 1e-6
    # the series (t <= 1) and the exponential form (t > 1) meet continuously
    below, above = surface_stiffness(np.array([1.0, 1.0 + 1e-12]), 1.0)
    assert _rel(below, above) < 1e-11


# --- the stack of layers with their own stretches --------------------------------------------

@pytest.mark.parametrize("slab", [Slab("free"), Slab("bonded"), Substrate(0.3).slab,
                                  Substrate(3.0, 2.0).slab,
                                  Slab(bottom="free", layers=(Layer(1, 1), Layer(0.5, 2)))])
def test_stack_with_equal_stretches_is_bc_matrix(slab):
    # the same frame for every layer: the matrix of outer.modes, bit for bit
    k = np.geomspace(0.01, 50, 20)
    lam = np.linspace(0.6, 0.99, 20)
    assert np.array_equal(stack_matrix(k, [lam] * len(slab.layers), slab), bc_matrix(k, lam, slab))


# --- route 1 against route 2 ---------------------------------------------------------------

def test_compliance_impedance_route_matches_mode_matching():
    # every substrate, at strains below its lowest wrinkling strain (the flat state is stable:
    # the extrapolation in lam_s must not straddle a pole); requirement 1e-7, measured 5e-11
    k = np.array([0.05, 0.2, 0.7, 2.0, 6.0, 20.0])
    worst = 0.0
    for s in SUBSTRATES:
        e = growth_wrinkling.wrinkling_curve(s, np.geomspace(1e-3, 60, 22))
        e_min = np.nanmin(e) if np.any(np.isfinite(e)) else eps_biot()
        for f in (0.25, 0.5, 0.8):
            A = growth.surface_compliance(k, f * e_min, s)
            B = growth_modes.compliance(k, f * e_min, s)
            err = np.max(np.abs(A - B), axis=(1, 2)) / np.max(np.abs(A), axis=(1, 2))
            worst = max(worst, float(err.max()))
    assert worst < 1e-9


@pytest.mark.parametrize("R, D", [(1e-3, None), (1e-3, 3.0), (0.1, 0.5), (0.5, None),
                                  (1.0, 3.0), (1.5, None)])
def test_thresholds_impedance_route_match_mode_matching(R, D):
    # eps_w(k) is analytic in the substrate's stretch: extrapolated roots agree to round-off
    # (measured <= 9e-12). Roots within 1e-3 of eps_B are left out: there the film's surface
    # modes crowd (a pair within one grid step of the search at some lam_s = 1 +- 0.05)
    s = Substrate(R, D)
    k = np.geomspace(0.05, 10, 8)
    a = growth_wrinkling.wrinkling_curve(s, k)
    b = growth_modes.wrinkling_curve(s, k, eps_max=0.6)
    ok = a < eps_biot() - 1e-3
    assert ok.any()
    assert np.max(np.abs(a[ok] - b[ok]) / a[ok]) < 1e-9


def _stroh(kappa, mu, b1, b2, p0):
    """First-order system ``y' = A y`` of the increment in the current configuration.

    ``y = (V1, V2, X1, X2)``: ``v = V e^{i kappa x1}``, ``X`` the traction ``chi e2`` of the
    push-forward nominal stress increment ``chi = mu grad v B - dp 1 + p0 grad v^T`` (``B`` =
    diag(b1, b2) the base left Cauchy-Green tensor, ``p0`` the base pressure), ``div v = 0``,
    ``div chi = 0``. Independent of the reference frames of :mod:`outer.growth`: at an
    interface ``v`` and ``chi e2`` (a force per current length) are simply continuous.
    """
    ik = 1j * kappa
    A = np.zeros((4, 4), complex)
    A[0, 2], A[0, 1] = 1 / (mu * b2), -ik * p0 / (mu * b2)      # V1' from X1
    A[1, 0] = -ik                                               # div v = 0
    A[2, 0] = kappa**2 * (mu * b1 + p0) + kappa**2 * (mu * b2 + p0)
    A[2, 3] = -ik                                               # X1' = -(chi11),1
    A[3, 1] = kappa**2 * mu * b1
    A[3] -= ik * p0 * A[0]                                      # X2' = -(chi21),1
    return A


def _expm(A):
    """Matrix exponential: Taylor series of ``A / 2**s`` (``|A / 2**s| <= 1/2``, 24 terms: error
    ``< 1e-30``), squared ``s`` times (scipy's expm spends milliseconds on a 4x4 here)."""
    s = max(0, math.ceil(math.log2(max(np.abs(A).sum(axis=1).max(), 1e-300) / 0.5)))
    B = A / 2.0**s
    E = term = np.eye(4, dtype=complex)
    for n in range(1, 25):
        term = term @ B / n
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def _stroh_determinant(k, eps, R, D, lam_s):
    """Film (stretch ``lam``, current thickness ``1/lam``) on a substrate at stretch ``lam_s``
    (current depth ``D/lam_s``) on a rigid base: zero traction on top, ``v = 0`` at the base."""
    lam = 1 - eps
    kappa = k / lam  # the current wavenumber
    film = _expm(_stroh(kappa, 1.0, lam**2, lam**-2, lam**-2) / lam)
    sub = _expm(_stroh(kappa, R, lam_s**2, lam_s**-2, R * lam_s**-2) * D / lam_s)
    return np.linalg.det((film @ sub)[2:4, 2:4]).real


@pytest.mark.parametrize("R, D, k", [(1.0, 3.0, 0.8), (0.3, 3.0, 1.0), (0.5, 2.0, 0.5),
                                     (0.1, 3.0, 2.0)])
def test_thresholds_match_an_eulerian_stroh_solution(R, D, k):
    # a third, independent derivation (current configuration, matrix exponentials, no modal
    # basis): with the substrate at the film's stretch it reproduces the compressed bilayer of
    # outer.substrate (which checks the Stroh code), with lam_s = 1 the grown film. Roots by
    # Brent to 1e-15; agreement measured <= 3e-12 relative (the exponentials grow like
    # e^(2 kappa D) <= e^26, which costs digits of the determinant, not of its root)
    grid = np.linspace(0.01, eps_biot() - 1e-6, 60)

    def first_root(f):
        v = np.sign([f(e) for e in grid])
        j = np.nonzero(v[1:] != v[:-1])[0]
        return brentq(f, grid[j[0]], grid[j[0] + 1], xtol=1e-15, rtol=1e-15) if j.size else None

    s = Substrate(R, D)
    compressed = first_root(lambda e: _stroh_determinant(k, e, R, D, 1 - e))
    expected = compression_wrinkling_curve(s, [k])[0]
    if np.isnan(expected):  # R >= 1: no mode below eps_B when compressed together
        assert compressed is None
    else:
        assert abs(compressed / expected - 1) < 1e-10
    grown = first_root(lambda e: _stroh_determinant(k, e, R, D, 1.0))
    assert abs(grown / growth_wrinkling.wrinkling_curve(s, [k])[0] - 1) < 1e-10


def test_regular_strain_formula_reproduces_outer_layer_and_the_routes_agree():
    # the compliance formula with the compressed bilayer's compliance is
    # outer.layer.regular_surface_strains (to 1e-10: two summations of the same modes,
    # measured 1.4e-11); the grown film's strain by the two routes agrees to 1e-9 (measured 1.5e-11)
    Ls = [0.5, 1.0, 2.0, 4.0, 8.0]
    for s in (Substrate(2.0), Substrate(10.0, 3.0), Substrate(0.3, 0.5)):
        lam = 1 - EPS_C
        M = growth.regular_strain_from_compliance(
            lambda k: top_compliance(k, [lam, lam], s.slab)[:, 0, 0], EPS_C, Ls)
        assert _rel(M, regular_surface_strains(s.slab, EPS_C, Ls)) < 1e-10
        a = growth.regular_surface_strains(s, EPS_C, Ls)
        assert _rel(a, growth_modes.regular_surface_strains(s, EPS_C, Ls)) < 1e-9
        assert growth.regular_surface_strain(s, EPS_C, 2.0) == pytest.approx(a[2], rel=1e-13)


# --- limits ----------------------------------------------------------------------------

@pytest.mark.parametrize("D", [None, 3.0])
@pytest.mark.parametrize("L", [1.0, 2.4, 5.0])
def test_soft_substrate_gives_the_free_films_flexural_threshold(L, D):
    # R -> 0: the free film. The shift is linear in R (slope ~0.2 at these periods): 2e-7
    # at R = 1e-6, and its linear extrapolation to R = 0 leaves 1e-11
    free = buckling_strain(Slab("free"), L).eps
    e1 = growth_wrinkling.wrinkling_strain(Substrate(1e-6, D), L)
    e2 = growth_wrinkling.wrinkling_strain(Substrate(2e-6, D), L)
    assert 0 < e1 - free < 1e-6
    assert abs((e2 - free) / (e1 - free) - 2) < 1e-3
    assert abs(2 * e1 - e2 - free) < 1e-9


@pytest.mark.parametrize("D", [0.5, 3.0])
def test_rigid_substrate_layer_gives_the_bonded_slab(D):
    # R -> inf on a rigid base: the bonded slab, with corrections O(1/R) (the substrate's
    # compliance): at R = 1e4 they are 3e-5 (thresholds, above eps_B) and 1e-4 (regular
    # strain); the extrapolation in 1/R from R = 5e3, 1e4 reaches the bonded slab to 1e-6
    # (measured 1e-8 and 6e-9), hence alpha = 1/(a M) too
    stiff, stiffer = Substrate(5e3, D), Substrate(1e4, D)
    for k in (0.5, 1.0, 2.0):
        bonded = mode_thresholds(k, Slab("bonded"), eps_max=0.75)[0].eps
        e1 = growth_wrinkling.wrinkling_curve(stiffer, [k], eps_max=0.75)[0]
        e2 = growth_wrinkling.wrinkling_curve(stiff, [k], eps_max=0.75)[0]
        assert abs(e1 - bonded) < 1e-4
        assert abs((e2 - bonded) / (e1 - bonded) - 2) < 1e-2
        assert abs(2 * e1 - e2 - bonded) < 1e-6
    Ls = [1.0, 2.0, 4.0]
    bonded = regular_surface_strains(Slab("bonded"), EPS_C, Ls)
    M1 = growth.regular_surface_strains(stiffer, EPS_C, Ls)
    M2 = growth.regular_surface_strains(stiff, EPS_C, Ls)
    assert _rel(M1, bonded) < 2e-4
    assert _rel(2 * M1 - M2, bonded) < 1e-6


@pytest.mark.parametrize("R, D", [(1.0, None), (0.3, None), (0.3, 3.0), (5.0, 0.5)])
def test_small_growth_is_the_unstressed_bilayer(R, D):
    # g -> 1: film and substrate both unstressed, so the grown film's response and that of the
    # bilayer compressed together tend to the same limit, differing by O(eps) (the substrate's
    # prestress); cubic extrapolation from eps = 1e-4, 2e-4, 3e-4 leaves O(eps**3) + round-off
    # (measured <= 1e-9). R = 1, half-space: one unstressed half-space, C = 1/(2k) exactly. The
    # two routes agree there too (the film's basis is nearly degenerate as well; measured 5e-10)
    s = Substrate(R, D)
    k = np.array([0.1, 0.5, 1.0, 3.0, 10.0])
    diff, grown = [], []
    for eps in (1e-4, 2e-4, 3e-4):
        C = growth.surface_compliance(k, eps, s)
        diff.append(C - top_compliance(k, [1 - eps] * 2, s.slab))
        grown.append(C)
    scale = np.max(np.abs(grown[0]))
    assert abs(np.max(np.abs(diff[1])) / np.max(np.abs(diff[0])) - 2) < 1e-2
    assert np.max(np.abs(3 * diff[0] - 3 * diff[1] + diff[2])) / scale < 1e-8
    assert _rel(growth_modes.compliance(k, 1e-4, s), grown[0]) < 1e-8
    if R == 1.0 and D is None:
        limit = 3 * grown[0] - 3 * grown[1] + grown[2]
        assert np.max(np.abs(limit * (2 * k)[:, None, None] - np.eye(2))) < 1e-8


@pytest.mark.parametrize("R, D", [(0.3, None), (3.0, None), (0.3, 2.0), (30.0, 2.0)])
def test_scaled_determinant_has_a_finite_nonzero_limit_at_zero_strain(R, D):
    # the film's degenerate pair of exponents is divided out: a nonzero constant, linear in eps
    d = growth.mode_determinant(0.7, [1e-7, 1e-5], Substrate(R, D))
    assert abs(d[0]) > 1e-3
    assert abs(d[1] / d[0] - 1) < 1e-4


def test_thresholds_found_on_a_finer_grid_agree():
    # the lowest sign change on the default grid (steps 0.0025) against a bisection-free check:
    # no sign change of the determinant below eps_w on a grid 8 times finer
    s = Substrate(0.5)
    k = np.geomspace(0.1, 10, 12)
    e = growth_wrinkling.wrinkling_curve(s, k)
    for ki, ei in zip(k, e):
        top = ei if np.isfinite(ei) else eps_biot() - 1e-11
        fine = np.linspace(1e-6, top * (1 - 1e-9), 3000)
        d = growth.mode_determinant(ki, fine, s)
        assert np.all(np.sign(d) == np.sign(d[0]))


# --- wrinkling over all periods, R* -------------------------------------------------------

def test_critical_wrinkling_is_the_minimum_and_tends_to_the_classical_plate():
    s = Substrate(0.3, 3.0)
    w = growth_wrinkling.critical_wrinkling(s)
    assert not w.at_biot and w.g == pytest.approx(1 / (1 - w.eps), rel=1e-15)
    assert w.L_current == pytest.approx(w.L / w.g, rel=1e-14)
    # a minimum of eps_w(k), found to the root's precision
    side = growth_wrinkling.wrinkling_curve(s, [w.k * 0.99, w.k * 1.01])
    assert np.all(side > w.eps)
    assert growth_wrinkling.wrinkling_strain(s, w.L) == pytest.approx(w.eps, abs=1e-12)
    # stiff film: the plate on an (unstressed) incompressible half-space, eps_w = (3R)**(2/3)/4;
    # relative corrections O(eps_w) + O(k**2) ~ 1e-3 at R = 1e-5 (measured 6e-4, 2e-3 in L)
    R = 1e-5
    w = growth_wrinkling.critical_wrinkling(Substrate(R))
    eps_cl, L_cl = classical_wrinkling(R)
    assert abs(w.eps / eps_cl - 1) < 2e-3 and abs(w.L / L_cl - 1) < 5e-3


def test_no_wrinkle_below_biot_on_a_stiff_substrate():
    w = growth_wrinkling.critical_wrinkling(Substrate(2.0))
    assert w.at_biot and w.eps == eps_biot() and w.L == 0.0


def test_critical_modulus_ratio_separates_wrinkles_from_creases():
    # R*: the minimal wrinkling strain crosses eps_c there (Brent to 1e-12 in log R). It lies
    # above the compressed bilayer's R* (measured 0.871 against 0.648): near R = 1 the grown
    # film wrinkles first (at R = 1 at eps = 0.374, where the bilayer compressed together is
    # one half-space, stable up to eps_B; the Stroh test checks such thresholds independently)
    R_star = growth_wrinkling.critical_modulus_ratio(EPS_C)
    below = growth_wrinkling.critical_wrinkling(Substrate(R_star * (1 - 1e-4))).eps
    above = growth_wrinkling.critical_wrinkling(Substrate(R_star * (1 + 1e-4))).eps
    assert below < EPS_C < above
    assert R_star > compression_critical_ratio(EPS_C)


def test_critical_modulus_ratio_of_a_layer_is_below_the_halfspaces():
    # a rigid base at depth 3 stiffens the substrate: the layer needs a softer substrate to
    # wrinkle at eps_c (measured R* = 0.8621 against 0.8710)
    R_half = growth_wrinkling.critical_modulus_ratio(EPS_C)
    R_layer = growth_wrinkling.critical_modulus_ratio(EPS_C, depth=3.0)
    assert R_layer < R_half
    assert growth_wrinkling.critical_wrinkling(Substrate(R_half, 3.0)).eps > EPS_C


# --- inputs --------------------------------------------------------------------------

@pytest.mark.parametrize("call, parameter", [
    (lambda: growth_wrinkling.wrinkling_curve("substrate", [1.0]), "substrate"),
    (lambda: growth_wrinkling.wrinkling_curve(Substrate(1.0), [0.0]), "k"),
    (lambda: growth_wrinkling.wrinkling_curve(Substrate(1.0), [1.0], eps_max=1.0), "eps_max"),
    (lambda: growth_wrinkling.wrinkling_strain(Substrate(1.0), 0.0), "L"),
    (lambda: growth.surface_compliance([1.0], 0.5, Substrate(1.0)), "eps"),
    (lambda: growth.mode_determinant(1.0, [-0.1], Substrate(1.0)), "eps"),
    (lambda: growth.regular_surface_strains(Substrate(1.0), EPS_C, [1e4]), "Ls"),
    (lambda: growth_wrinkling.critical_modulus_ratio(EPS_C, depth=1e-9), "substrate_depth"),
    (lambda: growth_wrinkling.critical_modulus_ratio(EPS_C, bracket=(1e-9, 1.0)), "bracket"),
    (lambda: growth_wrinkling.critical_modulus_ratio(EPS_C, bracket=(2.0, 3.0)), "bracket"),
    (lambda: growth.growth_strain(1.0), "g"),
    (lambda: growth.growth_strain(2.0), "g"),
    (lambda: growth_modes.compliance([1.0], EPS_C, Substrate(1.0), h=0.5), "h"),
])
def test_bad_input_is_refused_naming_the_parameter(call, parameter):
    with pytest.raises(ParameterError) as e:
        call()
    assert e.value.parameter == parameter


def test_growth_ratio_and_film_strain_are_inverse():
    g = 1 / (1 - EPS_C)
    assert growth.growth_strain(g) == pytest.approx(EPS_C, rel=1e-15)
    assert growth.growth_ratio(EPS_C) == pytest.approx(g, rel=1e-15)
    assert math.isclose(growth.growth_strain(growth.growth_ratio(0.2)), 0.2, rel_tol=1e-15)

"""Film on a compliant substrate (:mod:`outer.substrate`): the exact half-space substrate, the
wrinkling thresholds of the flat bilayer and their limits, each with a tolerance and a reason.

Scaling: film thickness 1, film modulus 1, ``R = mu_substrate / mu_film``.
"""

import math

import numpy as np
import pytest

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.layer import regular_surface_strain, regular_surface_strains
from outer.modes import Layer, Slab
from outer.substrate import (
    Substrate,
    classical_wrinkling,
    critical_modulus_ratio,
    critical_wrinkling,
    stable_periods,
    unstable_band,
    wrinkling_curve,
    wrinkling_strain,
)
from outer.thresholds import buckling_strain, check_flat_stable, mode_determinant, mode_thresholds

EPS = 0.3525  # a strain near eps_c (the tests need no inner constants)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_substrate_rejects_invalid_modulus_and_depth(bad):
    # one sentence naming the parameter, as outer.validate spells it
    with pytest.raises(ParameterError, match="substrate_modulus") as e:
        Substrate(bad)
    assert e.value.parameter == "substrate_modulus"
    with pytest.raises(ParameterError, match="substrate_depth") as e:
        Substrate(1.0, bad)
    assert e.value.parameter == "substrate_depth"


def test_halfspace_bottom_is_only_for_the_bottom_face():
    with pytest.raises(ParameterError, match="top"):
        Slab(top="halfspace")


@pytest.mark.parametrize("R, D", [(0.3, None), (3.0, None), (0.3, 2.0), (3.0, 2.0)])
def test_scaled_determinant_has_a_finite_nonzero_limit_at_zero_strain(R, D):
    # the half-space substrate admits one coinciding exponent pair less (degeneracy order
    # 2 n - 1): the scaled determinant must tend to a nonzero constant, linearly in eps
    d = mode_determinant(0.7, [1e-7, 1e-5], Substrate(R, D).slab)
    assert abs(d[0]) > 1e-3
    assert abs(d[1] / d[0] - 1) < 1e-4


@pytest.mark.parametrize("k", [0.1, 1.0, 5.0])
def test_equal_moduli_on_a_halfspace_is_a_halfspace_biot(k):
    # R = 1: the bilayer is one half-space; its determinant vanishes at Biot's strain for every
    # k (round-off relative to its size at eps = 0.3) and no mode exists below it
    slab = Substrate(1.0).slab
    d = mode_determinant(k, [0.3, eps_biot()], slab)
    assert abs(d[1]) < 1e-9 * abs(d[0])
    assert np.all(np.isnan(wrinkling_curve(Substrate(1.0), np.geomspace(0.01, 50, 30))))
    assert critical_wrinkling(Substrate(1.0)).at_biot


@pytest.mark.parametrize("L", [1.0, 2.0, 5.0])
def test_equal_moduli_regular_strain_is_the_halfspace_image_sum(L):
    # R = 1: the regular surface strain of a row of unit dipoles in a half-space is the image
    # sum of u1,1 = -lam**2 / X1**2 (surface field of f1/r): -lam**2 pi**2 / (3 L**2);
    # the spectral sums agree to ~1e-11 (summation round-off)
    lam = 1.0 - EPS
    exact = -lam**2 * np.pi**2 / (3 * L**2)
    assert regular_surface_strain(Substrate(1.0).slab, EPS, L) == pytest.approx(exact, rel=1e-9)


def test_batched_regular_strains_equal_the_one_period_function():
    # one batched modal solve must reproduce each single-period solve to round-off
    slab = Substrate(0.4, 2.0).slab
    Ls = [0.7, 1.9, 4.0, 11.0]
    batched = regular_surface_strains(slab, EPS, Ls)
    single = [regular_surface_strain(slab, EPS, L) for L in Ls]
    np.testing.assert_allclose(batched, single, rtol=1e-12)


def test_halfspace_substrate_is_the_deep_limit_of_a_layer_on_a_rigid_base():
    # a substrate layer of depth D on a rigid base differs from the exact half-space by the
    # base's reflection, ~exp(-2 k1 D) for the first harmonic k1 = 2 pi / L: the observed
    # decay rate of the difference must be 2 k1 within 25 % (algebraic prefactors)
    L, R = 8.0, 0.5
    k1 = 2 * np.pi / L
    ref = regular_surface_strain(Substrate(R).slab, EPS, L)
    Ds = np.array([2.0, 3.0, 4.0, 5.0])
    diff = [abs(regular_surface_strain(Substrate(R, D).slab, EPS, L) - ref) for D in Ds]
    rate = -np.polyfit(Ds, np.log(diff), 1)[0]
    assert rate == pytest.approx(2 * k1, rel=0.25)


@pytest.mark.parametrize("R, D", [(0.05, None), (0.5, None), (0.5, 3.0), (0.9, 1.0)])
def test_wrinkling_curve_equals_the_first_mode_threshold(R, D):
    # the batched first roots (coarser strain grid, Illinois polishing) must be the first
    # thresholds of outer.thresholds.mode_thresholds (4x finer grid, Brent), to 1e-11
    s = Substrate(R, D)
    ks = np.array([0.05, 0.4, 1.0, 3.0])
    got = wrinkling_curve(s, ks)
    for k, e in zip(ks, got):
        t = mode_thresholds(k, s.slab)
        if not t:
            assert np.isnan(e)
        else:
            assert e == pytest.approx(t[0].eps, abs=1e-11)


def test_stiff_substrate_of_finite_depth_tends_to_the_bonded_slab():
    # R -> inf, D finite: the film is bonded to a rigid base; the bonded slab has no mode
    # below Biot's strain, and neither has a stiff bilayer (R = 1e3); its regular surface
    # strain converges to the bonded slab's like 1/R (ratio of errors 10 within 10 %)
    assert buckling_strain(Slab("bonded"), 2.0) is None
    assert math.isnan(wrinkling_strain(Substrate(1e3, 3.0), 2.0))
    ref = regular_surface_strain(Slab("bonded"), EPS, 2.0)
    e = [abs(regular_surface_strain(Substrate(R, 3.0).slab, EPS, 2.0) / ref - 1)
         for R in (1e3, 1e4)]
    assert e[1] < 1e-3
    assert e[0] / e[1] == pytest.approx(10.0, rel=0.1)


@pytest.mark.parametrize("D", [None, 3.0])
def test_soft_substrate_tends_to_the_free_film(D):
    # R -> 0: the free film's flexural buckling strain at L = 3 (below eps_c, the paper's
    # example of a buckled unsupported slab); the error falls like R (ratio 10 within 5 %)
    ref = buckling_strain(Slab("free"), 3.0).eps
    e = [wrinkling_strain(Substrate(R, D), 3.0) - ref for R in (1e-4, 1e-5)]
    assert abs(e[1]) < 1e-5
    assert e[0] / e[1] == pytest.approx(10.0, rel=0.05)


def test_stiff_film_tends_to_the_classical_small_strain_formula():
    # R -> 0 on a half-space: eps_w -> (3R)**(2/3)/4, L_w -> 2 pi (3R)**(-1/3) (plate on an
    # incompressible foundation, module notes); the relative error of eps_w is O(eps_w) ~
    # R**(2/3): check its size and its observed rate (2/3 within 0.05)
    Rs = np.array([1e-3, 1e-4, 1e-5])
    err_e, err_L = [], []
    for R in Rs:
        w = critical_wrinkling(Substrate(R))
        e0, L0 = classical_wrinkling(R)
        err_e.append(abs(w.eps / e0 - 1))
        err_L.append(abs(w.L / L0 - 1))
    assert err_e[-1] < 5e-4
    assert max(err_L[1:]) < 3e-3  # L_w of a flat minimum: located to ~1e-3
    rate = np.polyfit(np.log(Rs), np.log(err_e), 1)[0]
    assert rate == pytest.approx(2 / 3, abs=0.05)


def test_minimal_wrinkling_strain_rises_with_the_substrate_modulus():
    # a stiffer substrate restrains the film: the minimal wrinkling strain increases with R
    # (strictly, beyond the 1e-9 precision of the minimum) and stays below Biot's for R < 1
    e = [critical_wrinkling(Substrate(R)).eps for R in (0.05, 0.2, 0.5, 0.9)]
    assert np.all(np.diff(e) > 1e-6)
    assert e[-1] < eps_biot()


@pytest.mark.parametrize("R, D", [(0.3, None), (0.5, 3.0)])
def test_stable_periods_agree_with_the_flat_stability_check(R, D):
    # a period inside a stable window passes outer.thresholds.check_flat_stable at that strain;
    # one just beyond the window's end is refused by it (independent harmonic-by-harmonic test)
    s = Substrate(R, D)
    windows = stable_periods(s, EPS, 0.25, 12.0)
    assert windows and windows[0][0] == 0.25
    end = windows[0][1]
    check_flat_stable(s.slab, EPS, 0.5 * (0.25 + end))
    with pytest.raises(ParameterError, match="unstable"):
        check_flat_stable(s.slab, EPS, end * (1 + 1e-3))
    band = unstable_band(s, EPS, k_min=2 * np.pi / 12.0)
    # the first unstable period is where the first harmonic reaches the band's upper edge
    assert end == pytest.approx(2 * np.pi / band[0][1], rel=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("D", [None, 3.0])
def test_critical_modulus_ratio_makes_the_minimal_wrinkling_strain_eps(D):
    # R*: minimal wrinkling strain = eps (to the 1e-9 of the minimisation); a finite depth
    # stiffens the substrate, so R*(D = 3) < R*(half-space)
    Rs = critical_modulus_ratio(EPS, D)
    assert critical_wrinkling(Substrate(Rs, D)).eps == pytest.approx(EPS, abs=1e-8)
    if D is not None:
        assert Rs < critical_modulus_ratio(EPS, None)


def test_minimum_beside_a_period_with_no_mode_is_found():
    # reason (found by tests/cli/test_fuzz.py, phase-diagram --substrate-depth 0.5): at
    # R = 0.607 and 0.7791 on D = 0.5 a neighbour of the coarse minimum has no mode below eps_B
    # (eps_w = NaN), which made the refinement bracket NaN and the root polishing fail; the
    # neighbour counts as eps_B. The minimum must be finite, below eps_B, and rise with R
    # (strictly, beyond its 1e-9 precision) between the good ratios around them
    e = [critical_wrinkling(Substrate(R, 0.5)).eps for R in (0.5, 0.607, 0.7, 0.7791, 0.9)]
    assert np.all(np.isfinite(e)) and max(e) < eps_biot()
    assert np.all(np.diff(e) > 1e-6)

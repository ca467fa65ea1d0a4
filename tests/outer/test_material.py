"""Materials W(I1) (neo-Hookean, Gent): lock-up, stress, incremental moduli, Biot's instability."""

import math

import numpy as np
import pytest

from outer.biot import biot_stretch_ratio, eps_biot
from outer.errors import ParameterError
from outer.incremental import incremental_moduli as neo_hookean_moduli
from outer.material import (
    Gent,
    NeoHookean,
    derive_incremental_moduli,
    homogeneous_pressure,
    incremental_moduli,
    lockup_strain,
    nominal_stress,
)
from outer.material_biot import (
    gent_critical_stiffening,
    gent_secular_function,
    mode_determinant,
    secular_function,
    surface_instability,
)

CASES = [(NeoHookean(), 0.3), (Gent(math.inf), 0.45), (Gent(100.0), 0.3), (Gent(10.0), 0.5),
         (Gent(3.0), 0.5), (Gent(1.0), 0.35)]


@pytest.mark.parametrize("bad", [0.0, -1.0, -math.inf, math.nan, "3", True, None])
def test_gent_refuses_bad_locking_parameter(bad):
    # J_m must be a real > 0 (inf allowed): every other value names the parameter.
    with pytest.raises(ParameterError) as exc:
        Gent(bad)
    assert exc.value.parameter == "Jm"


@pytest.mark.parametrize("Jm", [1.0, 3.0, 30.0, 1e8])
def test_lockup_strain_reaches_Jm(Jm):
    # lam**2 + lam**-2 - 2 = Jm at lock-up; the closed form has no cancellation: round-off only.
    lam = 1 - lockup_strain(Jm)
    assert abs((lam**2 + lam**-2 - 2) / Jm - 1) < 1e-12
    assert lockup_strain(math.inf) == 1.0
    assert abs(lockup_strain(1.0) - (3 - math.sqrt(5)) / 2) < 1e-15  # 1 - 1/golden ratio


def test_strains_past_lockup_refused():
    # Gent(1) locks at eps = 0.381966: beyond it there is no finite energy.
    g = Gent(1.0)
    for eps in (g.lockup_strain, 0.4, 0.9):
        with pytest.raises(ParameterError) as exc:
            incremental_moduli(g, eps)
        assert exc.value.parameter == "eps" and "lock-up" in str(exc.value)
    incremental_moduli(g, 0.38)  # just below: accepted
    with pytest.raises(ParameterError):
        g.denergy(3.0 + 1.0)  # I1 - 3 = Jm


def test_gent_energy_and_derivatives():
    # W' and W'' against central differences of W (h = 1e-4: truncation ~1e-9); large Jm is
    # neo-Hookean to W_gent - W_nh = E**2 / (4 Jm) + O(Jm**-2).
    g = Gent(5.0)
    I1, h = np.array([3.2, 4.5, 7.0]), 1e-4
    dW = (g.energy(I1 + h) - g.energy(I1 - h)) / (2 * h)
    d2W = (g.denergy(I1 + h) - g.denergy(I1 - h)) / (2 * h)
    assert np.max(abs(dW - g.denergy(I1))) < 1e-7
    assert np.max(abs(d2W - g.d2energy(I1))) < 1e-7
    assert abs(float(g.denergy(3.0)) - 0.5) < 1e-15  # mu = 1
    big, E = Gent(1e6), I1 - 3
    assert np.max(abs(big.energy(I1) - NeoHookean().energy(I1) - E**2 / 4e6)) < 1e-10


@pytest.mark.parametrize("mat, eps", CASES)
def test_homogeneous_state_is_traction_free(mat, eps):
    # S(A, p0) . e2 = 0 on the faces X2 = const: p0 = 2W'/lam**2 (round-off).
    lam = 1 - eps
    S = nominal_stress(mat, np.diag([lam, 1 / lam]), homogeneous_pressure(mat, eps))
    assert abs(S[0, 1]) + abs(S[1, 0]) + abs(S[1, 1]) < 1e-12 * abs(S[0, 0])


@pytest.mark.parametrize("mat, eps", CASES)
def test_moduli_are_derivative_of_nominal_stress(mat, eps):
    # dS = C:G - q cof A against central differences of the nonlinear S(F, p), h = 1e-5:
    # truncation O(h**2 S''') ~ 1e-9 even for Gent(1) near lock-up, round-off ~ 1e-11.
    rng = np.random.default_rng(3)
    G, q = rng.normal(size=(2, 2, 5)), rng.normal(size=5)
    lam, p0, h = 1 - eps, homogeneous_pressure(mat, eps), 1e-5
    A = np.diag([lam, 1 / lam])[:, :, None]
    fd = (nominal_stress(mat, A + h * G, p0 + h * q)
          - nominal_stress(mat, A - h * G, p0 - h * q)) / (2 * h)
    C = incremental_moduli(mat, eps)
    dS = np.einsum("iakb,kbn->ian", C, G) - q * np.diag([1 / lam, lam])[:, :, None]
    assert np.max(abs(fd - dS)) < 1e-7 * np.max(abs(dS))
    assert np.max(abs(C - C.transpose(2, 3, 0, 1))) < 1e-14 * np.max(abs(C))  # major symmetry


@pytest.mark.parametrize("eps", [0.2, 0.354, 0.45])
def test_neo_hookean_moduli_unchanged(eps):
    # The new moduli reduce to the package's neo-Hookean ones (same closed form: round-off).
    for mat in (NeoHookean(), Gent(math.inf)):
        assert np.max(abs(incremental_moduli(mat, eps) - neo_hookean_moduli(eps))) < 1e-14


@pytest.mark.parametrize("mat, eps", [(Gent(10.0), 0.5), (NeoHookean(), 0.3)])
def test_moduli_match_sympy_derivation(mat, eps):
    # sympy differentiates W(I1) itself (no hand algebra): agreement to round-off.
    C, ref = incremental_moduli(mat, eps), derive_incremental_moduli(mat, eps)
    assert np.max(abs(C - ref)) < 1e-13 * np.max(abs(ref))


@pytest.mark.parametrize("Jm", [math.inf, 100.0, 10.0, 2.0])
@pytest.mark.parametrize("eps", [0.1, 0.3, 0.37])
def test_secular_equation_reduces_to_closed_form(Jm, eps):
    # Dowaikh-Ogden's g / 2W' from the pushed-forward moduli equals (cubic + Gent term) / z
    # (Biot's cubic for Jm = inf): two algebraic routes, round-off.
    z = (1 - eps) ** 2
    ref = gent_secular_function(Jm, eps) / z
    assert abs(secular_function(Gent(Jm), eps) - ref) < 1e-12 * (1 + abs(ref))


@pytest.mark.parametrize("mat", [NeoHookean(), Gent(1e8)])
def test_biot_threshold_reproduced(mat):
    # Neo-Hookean limit: both routes give outer.biot.eps_biot() to 1e-8 (Gent(1e8) is off by
    # its O(0.4/Jm) = 4e-9 stiffening shift, below the tolerance).
    for method in ("secular", "determinant"):
        assert abs(surface_instability(mat, method).eps_B - eps_biot()) < 1e-8


def test_large_Jm_shift_is_first_order_perturbation():
    # eps_B(Jm) - eps_B = (z_B**2 - 1)**2 / (Jm c'(z_B) sqrt(z_B)) + O(Jm**-2): relative 1e-3
    # at Jm = 1e4 (measured: the second-order term is ~3e-4 relative).
    z = biot_stretch_ratio()
    slope = (z**2 - 1) ** 2 / ((3 * z**2 + 2 * z + 3) * math.sqrt(z))
    shift = surface_instability(Gent(1e4)).eps_B - eps_biot()
    assert abs(shift * 1e4 / slope - 1) < 1e-3


@pytest.mark.parametrize("Jm", [100.0, 10.0])
def test_two_routes_agree(Jm):
    # Secular equation vs the numerical mode determinant: onset and restabilisation to 1e-8
    # (measured 1e-15); the determinant vanishes where the secular equation does.
    a = surface_instability(Gent(Jm), "secular")
    b = surface_instability(Gent(Jm), "determinant")
    assert abs(a.eps_B - b.eps_B) < 1e-8 and abs(a.eps_R - b.eps_R) < 1e-8
    assert abs(mode_determinant(Gent(Jm), a.eps_B)) < 1e-10
    det = lambda e: mode_determinant(Gent(Jm), e)  # noqa: E731
    assert det(a.eps_B - 1e-3) * det(a.eps_B + 1e-3) < 0


@pytest.mark.parametrize("Jm", [100.0, 30.0, 10.0])
def test_gent_surface_restabilises_before_lockup(Jm):
    # Unstable on (eps_B, eps_R), stable again on (eps_R, eps_lock): signs of g on both sides.
    r = surface_instability(Gent(Jm))
    assert eps_biot() < r.eps_B < r.eps_R < r.eps_lock  # stiffening delays the onset
    g = lambda e: secular_function(Gent(Jm), e)  # noqa: E731
    assert g(0.5 * (r.eps_B + r.eps_R)) < 0 < g(0.5 * (r.eps_R + r.eps_lock))


@pytest.mark.parametrize("Jm", [5.0, 3.0, 2.0, 1.0])
def test_no_instability_below_critical_stiffening(Jm):
    # Jm < Jm* = 8.1694: the surface stays stable up to lock-up (reported as None, with a reason).
    for method in ("secular", "determinant"):
        r = surface_instability(Gent(Jm), method)
        assert r.eps_B is None and r.eps_R is None and "lock-up" in r.reason


def test_critical_stiffening():
    # min J(z) = Jm* = 8.16937; just above it a narrow unstable window around eps* opens, just
    # below none (both routes; the window half-width ~ sqrt(dJm) makes 1e-4 resolvable).
    Jm_star, eps_star = gent_critical_stiffening()
    assert abs(Jm_star - 8.169365) < 1e-5 and abs(eps_star - 0.580046) < 1e-5
    above = surface_instability(Gent(Jm_star * (1 + 1e-4)))
    assert above.eps_B < eps_star < above.eps_R and above.eps_R - above.eps_B < 0.01
    assert surface_instability(Gent(Jm_star * (1 - 1e-4))).eps_B is None

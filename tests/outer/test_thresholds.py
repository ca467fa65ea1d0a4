"""Linear thresholds (:mod:`outer.thresholds`): Biot's half-space instability, slab buckling
(flexural and extensional families), the Euler limit, and the refusal of unstable cases."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from outer.biot import biot_stretch_ratio, eps_biot
from outer.errors import ParameterError
from outer.modes import Slab, bc_matrix
from outer.thresholds import (
    buckling_strain,
    check_flat_stable,
    family_determinants,
    mode_determinant,
    mode_thresholds,
)

EPS_B = eps_biot()


def test_eps_biot_is_the_root_of_the_cubic():
    z = biot_stretch_ratio()
    assert abs(z**3 + z**2 + 3 * z - 1) < 1e-15  # polished root of Biot's cubic
    assert abs(EPS_B - (1 - math.sqrt(z))) < 1e-15
    assert abs(EPS_B - 0.4563109873) < 1e-10  # 45.6%: the paper's 45.3% / 43.5% are misprints


def test_halfspace_determinant_root_is_biot():
    # The half-space: top-face traction rows against the two decaying functions (2x2); the
    # spectral determinant and the closed-form cubic are independent routes to eps_B.
    def det(e):
        return np.linalg.det(bc_matrix(np.array([1.7]), 1 - e, Slab("free"))[0][:2, :2])

    root = brentq(det, 0.3, 0.55, xtol=1e-15, rtol=1e-15)
    assert abs(root - EPS_B) < 1e-12, root - EPS_B


def test_sliding_slab_tends_to_biot_at_large_k():
    # A mode of wavelength << thickness does not see the bottom: the threshold tends to Biot's
    # (from above, correction ~ exp(-2 k)); eps_max above Biot so the root can be found.
    t3, t40 = mode_thresholds(3.0, Slab("sliding"), 0.5), mode_thresholds(40.0, Slab("sliding"), 0.5)
    assert len(t40) == 1 and abs(t40[0].eps - EPS_B) < 1e-8, t40
    assert t3[0].eps - EPS_B > 1e-4  # at k = 3 the bottom still stiffens the slab


def test_free_slab_L24_flexural_buckling():
    t = buckling_strain(Slab("free"), 2.4)
    # 0.386452520... (k = 2 pi / 2.4); the paper rounds to 38.7%: within 0.001 of its
    # rounded value is all that comparison can assert
    assert abs(t.eps - 0.387) < 1e-3, t
    assert t.family == "flexural" and abs(t.k - 2 * np.pi / 2.4) < 1e-14
    # the root is a genuine zero: the scaled determinant changes sign across it
    d = family_determinants(t.k, [t.eps - 1e-9, t.eps + 1e-9], Slab("free"))["flexural"]
    assert d[0] * d[1] < 0


def test_euler_limit_of_free_slab():
    # Long free plate: sigma_cr = E' k**2 H**2 / 12 with E' = 4 (plane strain, incompressible)
    # and sigma = 4 eps: eps ~ k**2/12 = pi**2/(3 L**2); the relative correction is O(1/L**2).
    Ls = [20.0, 40.0, 80.0]
    c = []
    for L in Ls:
        t = buckling_strain(Slab("free"), L)
        assert t.family == "flexural" and abs(t.k - 2 * np.pi / L) < 1e-14
        c.append((t.eps / (np.pi**2 / (3 * L**2)) - 1) * L**2)
    assert all(0.2 < ci < 0.5 for ci in c), c  # bounded coefficient of 1/L**2
    assert abs(c[2] - c[1]) < 0.5 * abs(c[1] - c[0]), c  # and it converges


@pytest.mark.parametrize("support", ["sliding", "bonded"])
def test_supported_slabs_have_no_threshold_below_biot(support):
    # A supported slab cannot buckle: every mode's threshold lies above eps_B (paper).
    for L in np.geomspace(0.3, 50.0, 9):
        assert buckling_strain(Slab(support), L) is None, L
    for k in np.geomspace(0.05, 60.0, 25):
        assert mode_thresholds(k, Slab(support)) == [], k


def test_extensional_family_is_the_sliding_slab_of_half_thickness():
    # The mid-plane of a free slab in an extensional mode is a sliding support (u2 = 0, no
    # shear): the free slab's extensional thresholds at 2k equal the sliding slab's at k.
    for k in [1.0, 1.3, 2.0, 3.0]:
        ext = [t for t in mode_thresholds(2 * k, Slab("free"), 0.6) if t.family == "extensional"]
        sl = mode_thresholds(k, Slab("sliding"), 0.6)
        assert len(ext) == 1 and len(sl) == 1, (ext, sl)
        assert abs(ext[0].eps - sl[0].eps) < 1e-11, (k, ext, sl)


def test_free_slab_families_both_tend_to_biot_and_are_resolved():
    # Both families tend to Biot's at large k, exp(-k) apart; each family's own determinant
    # resolves them (the full determinant has two roots in one grid cell there).
    ts = mode_thresholds(11.0, Slab("free"), 0.6)
    fam = {t.family: t.eps for t in ts}
    assert set(fam) == {"flexural", "extensional"}, ts
    assert fam["flexural"] < EPS_B < fam["extensional"]
    assert 1e-6 < fam["extensional"] - fam["flexural"] < 1e-3
    # flexural root just below Biot is found with the default bound too
    below = mode_thresholds(11.0, Slab("free"))
    assert len(below) == 1 and abs(below[0].eps - fam["flexural"]) < 1e-12


@pytest.mark.parametrize("support", ["free", "sliding", "bonded"])
def test_family_factorisation(support):
    # det M = -det(A + B) det(A - B) for a mid-plane symmetric slab (see family_determinants)
    eps = np.array([0.05, 0.2, 0.35, 0.5])
    for k in [0.4, 2.6, 9.0]:
        fam = family_determinants(k, eps, Slab(support, support))
        full = mode_determinant(k, eps, Slab(support, support))
        prod = -fam["flexural"] * fam["extensional"]
        assert np.max(np.abs(full - prod) / np.abs(full)) < 1e-10, (k, full, prod)


def test_mode_determinant_vectorised_equals_pointwise():
    eps = np.linspace(0.01, 0.45, 7)
    slab = Slab("free")
    vec = mode_determinant(2.0, eps, slab)
    one = np.array([mode_determinant(2.0, e, slab)[0] for e in eps])
    assert np.max(np.abs(vec - one)) < 1e-13 * np.max(np.abs(one))


def test_check_flat_stable():
    slab = Slab("free")
    eps_b = buckling_strain(slab, 2.4).eps
    check_flat_stable(slab, eps_b - 0.01, 2.4)  # stable: returns quietly
    with pytest.raises(ParameterError, match="unstable"):
        check_flat_stable(slab, eps_b + 0.01, 2.4)
    with pytest.raises(ParameterError, match="free-free|unsupported"):
        check_flat_stable(slab, 0.1, None)
    check_flat_stable(Slab("sliding"), 0.354, None)  # a supported slab is never refused
    check_flat_stable(Slab("sliding"), 0.354, 2.4)


@pytest.mark.parametrize("L", [0.0, -1.0, float("nan"), "two"])
def test_invalid_period(L):
    with pytest.raises(ParameterError, match="L"):
        buckling_strain(Slab("free"), L)


def test_invalid_support_and_wavenumber():
    with pytest.raises(ParameterError, match="support"):
        Slab("clamped")
    with pytest.raises(ParameterError):
        mode_thresholds(-1.0, Slab("free"))
    with pytest.raises(ParameterError):
        mode_thresholds(float("nan"), Slab("free"))


def test_fast_stability_check_agrees_with_root_search():
    # check_flat_stable uses determinant sign changes; buckling_strain finds the roots. For a
    # free slab at eps = 0.354 they must agree on every period of a grid spanning the
    # stability limit (~2.72), and supported slabs are stable at all these periods.
    from outer.errors import ParameterError
    from outer.thresholds import buckling_strain, check_flat_stable

    for L in np.linspace(0.5, 6.0, 23):
        t = buckling_strain(Slab("free"), L, n_max=max(8, int(np.ceil(L))), eps_max=0.354)
        try:
            check_flat_stable(Slab("free"), 0.354, L)
            stable = True
        except ParameterError:
            stable = False
        assert stable == (t is None), L
        check_flat_stable(Slab("sliding"), 0.354, L)
        check_flat_stable(Slab("bonded"), 0.354, L)

"""Finite-element cross-check of the spectral layer solver (outer.linear_fe, outer.cell_stability).

The regular surface strain at a unit surface dipole on a periodic slab is computed twice: by the
exact spectral solver (outer.layer) and by mixed Q2/P1disc finite elements with the singular
half-space field subtracted. The stability counts of the discrete tangent complement
tests/inner/test_fe_stability.py, which covers the graded quarter-disc mesh of the inner solver
(nonlinear tangent at the homogeneous state, up to 0.38); here it is the cell mesh of the
linear solver, up to 0.40, plus a genuine instability and the Taylor-Hood contrast.
"""

import numpy as np
import pytest

from outer.cell_mesh import CellSpec
from outer.cell_stability import q2p1disc_unstable_modes, taylor_hood_unstable_modes
from outer.halfspace import homogeneous_solution
from outer.layer import Source, regular_surface_strain, source_field
from outer.linear_fe import Cutoff, betti_constant, extract_surface_strain, solve_regular
from outer.modes import Slab
from outer.thresholds import buckling_strain

EPS_C = 0.354  # literature value of eps_c, used as a test strain


def _rel(a, b):
    return abs(a - b) / abs(b)


def _polar_quadrature(r0, r1, n=40):
    """Gauss-Legendre tensor quadrature of the quarter annulus r0 < r < r1, -pi/2 < theta < 0."""
    t, w = np.polynomial.legendre.leggauss(n)
    r = r0 + 0.5 * (r1 - r0) * (1 + t)
    th = -0.25 * np.pi * (1 - t)
    R, TH = np.meshgrid(r, th, indexing="ij")
    W = np.outer(0.5 * (r1 - r0) * w, 0.25 * np.pi * w) * R
    return np.stack([R * np.cos(TH), R * np.sin(TH)]).reshape(2, -1), W.ravel()


@pytest.mark.parametrize("bottom, L", [("sliding", 2.0), ("free", 2.4)])
def test_betti_extraction_is_exact_on_spectral_field(bottom, L):
    # reason: the extraction identity (module notes of outer.linear_fe) must reproduce the
    # spectral regular strain from the spectral regular *field* in an annulus, independently of
    # any FE; agreement to 1e-9 checks the derivation and the spectral field/regular-part
    # consistency at once (two eta choices: the identity is eta-independent)
    slab = Slab(bottom=bottom)
    ref = regular_surface_strain(slab, EPS_C, L)
    for eta in (Cutoff(0.05, 0.3), Cutoff(0.1, 0.5)):
        X, w = _polar_quadrature(eta.r0, eta.r1)
        f = source_field(X, Source(), slab, EPS_C, L, singular=False)
        value = extract_surface_strain(X, w, f.u, f.grad, f["q"], EPS_C, eta)
        assert _rel(value, ref) < 1e-9, (eta, value, ref)


def test_betti_constant_matches_domain_integral():
    # reason: K(eps) is the flux of the degree-1 field; its angular closed form must equal the
    # domain integral with any cutoff (here a 40x40 polar Gauss rule: ~2e-11 for this bump)
    eps, eta = 0.3, Cutoff(0.2, 0.7)
    X, w = _polar_quadrature(eta.r0, eta.r1)
    v = homogeneous_solution(1, X, eps)
    lam2 = (1 - eps) ** 2
    assert abs(extract_surface_strain(X, w, v.u, v.grad, v.q, eps, eta) - lam2) < 1e-9
    assert betti_constant(eps) < 0  # sign fixed by the dipole orientation (pulls apart)


@pytest.mark.parametrize("bottom, L, n", [("sliding", 2.0, 64), ("free", 2.4, 64)])
def test_fe_matches_spectral(bottom, L, n):
    # reason: two independent methods for the same linear problem must agree to better than
    # 1e-3 relative (measured: 1.3e-5 sliding, 5.6e-6 free at n = 64); free L = 2.4 at
    # eps = 0.354 is close to its flexural buckling (0.3865), a demanding case
    res = solve_regular(CellSpec(L, bottom, n), EPS_C)
    ref = regular_surface_strain(Slab(bottom=bottom), EPS_C, L)
    assert _rel(res.u11, ref) < 1e-3, (res.u11, ref)
    assert _rel(res.u11_point, ref) < 1e-2  # the raw corner value is only O(h^2)
    lam = 1 - EPS_C  # discrete constraint at the origin: u11/lam + lam u22 ~ 0
    assert abs(res.u11_point / lam + lam * res.u22_point) < 1e-2 * abs(ref)


def test_observed_convergence_rates():
    # reason: extraction error ~ (primal energy error) x (dual energy error) = O(h^4) for the
    # smooth regular field; the point value is O(h^2). Measured slopes 4.9 and 3.4 over
    # n = 24..64 (h = 0.17..0.06); asserted with margin, and errors must decrease overall
    slab = Slab(bottom="sliding")
    ref = regular_surface_strain(slab, EPS_C, 2.0)
    hs, err, err_pt = [], [], []
    for n in (24, 32, 48, 64):
        res = solve_regular(CellSpec(2.0, "sliding", n), EPS_C)
        hs.append(res.h)
        err.append(_rel(res.u11, ref))
        err_pt.append(_rel(res.u11_point, ref))
    rate = np.polyfit(np.log(hs), np.log(err), 1)[0]
    rate_pt = np.polyfit(np.log(hs), np.log(err_pt), 1)[0]
    assert rate > 3.5, (rate, err)
    assert rate_pt > 1.8, (rate_pt, err_pt)
    assert err[-1] < err[0] / 50


def test_independent_of_cutoffs_and_load_form():
    # reason: the regular part cannot depend on the subtraction: two (chi, eta) choices and the
    # volume/divergence forms of the load agree to the FE error (~1e-5 at n = 64)
    spec = CellSpec(2.0, "bonded", 64)
    a = solve_regular(spec, EPS_C)
    b = solve_regular(spec, EPS_C, Cutoff(0.45, 0.95), Cutoff(0.15, 0.45))
    c = solve_regular(spec, EPS_C, load_form="divergence")
    ref = regular_surface_strain(Slab(bottom="bonded"), EPS_C, 2.0)
    assert _rel(a.u11, b.u11) < 5e-4 and _rel(b.u11, ref) < 1e-3
    assert _rel(a.u11, c.u11) < 1e-7  # integration by parts: quadrature only (measured 2e-9)


def test_error_estimate_bounds_error():
    # reason: the reported estimate |u(h) - u(2h)| must bound the actual error (rate >> 1)
    res = solve_regular(CellSpec(2.0, "sliding", 48), EPS_C, estimate_error=True)
    ref = regular_surface_strain(Slab(bottom="sliding"), EPS_C, 2.0)
    assert abs(res.u11 - ref) < res.error_estimate < 0.05 * abs(ref)


def test_q2p1disc_cell_tangent_stable_along_homogeneous_path():
    # reason: the sliding slab has no instability below Biot (0.456), so the discrete tangent of
    # the flat state must have none, through eps_c ~ 0.354 and beyond (0.40) on the cell mesh
    # used by the solver (aspect 4); both mesh levels (mesh-scale modes would grow with n)
    for n in (24, 48):
        counts = q2p1disc_unstable_modes(CellSpec(2.0, "sliding", n), [0.1, 0.2, 0.3, 0.36, 0.40])
        assert counts == [0, 0, 0, 0, 0], (n, counts)


def test_q2p1disc_detects_genuine_flexural_buckling():
    # reason: the count must see a real instability: the free slab of period 2.4 buckles
    # flexurally at 0.3865 (spectral threshold), so exactly one unstable mode at 0.40
    t = buckling_strain(Slab(bottom="free"), 2.4)
    assert 0.36 < t.eps < 0.40
    assert q2p1disc_unstable_modes(CellSpec(2.4, "free", 48), [0.36, 0.40]) == [0, 1]


def test_square_elements_and_taylor_hood_have_spurious_modes():
    # reason: documented contrast. Square Q2/P1disc elements (aspect 1) and Taylor-Hood P2/P1
    # triangles have mesh-scale spurious surface modes by eps = 0.25 (count grows with n),
    # well below eps_c, while none exist at 0.1
    sq = [q2p1disc_unstable_modes(CellSpec(2.0, "sliding", n, aspect=1.0), [0.1, 0.25])
          for n in (8, 16)]
    assert sq[0][0] == sq[1][0] == 0 and 0 < sq[0][1] < sq[1][1], sq
    th = [taylor_hood_unstable_modes(2.0, n, [0.1, 0.25]) for n in (8, 16)]
    assert th[0][0] == th[1][0] == 0 and 0 < th[0][1] < th[1][1], th

"""The outer cubic energy's finite part (outer.cubic)."""

import numpy as np
import pytest

from inner.sulcus.far_field_response import degree3_angular_integral
from outer.cubic import (finite_part_energy, pattern_cubic_energy, singular_pieces, taylor_coefficients,
                         trilinear)
from outer.halfspace import homogeneous_solution
from outer.layer import moment_per_amplitude, source_field
from outer.pattern import Pattern
from sulcasym.constants import InnerConstants
from sulcasym.theory.next_order import next_order

EPS = 0.35252
C = InnerConstants(eps_c=EPS, a=-1.058, b=-0.382)


def _field(n, X, s=1.0):
    f = homogeneous_solution(n, X, EPS)
    return s * f.grad, s * f.q


def _half_circle(n=2001):
    th = np.linspace(-np.pi, 0.0, n)
    return th, np.stack([np.cos(th), np.sin(th)])


def test_trilinear_on_the_diagonal_is_the_cubic():
    # T(u, u, u) must be -q det grad u (the Lagrangian's cubic term), to round-off
    X = np.array([[0.3, -0.2, 0.7], [-0.4, -0.9, -0.1]])
    u = tuple(a + b for a, b in zip(_field(-1, X), _field(3, X, 0.7)))
    G, q = u
    assert np.allclose(trilinear(u, u, u), -q * (G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0]), rtol=1e-13, atol=0)


def test_two_singular_angular_integrals_vanish_and_the_log_is_the_degree3_one():
    # T(F, F, F) and T(F, T1, T1) integrate to zero over the angle (boundary terms, module notes);
    # the only logarithm is 3 T(F, F, F_3), whose angular integral is -I of the derivation
    th, X = _half_circle()
    c = np.zeros(4)
    c[1] = 1.0
    p1 = singular_pieces(X, c, EPS)
    fff = np.trapezoid(p1[-6], th)
    ft1t1 = np.trapezoid(p1[-2], th)  # with c3 = 0 the p = -2 piece is 3 T(F, T1, T1) alone
    scale = np.trapezoid(np.abs(p1[-4]), th)  # size of a non-vanishing piece, for the tolerance
    assert abs(fff) < 1e-12 * scale and abs(ft1t1) < 1e-12 * scale
    c = np.array([0.0, 0.0, 0.0, 1.0])
    log = np.trapezoid(singular_pieces(X, c, EPS)[-2], th)
    assert log == pytest.approx(-degree3_angular_integral(EPS), rel=1e-10)


def _analytic_rectangle(n, s, width=0.6, depth=0.8, rho0=0.2):
    """FP energy of U = F + s F_n on [-width, width] x [-depth, 0] by the library's quadrature."""
    def total(X):
        return tuple(a + b for a, b in zip(_field(-1, X), _field(n, X, s)))

    c = np.zeros(8)
    c[n] = s
    return finite_part_energy(total, c, EPS, width, depth, rho0)


def _ray_rule(width, depth, g, n=4000):
    """int g(theta) f(r_max(theta)) dtheta over the rectangle's rays, by a fine midpoint rule."""
    corner = -np.arctan2(depth, width)
    out = 0.0
    for a, b in ((-0.5 * np.pi, corner), (corner, 0.0)):
        th = a + (np.arange(n) + 0.5) * (b - a) / n
        rmax = np.where(th > corner, width / np.cos(th), depth / np.abs(np.sin(th)))
        out += np.sum(g(th, rmax)) * (b - a) / n
    return 2.0 * out


def _ray_fp(width, depth, p, piece):
    """The ray-by-ray finite part of a piece homogeneous of degree p: FP int_0^rmax r**(p+1) dr
    is rmax**(p+2)/(p+2), and ln(rmax) for p = -2."""
    def g(th, rmax):
        val = piece(np.stack([np.cos(th), np.sin(th)]))
        return val * (np.log(rmax) if p == -2 else rmax ** (p + 2) / (p + 2))
    return _ray_rule(width, depth, g)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_finite_part_against_a_ray_by_ray_integral(n):
    # an independent route: for homogeneous pieces the radial FP integral is closed-form on each
    # ray. U = F + s F_n: the part of J linear in s is FP int 3 T(F, F, F_n), homogeneous of
    # degree p = n - 5 (n = 1, 2: power finite parts; 3: the logarithm; 4: integrable, the
    # "degrees >= 4" remainder inside rho0); s = 0 gives T(F, F, F) (p = -6)
    width, depth = 0.6, 0.8
    F = lambda X: _field(-1, X)  # noqa: E731
    Tn = lambda X: _field(n, X)  # noqa: E731
    j0 = _ray_fp(width, depth, -6, lambda X: trilinear(F(X), F(X), F(X)))
    j1 = _ray_fp(width, depth, n - 5, lambda X: 3 * trilinear(F(X), F(X), Tn(X)))
    s = 1e-3
    jp, jm = _analytic_rectangle(n, s, width, depth), _analytic_rectangle(n, -s, width, depth)
    # J(s) = j0 + s j1 + s^2 j2 + s^3 j3; the odd part over s is j1 to O(s^2) (j3 is bounded)
    assert 0.5 * (jp + jm) == pytest.approx(j0, rel=1e-5, abs=1e-6 * abs(j1))
    assert (jp - jm) / (2 * s) == pytest.approx(j1, rel=1e-5)


def test_taylor_coefficients_are_the_spectral_ones():
    # c0 is the surface shift R, c1 lam^2 the regular strain sum, c3 = S_3/a (next_order)
    p = Pattern("sliding", 2.0)
    t = next_order(2.0, "sliding", "one", C)
    srcs = p.sources()
    c = taylor_coefficients(lambda X: sum(source_field(X, s, p.slab, EPS, 2.0, singular=False).u for s in srcs),
                            EPS, 0.25)
    M = 1.0 / (C.a * t.alpha)
    assert c[0] == pytest.approx(t.surface_shift, rel=1e-7)
    assert c[1] * (1.0 - EPS) ** 2 == pytest.approx(M, rel=1e-7)
    assert c[3] == pytest.approx(t.degree3_amplitude / C.a, rel=1e-5)


@pytest.mark.parametrize("pattern", [Pattern("sliding", 2.0), Pattern("free", 1.0, "both")])
def test_pattern_energy_does_not_depend_on_the_split(pattern):
    # the disc of the Taylor series and the spectral outside must join without a seam
    a = pattern_cubic_energy(pattern, EPS, n_theta=16, n_r=12, rho0_fraction=0.15)
    b = pattern_cubic_energy(pattern, EPS, n_theta=16, n_r=12, rho0_fraction=0.3)
    assert a == pytest.approx(b, rel=1e-6)


def test_next_order_carries_the_cubic_coefficient():
    # C_J = -(a^2/m) J, and the quartic term adds (S_3/2)(kappa3 + c1 ln(1/h)) to it
    t = next_order(2.0, "sliding", "one", C, cubic=True)
    J = pattern_cubic_energy(Pattern("sliding", 2.0), EPS)
    assert t.cubic_energy_coefficient == pytest.approx(-(C.a**2 / moment_per_amplitude(EPS)) * J, rel=1e-12)
    h = 0.03
    want = (0.5 * t.degree3_amplitude * (1.7 - 1.9 * np.log(1 / h)) + t.cubic_energy_coefficient) * h**4
    assert float(t.quartic_term(h, 1.7, -1.9)) == pytest.approx(want, rel=1e-12)
    assert np.isnan(next_order(2.0, "sliding", "one", C).cubic_energy_coefficient)


@pytest.mark.parametrize("key", [("bonded", 4.0, "one"), ("free", 1.0, "both")])
def test_degree4_amplitude_is_the_face_polynomials(key):
    # reason: S_4 = a c_4 comes from the half-circle fit of the regular field (all components,
    # 15 degrees). An independent reading: on the face X2 = 0 a degree-n solution has u2 ~ X1^n
    # (homogeneous, even), so the X1^4 coefficient of the regular u2 along the face, fitted
    # by an even polynomial of degree 12 on |X1| <= 0.12, is c_4 u2(F_4)(1, 0). The two must
    # agree to 1e-4 relative (measured: 3e-9 and 1.5e-7), and next_order must carry a c_4.
    p = Pattern(*key)
    srcs = p.sources()
    x = np.linspace(-0.12, 0.12, 121)
    X = np.stack([x, np.zeros_like(x)])
    u2 = sum(source_field(X, s, p.slab, EPS, p.L, singular=(i != 0)).u for i, s in enumerate(srcs))[1]
    co = np.polynomial.polynomial.polyfit(x, u2, 12)
    c4_face = co[4] / float(homogeneous_solution(4, np.array([1.0, 0.0]), EPS).u[1])
    t = next_order(p.L, p.support, p.faces, C, cubic=True)
    assert t.degree4_amplitude == pytest.approx(C.a * c4_face, rel=1e-4)
    assert float(t.quintic_term(0.02, 3.0)) == pytest.approx(3.0 * t.degree4_amplitude * 0.02**5, rel=1e-12)
    # with the log (l4 > 0 lowers the constant as h falls): (lambda4 - l4 ln(1/h)) S_4 h^5
    want = (3.0 - 1.3 * np.log(50.0)) * t.degree4_amplitude * 0.02**5
    assert float(t.quintic_term(0.02, 3.0, 1.3)) == pytest.approx(want, rel=1e-12)
    assert np.isnan(next_order(p.L, p.support, p.faces, C).degree4_amplitude)


@pytest.mark.parametrize("call", [
    lambda t: t.quintic_term(0.0, 8.5, 1.3), lambda t: t.quintic_term([0.01, -0.02], 8.5),
    lambda t: t.quintic_term(0.02, "8.5"), lambda t: t.quintic_term(0.02, 8.5, float("nan")),
    lambda t: t.quartic_term("x", 2.3, -1.9), lambda t: t.quartic_term(0.02, True, -1.9)])
def test_higher_order_terms_refuse_bad_input(call):
    # reason: the h^4 and h^5 terms take logarithms of h; a zero, negative or non-numeric depth
    # or a non-finite constant must be refused in one sentence naming the parameter (the
    # package's rule), never a NaN with a RuntimeWarning or a numpy TypeError
    from outer.errors import ParameterError

    t = next_order(1.0, "free", "both", C, cubic=True)
    with pytest.raises(ParameterError, match=r"^(h|lambda4|log_coefficient|kappa3) must be"):
        call(t)

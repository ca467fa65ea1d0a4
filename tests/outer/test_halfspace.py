"""Homogeneous half-space solutions: field equations, traction-free face, symmetry, uniqueness,
closed forms, the isotropic (Flamant) limit and the dipole-moment relation (Betti)."""

import numpy as np
import pytest
import sympy as sp

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.halfspace import (
    derive_stream_function_operator,
    dipole_field,
    dipole_moment_per_amplitude,
    homogeneous_basis,
    homogeneous_solution,
    quadrupole_field,
    quadrupole_moment_per_amplitude,
    regular_basis,
    regular_solutions,
    surface_compliance,
    traction_free_dimension,
)
from outer.incremental import constraint, face_traction, incremental_stress

EPS = [0.2, 0.354, 0.45]
DEGREES = [-3, -2, -1, 0, 1, 2, 3, 4, 5]


def _interior_points():
    """Points on two arcs inside the material, away from the origin and the surface."""
    th = np.linspace(-0.97 * np.pi, -0.03 * np.pi, 11)
    return np.concatenate([r * np.stack([np.cos(th), np.sin(th)]) for r in (0.7, 1.6)], axis=1)


def _fd_divergence(make, X, eps, h):
    """Central-difference ``div dS`` of the field ``make(points)`` at ``X`` (step ``h``)."""
    div = 0.0
    for j in range(2):
        e = np.zeros((2, 1))
        e[j] = h
        plus, minus = make(X + e), make(X - e)
        dS_plus = incremental_stress(plus.grad, plus.q, eps)
        dS_minus = incremental_stress(minus.grad, minus.q, eps)
        div = div + (dS_plus - dS_minus)[:, j] / (2 * h)
    return div


def _field_scale(f, X):
    """Typical field size at points with r ~ 1 (|u| ~ |grad| ~ |q|; degree 0 has grad = 0)."""
    return np.max(np.abs(f.u)) + np.max(np.abs(f.grad)) + np.max(np.abs(f.q))


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("degree", DEGREES)
def test_equilibrium_by_finite_differences(degree, eps):
    # div dS by central differences of the exact dS (from grad, q) at h = 2e-5: truncation
    # ~ h^2 |d^3 dS| / 6, about 1e-7 relative for degree -3 at r = 0.7 (each derivative brings
    # a factor ~ |m| / r), round-off ~ 1e-16/h = 1e-11: tolerance 1e-6 relative to |grad|.
    X = _interior_points()
    div = _fd_divergence(lambda Y: homogeneous_solution(degree, Y, eps), X, eps, 2e-5)
    f = homogeneous_solution(degree, X, eps)
    assert np.max(abs(div)) < 1e-6 * _field_scale(f, X)


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("degree", DEGREES)
def test_incompressible_and_grad_consistent(degree, eps):
    # Constraint holds by construction of the stream function: round-off (1e-13 relative).
    # grad vs central differences of u at h = 1e-5: truncation ~ 1e-10, tolerance 1e-7.
    X = _interior_points()
    f = homogeneous_solution(degree, X, eps)
    scale = _field_scale(f, X)
    assert np.max(abs(constraint(f.grad, eps))) < 1e-13 * scale
    h = 1e-5
    for j in range(2):
        e = np.zeros((2, 1))
        e[j] = h
        plus, minus = (homogeneous_solution(degree, X + s * e, eps).u for s in (1, -1))
        fd = (plus - minus) / (2 * h)
        assert np.max(abs(fd - f.grad[:, j])) < 1e-7 * scale


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("degree", DEGREES)
def test_traction_free_surface(degree, eps):
    # dS . e2 on X2 = 0, X1 != 0: exact cancellation of O(1) terms, so round-off (1e-12).
    X = np.array([[-2.5, -1.0, -0.3, 0.3, 1.0, 2.5], np.zeros(6)])
    f = homogeneous_solution(degree, X, eps)
    t = face_traction(f.grad, f.q, eps, [0.0, 1.0])
    assert np.max(abs(t)) < 1e-12 * max(1.0, _field_scale(f, X))
    if degree not in (0,):  # the stress itself is not zero there (the test can fail)
        assert np.max(abs(incremental_stress(f.grad, f.q, eps))) > 1e-3


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("degree", DEGREES)
def test_mirror_symmetry_homogeneity_normalisation(degree, eps):
    # u1 odd, u2 and q even in X1; u(sX) = s^m u(X); u(0, -1) = e2: all exact up to round-off.
    X = _interior_points()
    Xm = X * np.array([[-1.0], [1.0]])
    f, g = homogeneous_solution(degree, X, eps), homogeneous_solution(degree, Xm, eps)
    scale = np.max(abs(f.u)) + np.max(abs(f.q))
    assert np.max(abs(f.u[0] + g.u[0])) < 1e-13 * scale
    assert np.max(abs(f.u[1] - g.u[1])) < 1e-13 * scale
    assert np.max(abs(f.q - g.q)) < 1e-13 * scale
    s = 2.7
    fs = homogeneous_solution(degree, s * X, eps)
    assert np.max(abs(fs.u - s**degree * f.u)) < 1e-13 * s ** max(degree, 0) * scale
    u0 = homogeneous_solution(degree, np.array([0.0, -1.0]), eps).u
    assert np.max(abs(u0 - [0.0, 1.0])) < 1e-13


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("degree", DEGREES)
def test_unique_symmetric_solution_per_degree(degree, eps):
    # Module notes: 4 homogeneous solutions per degree (2 symmetric); the two half-lines give
    # 2 independent traction conditions, one of which vanishes by parity for symmetric fields.
    # Hence 1 symmetric and 2 overall; an SVD of the sampled traction matrix counts this.
    assert traction_free_dimension(degree, eps, symmetric=True) == 1
    assert traction_free_dimension(degree, eps, symmetric=False) == 2


@pytest.mark.parametrize("eps", [0.354])
@pytest.mark.parametrize("degree", [-1, 1, 2])
def test_general_basis_solves_field_equations(degree, eps):
    # The space the uniqueness count works in really consists of solutions (FD, as above).
    X = _interior_points()
    for k, f in enumerate(homogeneous_basis(degree, X, eps, symmetric=False)):
        div = _fd_divergence(
            lambda Y, k=k: homogeneous_basis(degree, Y, eps, symmetric=False)[k], X, eps, 2e-5
        )
        assert np.max(abs(div)) < 1e-6 * (_field_scale(f, X) + 1.0)
        assert np.max(abs(constraint(f.grad, eps))) < 1e-13 * (_field_scale(f, X) + 1.0)


@pytest.mark.parametrize("eps", EPS)
def test_closed_forms_in_docstring(eps):
    # The explicit f1 and f2 formulas of the module notes (used downstream): round-off.
    lam = 1 - eps
    X = _interior_points()
    X1, X2 = X
    r2, rb2 = X1**2 + X2**2, X1**2 + X2**2 / lam**4
    f1 = dipole_field(X, eps)
    g = 1 / r2 - 2 * X2**2 / (lam**4 * r2 * rb2)
    u1, u2 = g * lam**2 * X1, g * X2
    assert np.max(abs(u2 - X2 / (1 - lam**4) * (2 / rb2 - (1 + lam**4) / r2))) < 1e-13
    q = 2 * (X1**2 - X2**2 / lam**4) / (lam * rb2**2)
    assert np.max(abs(f1.u - [u1, u2])) < 1e-13 and np.max(abs(f1.q - q)) < 1e-12
    D = (1 - lam**4) * (2 + lam**4)
    f2 = quadrupole_field(X, eps)
    u1 = 2 * lam**2 * X1 * X2 / D * (2 / r2**2 - (1 + lam**4) / (lam**4 * rb2**2))
    u2 = (2 * (X2**2 - X1**2) / r2**2 - (1 + lam**4) * (X2**2 / lam**4 - X1**2) / rb2**2) / D
    q = -2 * (1 + lam**4) * X2 * (3 * X1**2 - X2**2 / lam**4) / (lam**5 * (2 + lam**4) * rb2**3)
    assert np.max(abs(f2.u - [u1, u2])) < 1e-12 and np.max(abs(f2.q - q)) < 1e-11
    surf = dipole_field(np.array([[0.4, -1.3], [0.0, 0.0]]), eps)
    assert np.max(abs(surf.u[0] - lam**2 / np.array([0.4, -1.3]))) < 1e-13
    assert np.max(abs(surf.u[1])) < 1e-15  # the normal trace is a delta at the origin only


def test_isotropic_limit_is_flamant_dipole():
    # At eps -> 0 the prestress vanishes and dS is the Cauchy stress of incompressible linear
    # elasticity. The tangential Flamant point force Q e1 has sigma = -(2Q/pi) X1 X (x) X / r^4,
    # so t1 = -P delta' gives sigma = -P d1 sigma_Q with P(eps -> 0) = 2 pi. Error O(eps) from
    # the limit plus round-off 1e-16/eps from the normalisation: tolerance 1e-4 at eps = 1e-5.
    eps = 1e-5
    X = _interior_points()
    f = dipole_field(X, eps)
    dS = incremental_stress(f.grad, f.q, eps)

    def flamant(Y):
        r2 = Y[0] ** 2 + Y[1] ** 2
        return -(2 / np.pi) * Y[0] * np.einsum("i...,j...->ij...", Y, Y) / r2**2

    h = 1e-5
    e = np.array([[h], [0.0]])
    d1 = (flamant(X + e) - flamant(X - e)) / (2 * h)
    P = dipole_moment_per_amplitude(eps)
    assert abs(P - 2 * np.pi) < 1e-3
    assert np.max(abs(dS - (-P * d1))) < 1e-4 * np.max(abs(dS))
    r2 = X[0] ** 2 + X[1] ** 2
    assert np.max(abs(f.u - X * (X[0] ** 2 - X[1] ** 2) / r2**2)) < 1e-4  # cos(2 theta) e_r / r


def _semicircle(R, n=200):
    x, w = np.polynomial.legendre.leggauss(n)
    th = -np.pi / 2 * (x + 1)
    X = R * np.stack([np.cos(th), np.sin(th)])
    return X, X / R, w * np.pi / 2 * R


def _betti(u, v, eps, normal, weights):
    tu = face_traction(u.grad, u.q, eps, normal)
    tv = face_traction(v.grad, v.q, eps, normal)
    return np.sum(((tu * v.u).sum(0) - (tv * u.u).sum(0)) * weights)


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("R", [0.5, 3.0])
def test_dipole_moment_by_reciprocity(eps, R):
    # Betti on the half-disc |X| < R with a regular traction-free v: the surface load pairs with
    # v, so P v1,1(0) = -int_semicircle (t[f1].v - t[v].f1) ds. With v the degree-1 field
    # (v1 = lam^2 X1) this gives P independently of the Fourier closed form. The integrand is
    # smooth on the arc: Gauss-Legendre (200 nodes) is exact to round-off; tolerance 1e-10.
    lam = 1 - eps
    X, n, w = _semicircle(R)
    P = -_betti(dipole_field(X, eps), homogeneous_solution(1, X, eps), eps, n, w) / lam**2
    assert abs(P - dipole_moment_per_amplitude(eps)) < 1e-10
    # Quadrupole: t2 = -Q delta'' pairs with v as -Q v2''(0) for the degree-2 field,
    # v2(X1, 0) = C X1^2, so Q = +int(...) / (2 C).
    C = homogeneous_solution(2, np.array([1.0, 0.0]), eps).u[1]
    Q = _betti(quadrupole_field(X, eps), homogeneous_solution(2, X, eps), eps, n, w) / (2 * C)
    assert abs(Q - quadrupole_moment_per_amplitude(eps)) < 1e-10
    assert Q > 0


def test_dipole_moment_limits():
    # P = pi c(z)/(z(1+z)): 2 pi at eps -> 0, vanishing linearly at Biot (compliance diverges).
    eb = eps_biot()
    assert abs(dipole_moment_per_amplitude(1e-9) - 2 * np.pi) < 1e-7
    p1, p2 = (dipole_moment_per_amplitude(eb - d) for d in (1e-6, 2e-6))
    assert 0 < p1 < 1e-4 and abs(p2 / p1 - 2) < 1e-4
    assert dipole_moment_per_amplitude(0.354) > 0


@pytest.mark.parametrize("eps", EPS)
@pytest.mark.parametrize("k", [-3.0, -0.7, 0.7, 3.0])
def test_compliance_consistent_with_dipole(eps, k):
    # u1(X1, 0) = lam^2/X1 has transform -i pi lam^2 sign k; t1 = -P delta' has -P i k, so
    # H11 = pi lam^2 / (P |k|). H is Hermitian (reciprocity) and H(-k) = conj H(k): round-off.
    lam = 1 - eps
    H = surface_compliance(k, eps)
    assert abs(H[0, 0] - np.pi * lam**2 / (dipole_moment_per_amplitude(eps) * abs(k))) < 1e-12
    assert np.max(abs(H - H.conj().T)) < 1e-12
    assert np.max(abs(surface_compliance(-k, eps) - H.conj())) < 1e-12
    z, c = lam**2, lam**6 + lam**4 + 3 * lam**2 - 1
    s = np.sign(k)
    closed = np.array([[z**2 * (1 + z), 1j * s * z * (z - 1)], [1j * s * z * (1 - z), z * (1 + z)]])
    assert np.max(abs(H - closed / (abs(k) * c))) < 1e-12


def test_stream_function_operator():
    # Eliminating q from the equilibrium gives Lap (d11 + lam^4 d22) psi exactly.
    expr = derive_stream_function_operator()
    X1, X2 = sp.symbols("X1 X2", real=True)
    lam = sp.symbols("lam", positive=True)
    psi = sp.Function("psi")(X1, X2)
    target = sp.expand(
        (psi.diff(X1, 2) + lam**4 * psi.diff(X2, 2)).diff(X1, 2)
        + (psi.diff(X1, 2) + lam**4 * psi.diff(X2, 2)).diff(X2, 2)
    )
    assert sp.simplify(expr - target) == 0


def test_regular_families_and_errors():
    X = _interior_points()
    basis = regular_basis(4, X, 0.354)
    assert [f.degree for f in basis] == [0, 1, 2, 3, 4]
    assert len(regular_solutions(3, X, 0.354)) == 1
    with pytest.raises(ParameterError, match="degree"):
        regular_solutions(-1, X, 0.354)
    with pytest.raises(ParameterError, match="degree"):
        homogeneous_solution(1.5, X, 0.354)
    with pytest.raises(ParameterError, match="eps"):
        dipole_field(X, 0.6)
    with pytest.raises(ParameterError, match="shape"):
        dipole_field(np.zeros(3), 0.3)


@pytest.mark.parametrize("eps", EPS)
def test_moments_agree_with_spectral_layer_solver(eps):
    # Two independent derivations of the same moments (real-space closed form here, k-space
    # quadrature of the mode coefficients in outer.layer): agreement to round-off.
    from outer.layer import moment_per_amplitude

    P, Q = dipole_moment_per_amplitude(eps), quadrupole_moment_per_amplitude(eps)
    assert abs(moment_per_amplitude(eps, "dipole") - P) < 1e-11
    assert abs(moment_per_amplitude(eps, "quadrupole") - Q) < 1e-11


@pytest.mark.parametrize("eps", EPS)
def test_dipole_normal_trace_is_a_delta(eps):
    # u2 of f1 vanishes on X2 = 0 (X1 != 0) but int u2(X1, X2) dX1 = pi (1 - z)/(1 + z) at every
    # depth: the normal surface displacement is that multiple of delta(X1). quad to 1e-11.
    from scipy.integrate import quad

    z = (1 - eps) ** 2
    for depth in (0.05, 0.5):
        def u2(x, depth=depth):
            return dipole_field(np.array([x, -depth]), eps).u[1]

        value, _ = quad(u2, -np.inf, np.inf, epsabs=1e-13, epsrel=1e-13, limit=200)
        assert abs(value - np.pi * (1 - z) / (1 + z)) < 1e-9


def test_naive_first_moment_is_not_the_dipole_moment():
    # Documented pitfall: -int X1 t1 ds over a semicircle tends to P/4 (not P) as eps -> 0, so
    # moments must be read off with the Betti identity. Error O(eps) = 1e-5: tolerance 1e-3.
    eps = 1e-5
    X, n, w = _semicircle(1.0)
    f = dipole_field(X, eps)
    naive = -np.sum(X[0] * face_traction(f.grad, f.q, eps, n)[0] * w)
    assert abs(naive - dipole_moment_per_amplitude(eps) / 4) < 1e-3

"""Biot's threshold: the cubic, and the decaying-mode traction determinant of the half-space."""

import numpy as np
import pytest
from scipy.optimize import brentq

from outer.biot import biot_stretch_ratio, eps_biot
from outer.halfspace import surface_mode_matrix
from outer.incremental import face_traction, incremental_stress


def _cubic(z):
    return z**3 + z**2 + 3 * z - 1


def test_eps_biot_is_root_of_cubic():
    # Newton-polished root: residual at round-off; brentq to xtol 1e-15 is an independent root.
    z = (1 - eps_biot()) ** 2
    assert abs(_cubic(z)) < 1e-12
    assert abs(z - biot_stretch_ratio()) < 1e-12
    z_ref = brentq(_cubic, 0.0, 1.0, xtol=1e-15, rtol=1e-15)
    assert abs(eps_biot() - (1 - np.sqrt(z_ref))) < 1e-12
    assert 0.456 < eps_biot() < 0.457  # 45.6%: the paper's 45.3% / 43.5% are misprints


def _normalised_det(k, eps):
    M = surface_mode_matrix(k, eps)
    return np.linalg.det(M) / np.prod(np.linalg.norm(M, axis=0))


@pytest.mark.parametrize("k", [0.3, 1.0, 7.0, -2.0])
def test_mode_determinant_vanishes_at_biot(k):
    # det M / (|col1| |col2|) is O(1) away from Biot and ~ round-off at eps_B; it changes sign
    # there (a simple root), so the test would fail for any other strain.
    eb = eps_biot()
    assert abs(_normalised_det(k, eb)) < 1e-10
    assert abs(_normalised_det(k, 0.9 * eb)) > 1e-2
    below, above = (1j * _normalised_det(k, eb + d) for d in (-1e-3, 1e-3))
    assert abs(below.imag) < 1e-14 and abs(above.imag) < 1e-14
    assert below.real * above.real < 0


@pytest.mark.parametrize("eps", [0.2, 0.354, 0.45, 0.6])
@pytest.mark.parametrize("k", [0.5, -1.5])
def test_mode_determinant_closed_form(eps, k):
    # det M = -i k^3 |k| (z - 1) c(z) / z^3: the determinant factors into Biot's cubic exactly.
    z = (1 - eps) ** 2
    det = np.linalg.det(surface_mode_matrix(k, eps))
    ref = -1j * k**3 * abs(k) * (z - 1) * _cubic(z) / z**3
    assert abs(det - ref) < 1e-12 * abs(ref)


def _mode_field(k, mu, lam, b_family, X):
    """Real part of psi = exp(i k X1 + mu X2): u, grad, q from the stream-function formulas."""
    psi = np.exp(1j * k * X[0] + mu * X[1])
    d1, d2 = 1j * k, mu
    u = np.stack([lam * d2 * psi, -d1 * psi / lam])
    grad = np.stack(
        [np.stack([lam * d1 * d2 * psi, lam * d2**2 * psi]),
         np.stack([-d1**2 * psi / lam, -d1 * d2 * psi / lam])]
    )
    q = b_family * lam**2 * (1 - lam**-4) * d1 * d2 * psi
    return u, grad, q


@pytest.mark.parametrize("eps", [0.2, 0.354, 0.45])
@pytest.mark.parametrize("k", [1.3, -0.8])
def test_mode_matrix_is_traction_of_decaying_modes(eps, k):
    # Each column of the matrix is dS . e2 / exp(i k X1) of a decaying mode that satisfies the
    # field equations (central differences, h = 1e-5: truncation ~ 1e-10 relative).
    lam = 1 - eps
    M = surface_mode_matrix(k, eps)
    x1 = np.linspace(-2.0, 2.0, 7)
    surface = np.stack([x1, np.zeros_like(x1)])
    inside = np.stack([x1, np.full_like(x1, -0.4)])
    for col, (mu, b) in enumerate(((abs(k), 0.0), (abs(k) / lam**2, 1.0))):
        for part in (np.real, np.imag):  # real and imaginary parts are both real solutions
            u, grad, q = (part(a) for a in _mode_field(k, mu, lam, b, surface))
            t = face_traction(grad, q, eps, [0.0, 1.0])
            expected = part(M[:, col][:, None] * np.exp(1j * k * x1))
            assert np.max(abs(t - expected)) < 1e-12 * np.max(abs(M))
            div = 0.0
            for j in range(2):
                e = np.zeros((2, 1))
                e[j] = 1e-5
                gp, qp = (part(a) for a in _mode_field(k, mu, lam, b, inside + e)[1:])
                gm, qm = (part(a) for a in _mode_field(k, mu, lam, b, inside - e)[1:])
                dS_diff = incremental_stress(gp, qp, eps) - incremental_stress(gm, qm, eps)
                div = div + dS_diff[:, j] / 2e-5
            assert np.max(abs(div)) < 1e-7 * np.max(abs(M))

"""Betti (reciprocity) extraction of the regular surface strain at a surface dipole.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; reference
coordinates of the compressed state ``A(eps)``, the dipole at the origin of the top face.

Notes
-----
**Extraction of the strain (Betti).** Reading ``w1,1`` off the corner element converges only
like ``h**2`` with a large constant (``u11_point``). Instead, for ``D = {r < rho}``,
``rho <= r0``, where ``w`` is source-free and traction-free on the top face, the reciprocity
flux ``Pi_j = dS[w]_ij u_h,i - dS[u_h]_ij w_i`` is divergence-free (``C`` has the major symmetry
and both fields are incompressible), vanishes on the top face (both tractions vanish) and on
the mirror (``u1 = 0`` and zero shear for both). With a cutoff ``eta`` (1 near 0, 0 beyond
``rho``) the divergence theorem on ``D`` minus a small quarter disc gives

    int grad eta . Pi dX = -lim_{delta -> 0} int_{r = delta} Pi . e_r ds = K w1,1(0),

because near the origin ``grad w(0) = a diag(1, -lam**-2)`` (symmetry, constraint), ``w1(0) =
0``, the pressure follows from the free top (``s = -2 a/lam**3``), ``dS[w](0) = a (1 + 3
lam**-4) e1 (x) e1`` and the half-space field contributes fixed angular integrals (its net
vertical force on the arc is zero). The constant ``K`` is that of any such field; the degree-1
field ``(lam**2 X1, -X2)`` with strain ``lam**2`` gives it in closed angular form
(:func:`betti_constant`). The functional only sees ``w`` where ``grad eta`` lives and is
bounded in the energy norm there; its dual solution is smooth, so on the FE solution the error
is (primal energy error) x (dual energy error) ``~ h**4``, the usual superconvergence of
extracted quantities. The tests check the identity on the exact spectral field (to 1e-9).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .cutoff import Cutoff
from .halfspace import dipole_field, homogeneous_solution
from .incremental import incremental_stress
from .prestress import HomogeneousState

__all__ = ["betti_flux", "betti_constant", "extract_surface_strain"]


def betti_flux(X: np.ndarray, grad: np.ndarray, q: np.ndarray, u: np.ndarray, eps: float,
               eta: Cutoff) -> np.ndarray:
    """``grad eta . Pi`` at points, ``Pi_j = dS[v]_ij u_h,i - dS[u_h]_ij v_i`` (module notes).

    ``(u, grad, q)`` is the field ``v`` at the points ``X`` (2, N); ``u_h`` the dipole field.
    """
    h = dipole_field(X, eps)
    Pi = np.einsum("ijn,in->jn", incremental_stress(grad, q, eps), h.u) - np.einsum(
        "ijn,in->jn", incremental_stress(h.grad, h.q, eps), u)
    g, _ = eta.gradient(X)
    return np.einsum("jn,jn->n", g, Pi)


@lru_cache(maxsize=64)
def betti_constant(eps: float, n_theta: int = 64) -> float:
    """``K(eps) = int grad eta . Pi[v1] dX`` for the degree-1 field ``v1`` (any ``eta``).

    ``v1 = (lam**2 X1, -X2)``, ``q = -2/lam`` has surface strain ``lam**2``; ``e_r . Pi`` is
    homogeneous of degree -1, so the integral is ``-int_{-pi/2}^0 (r e_r . Pi)(theta)``
    (Gauss-Legendre in ``theta`` on the unit circle).
    """
    t, wt = np.polynomial.legendre.leggauss(n_theta)
    theta = -0.25 * np.pi * (1 - t)
    X = np.stack([np.cos(theta), np.sin(theta)])
    v = homogeneous_solution(1, X, eps)
    h = dipole_field(X, eps)
    Pi = np.einsum("ijn,in->jn", incremental_stress(v.grad, v.q, eps), h.u) - np.einsum(
        "ijn,in->jn", incremental_stress(h.grad, h.q, eps), v.u)
    return float(-0.25 * np.pi * np.sum(wt * np.einsum("jn,jn->n", X, Pi)))


def extract_surface_strain(X: np.ndarray, weights: np.ndarray, u: np.ndarray, grad: np.ndarray,
                           q: np.ndarray, eps: float, eta: Cutoff) -> float:
    """Surface strain ``v1,1(0, 0)`` of a regular field from the Betti domain integral.

    ``X`` (2, N) and ``weights`` (N,) are a quadrature of the quarter annulus where ``grad eta``
    lives; the field ``v`` (here the FE solution ``w, s``) enters only there. Exact for every
    mirror-symmetric solution of the homogeneous equations in ``r < eta.r1`` that is
    traction-free on the top face (module notes); superconvergent for the FE solution.
    """
    lam = HomogeneousState(eps).lam
    J = float(np.sum(weights * betti_flux(X, grad, q, u, eps, eta)))
    return lam**2 * J / betti_constant(float(eps))

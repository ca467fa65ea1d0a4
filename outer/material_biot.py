"""Biot's surface instability of a compressed incompressible half-space of a law ``W(I1)``.

Scaling: stresses by the shear modulus; nominal stretch ``lam = 1 - eps`` along the surface,
``1/lam`` normal to it (plane strain); the half-space is ``X2 < 0`` with the free face ``X2 = 0``.
The problem has no length: a surface mode of any wavenumber ``k`` goes unstable at the same
strain, so ``k = 1`` throughout. One evaluation costs about 0.1 ms (secular) or 1.5 ms (mode
determinant); a threshold search (:func:`surface_instability`) about 0.03 s or 0.3 s.

Notes
-----
**Route (a): the secular equation.** Push the Lagrangian moduli ``C`` of
:func:`outer.material.incremental_moduli` forward, ``A_ijkl = lam_j lam_l C_ijkl`` (principal
stretches ``lam_1 = lam``, ``lam_2 = 1/lam``, no sum), so that the updated stress increment is
``Sigma_ij = A_ijkl H_kl - q d_ij`` with ``H = grad_x u``. With the stream function
``u1 = psi,2``, ``u2 = -psi,1`` (current coordinates) equilibrium becomes

    alpha psi,1111 + 2 beta psi,1122 + gamma psi,2222 = 0,
    alpha = A_2121,  gamma = A_1212,  2 beta = A_1111 + A_2222 - 2 A_1122 - 2 A_1221

(Dowaikh & Ogden's notation). For ``W(I1)``: ``alpha = 2W' lam**2``, ``gamma = 2W' / lam**2``,
``2 beta = 2W' (lam**2 + lam**-2) + 4W'' (lam**2 - lam**-2)**2``. The free face has
``A_1221 = gamma`` (zero normal Cauchy stress), and its two conditions are
``psi,22 - psi,11 = 0`` and ``(2 beta + gamma) psi,112 + gamma psi,222 = 0``. With
``psi = exp(i x1) (c1 exp(s1 x2) + c2 exp(s2 x2))``, ``gamma s**4 - 2 beta s**2 + alpha = 0``,
``Re s > 0``, so ``s1 s2 = sqrt(alpha/gamma)`` and ``s1**2 + s2**2 = 2 beta/gamma``; the 2x2
determinant divided by ``s2 - s1`` is the zero-speed, ``sigma_2 = 0`` case of Dowaikh & Ogden's
secular equation,

    g(eps) = alpha - gamma + 2 (beta + gamma) sqrt(alpha / gamma) = 0

(``g > 0``: stable; :func:`secular_function` returns ``g / 2W'``). Neo-Hookean: with
``z = lam**2`` this is ``c(z) / z``, ``c(z) = z**3 + z**2 + 3 z - 1`` Biot's cubic
(:mod:`outer.biot`). For Gent (``E = I1 - 3 = (z - 1)**2 / z``,
``4W''/2W' = 2 / (Jm - E)``) it becomes

    z g / 2W' = c(z) + 2 (z**2 - 1)**2 / (Jm - E),

the cubic plus a stiffening term that is positive and blows up at lock-up: the surface is
unstable (``g < 0``) exactly where ``c < 0`` (``z < z_B``) and
``Jm > J(z) = (z - 1)**2 / z - 2 (z**2 - 1)**2 / c(z)``. ``J`` tends to infinity both at
``z_B`` and at ``z -> 0``, so it has a minimum ``Jm_*`` (:func:`gent_critical_stiffening`):
for ``Jm > Jm_*`` the surface goes unstable at ``eps_B(Jm)`` and is stable again at a larger
strain ``eps_R(Jm)`` before lock-up; for ``Jm < Jm_*`` the half-space never becomes unstable
before lock-up.

**Route (b): the mode determinant.** Independently of the stream function and of the secular
algebra: in reference coordinates the incremental equations ``div(C : grad u - q cof A) = 0``,
``cof A : grad u = 0`` for ``u1 = U1 sin X1 exp(m X2)``, ``u2 = U2 cos X1 exp(m X2)``,
``q = Q cos X1 exp(m X2)`` are a real 3x3 quadratic eigenproblem ``M(m) [U; Q] = 0``; its
characteristic polynomial ``det M(m)`` is a quartic (the pressure has no ``m**2`` term), expanded
exactly from the entries; its two roots with ``Re m > 0`` decay into the material. The tractions
``dS . e2`` of the two modes (null vectors scaled to ``U2 = 1``; for a complex pair, the real and
imaginary parts of one) are the columns of a 2x2 matrix; :func:`mode_determinant` is its
determinant with unit columns, and a root in ``eps`` is the threshold.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .errors import ConvergenceError
from .material import Gent, Material, check_material, incremental_moduli
from .validate import check_choice

__all__ = ["SurfaceInstability", "secular_moduli", "secular_function", "mode_determinant",
           "surface_instability", "gent_secular_function", "gent_critical_stiffening",
           "mode_matrices", "char_poly"]

logger = logging.getLogger(__name__)

METHODS = ("secular", "determinant")
_XTOL = 1e-14
_GRID = 150  # uniform strain samples below lock-up (narrow windows: see surface_instability)


def secular_moduli(material: Material, eps) -> tuple[float, float, float]:
    """Dowaikh & Ogden's ``(alpha, beta, gamma)`` from the pushed-forward moduli (see Notes).

    Returns
    -------
    tuple of float
        ``alpha = A_2121``, ``beta``, ``gamma = A_1212``.
    """
    C = incremental_moduli(material, eps)
    lam = 1.0 - eps
    st = (lam, 1.0 / lam)
    A = np.einsum("ijkl,j,l->ijkl", C, st, st)
    alpha, gamma = A[1, 0, 1, 0], A[0, 1, 0, 1]
    beta = 0.5 * (A[0, 0, 0, 0] + A[1, 1, 1, 1] - 2 * A[0, 0, 1, 1] - 2 * A[0, 1, 1, 0])
    return float(alpha), float(beta), float(gamma)


def secular_function(material: Material, eps) -> float:
    """Route (a): ``(alpha - gamma + 2 (beta + gamma) sqrt(alpha/gamma)) / 2W'``; > 0 stable."""
    alpha, beta, gamma = secular_moduli(material, eps)
    mu = gamma * (1.0 - eps) ** 2  # 2 W'
    return (alpha - gamma + 2.0 * (beta + gamma) * math.sqrt(alpha / gamma)) / mu


def gent_secular_function(Jm: float, eps) -> float:
    """The Gent reduction ``z**3 + z**2 + 3z - 1 + 2 (z**2 - 1)**2 / (Jm - E)``, ``z = lam**2``
    (``= z`` times :func:`secular_function`; a closed-form check of route (a))."""
    g = Gent(Jm)
    z = (1.0 - g.check_strain(eps)) ** 2
    cubic = z**3 + z**2 + 3 * z - 1
    if math.isinf(g.Jm):
        return cubic
    return cubic + 2 * (z**2 - 1) ** 2 / (g.Jm - (z - 1) ** 2 / z)


def mode_matrices(C: np.ndarray, lam: float):
    """Real ``M0, M1, M2`` with ``M(m) = M0 + m M1 + m**2 M2`` (module Notes, ``k = 1``; the
    unknowns ``(U1, U2, Q)`` of ``u1 = U1 sin X1 exp(m X2)``, ``u2 = U2 cos``, ``q = Q cos``)."""
    cofA = np.diag([1.0 / lam, lam])
    # complex form with n = (i, m): K_ik = C_iakb n_a n_b, pressure column -cofA_ia n_a,
    # constraint row cofA_kb n_b; then U1 -> -i U1 (sin) and row 1 times i make it real.
    M0, M1, M2 = (np.zeros((3, 3), complex) for _ in range(3))
    M0[:2, :2] = -C[:, 0, :, 0]
    M1[:2, :2] = 1j * (C[:, 0, :, 1] + C[:, 1, :, 0])
    M2[:2, :2] = C[:, 1, :, 1]
    M0[:2, 2], M1[:2, 2] = -1j * cofA[:, 0], -cofA[:, 1]
    M0[2, :2], M1[2, :2] = 1j * cofA[:, 0], cofA[:, 1]
    T = np.diag([-1j, 1, 1])
    S = np.diag([1j, 1, 1])
    out = [S @ M @ T for M in (M0, M1, M2)]
    assert all(np.max(abs(M.imag)) < 1e-12 * max(1.0, np.max(abs(M))) for M in out)
    return [M.real for M in out]


def char_poly(M0, M1, M2) -> np.ndarray:
    """Coefficients (highest first) of ``det(M0 + m M1 + m**2 M2)``, by the permutation expansion
    of the 3x3 determinant in exact polynomial arithmetic (no sampling, no fit)."""
    P = [[np.array([M2[i, j], M1[i, j], M0[i, j]]) for j in range(3)] for i in range(3)]
    out = np.zeros(7)
    for perm, sign in (((0, 1, 2), 1), ((1, 2, 0), 1), ((2, 0, 1), 1),
                       ((0, 2, 1), -1), ((2, 1, 0), -1), ((1, 0, 2), -1)):
        term = np.polymul(np.polymul(P[0][perm[0]], P[1][perm[1]]), P[2][perm[2]])
        out[7 - len(term):] += sign * term
    return out


def _decaying_modes(C: np.ndarray, lam: float):
    """The two roots ``m`` with ``Re m > 0`` and their null vectors ``(U1, U2=1, Q)``."""
    M0, M1, M2 = mode_matrices(C, lam)
    coeffs = char_poly(M0, M1, M2)
    coeffs = np.trim_zeros(coeffs / np.max(abs(coeffs)), "f")
    w = np.roots(coeffs)
    w = w[w.real > 0]
    if len(w) != 2:
        raise ConvergenceError(f"expected two decaying roots m, found {len(w)}: {w}", history=w)
    w = w[np.lexsort((w.imag, w.real))]
    vecs = []
    for m in w:  # the null vector of M(m), by SVD after row and column equilibration
        M = M0 + m * M1 + m**2 * M2
        dc = np.ones(3)
        for _ in range(8):
            dr = 1.0 / np.max(abs(M * dc), axis=1)
            dc = 1.0 / np.max(abs(dr[:, None] * M), axis=0)
        vec = dc * np.linalg.svd(dr[:, None] * M * dc)[2][-1].conj()
        vecs.append(vec / vec[1])
    return w, vecs


def mode_determinant(material: Material, eps) -> float:
    """Route (b): determinant of the unit-column traction matrix of the two decaying modes.

    Parameters
    ----------
    material
        The law.
    eps
        Nominal compressive strain, ``0 < eps < eps_lock``.

    Returns
    -------
    float
        Zero at a surface instability; it changes sign there.
    """
    C = incremental_moduli(material, eps)
    lam = 1.0 - eps
    m, vecs = _decaying_modes(C, lam)
    cofA = np.diag([1.0 / lam, lam])
    cols = []
    for mj, (U1, U2, Q) in zip(m, vecs):
        U = np.array([-1j * U1, U2])  # back to the complex exponential form
        n = np.array([1j, mj])
        t = np.array([np.sum(C[i, 1] * np.outer(U, n)) - cofA[i, 1] * Q for i in range(2)])
        cols.append(np.array([1j * t[0], t[1]]))  # real form (t1 ~ sin, t2 ~ cos)
    if abs(m[0].imag) > 1e-12 * abs(m[0]):  # complex pair: real and imaginary parts of one mode
        cols = [cols[0].real, cols[0].imag]
    else:
        cols = [c.real for c in cols]
    T = np.column_stack([c / np.linalg.norm(c) for c in cols])
    return float(np.linalg.det(T))


@dataclass(frozen=True)
class SurfaceInstability:
    """Where the half-space is unstable between zero strain and lock-up.

    Attributes
    ----------
    material
        The law.
    method
        ``'secular'`` (route a) or ``'determinant'`` (route b).
    eps_B
        Onset strain (Biot's), ``None`` if the surface stays stable up to lock-up.
    eps_R
        Strain at which it is stable again before lock-up, ``None`` if it is not (or never
        unstable).
    eps_lock
        Lock-up strain of the loading (1 for a law that does not lock).
    reason
        Why ``eps_B`` is ``None`` (empty otherwise).
    """

    material: Material
    method: str
    eps_B: float | None
    eps_R: float | None
    eps_lock: float
    reason: str = ""


def _strain_grid(material: Material) -> np.ndarray:
    """Samples in ``(0, eps_lock)``: uniform in strain (to 0.999 for a law that does not lock),
    plus, for a locking law, the strains where ``1 - (I1 - 3)/Jm = 10**-j``, ``j = 1 ... 12`` in
    steps of 1/2 (a Gent surface restabilises at ``1 - (I1 - 3)/Jm ~ 2/Jm``)."""
    Jm = material.Jm
    if math.isinf(Jm):
        return np.linspace(1e-3, 0.999, _GRID)
    E = Jm * (1.0 - np.logspace(-1, -12, 23))
    near = 1.0 - 2.0 / (np.sqrt(E + 4.0) + np.sqrt(E))
    near = near[near < material.lockup_strain]  # the last ones may round onto lock-up
    uniform = np.linspace(1e-3, near[0], _GRID)
    return np.unique(np.concatenate([uniform, near]))


def surface_instability(material: Material, method: str = "secular") -> SurfaceInstability:
    """Biot's onset ``eps_B`` and the restabilisation ``eps_R`` of the compressed half-space.

    The stability function (:func:`secular_function` or :func:`mode_determinant`) is sampled
    on a grid below lock-up; every sign change is bracketed and solved by Brent's method to
    ``xtol = 1e-14``; where it stays positive, its smallest sample is refined by a bounded
    minimisation so that a narrow unstable window (``Jm`` just above the critical one) is not
    missed.

    Parameters
    ----------
    material
        The law.
    method
        ``'secular'`` or ``'determinant'``.

    Returns
    -------
    SurfaceInstability

    Examples
    --------
    >>> from outer.material import NeoHookean
    >>> round(surface_instability(NeoHookean()).eps_B, 6)
    0.456311
    """
    material = check_material(material)
    method = check_choice(method, "method", METHODS)
    f = {"secular": secular_function, "determinant": mode_determinant}[method]
    fun = lambda e: f(material, e)  # noqa: E731
    eps_lock = material.lockup_strain
    grid = _strain_grid(material)
    vals = np.array([fun(e) for e in grid])
    if vals[0] <= 0:
        raise ConvergenceError(f"the {material.name} half-space is unstable at eps = {grid[0]}",
                               history=list(vals[:5]))
    roots = []
    for j in np.flatnonzero(np.sign(vals[1:]) != np.sign(vals[:-1])):
        roots.append(brentq(fun, grid[j], grid[j + 1], xtol=_XTOL, rtol=4 * np.finfo(float).eps))
    if not roots:
        j = int(np.argmin(vals))
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
        res = minimize_scalar(fun, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
        if res.fun < 0:
            roots = [brentq(fun, lo, res.x, xtol=_XTOL), brentq(fun, res.x, hi, xtol=_XTOL)]
    if len(roots) > 2:
        raise ConvergenceError(f"{len(roots)} stability changes found; expected at most two",
                               history=roots)
    if not roots:
        return SurfaceInstability(material, method, None, None, eps_lock,
                                  reason=f"the surface of the {material.name} solid stays stable "
                                         f"up to lock-up at eps = {eps_lock:.6g}")
    eps_R = roots[1] if len(roots) == 2 else None
    logger.debug("%s, %s: eps_B = %r, eps_R = %r", material, method, roots[0], eps_R)
    return SurfaceInstability(material, method, float(roots[0]),
                              None if eps_R is None else float(eps_R), eps_lock)


def gent_critical_stiffening() -> tuple[float, float]:
    """``Jm_*`` below which a Gent half-space never becomes unstable before lock-up, and the
    strain at which, for ``Jm = Jm_*``, the unstable window closes to a point.

    ``Jm_* = min J(z)`` over ``0 < z < z_B``, ``J(z) = (z - 1)**2 / z - 2 (z**2 - 1)**2 / c(z)``
    (module Notes), found by a bounded minimisation to ``xatol = 1e-12``.

    Returns
    -------
    tuple of float
        ``(Jm_star, eps_star)``.
    """
    from .biot import biot_stretch_ratio

    def J(z):
        c = z**3 + z**2 + 3 * z - 1
        return (z - 1) ** 2 / z - 2 * (z**2 - 1) ** 2 / c

    zB = biot_stretch_ratio()
    res = minimize_scalar(J, bounds=(1e-6, zB * (1 - 1e-9)), method="bounded",
                          options={"xatol": 1e-12})
    return float(res.fun), float(1.0 - math.sqrt(res.x))

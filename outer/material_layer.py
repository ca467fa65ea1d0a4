"""The linear thresholds of a compressed layer of a law ``W(I1)`` (Gent, ...): its four modes at a
wavenumber, the boundary rows of its faces, the mode determinant and the lowest threshold of a
period.

Scaling: lengths by the reference thickness (the layer is ``-1 < X2 < 0``, top face ``X2 = 0``
traction-free), stresses by the shear modulus; reference coordinates; ``L`` the reference period,
harmonics ``k_n = 2 pi n / L``. One determinant costs about 0.1 ms once the modes of the strain
are known (about 1 ms); a threshold of one period (8 harmonics) about 1 s.

Notes
-----
**Modes.** The incremental problem about ``A = diag(lam, 1/lam)`` for ``u1 = U1 sin(k X1)
exp(m X2)``, ``u2 = U2 cos(k X1) exp(m X2)``, ``q = Q cos(k X1) exp(m X2)`` is the quadratic
eigenproblem of route (b) of :mod:`outer.material_biot`. Its matrices scale with ``k``: with
``m = k mu``, ``M_k(m) = k**2 D M_1(mu) D``, ``D = diag(1, 1, 1/k)``, so the roots are
``m = k mu`` with ``mu`` the roots at ``k = 1`` and the null vectors ``(U1, U2, k Q1)``. The
quartic ``det M_1(mu)`` is even in ``mu`` (the loading is symmetric under ``X2 -> -X2``): two
roots ``mu_1, mu_2`` with ``Re mu > 0`` and their negatives. Each null vector is scaled to
``U2 = 1``; the basis functions are ``exp(m (X2 - ref))`` with ``ref = 0`` for the two roots
``m = k mu_j`` (decaying downward) and ``ref = -1`` for ``m = -k mu_j``, so every one is bounded
by 1 in the layer. A complex pair ``mu, conj(mu)`` gives the real and imaginary parts of the
mode of ``mu`` as its two real basis functions. For a law with ``W'' >= 0`` (neo-Hookean, Gent)
the roots are real for every strain: ``2 beta >= 2 sqrt(alpha gamma)`` in Dowaikh & Ogden's
moduli. (Neo-Hookean: ``mu = 1, 1/lam**2``.)

**Rows.** With ``G = grad u``, the traction ``dS . e2`` has ``dS12 = (C_1212 m U1 - C_1221 k U2)
sin`` and ``dS22 = (C_2211 k U1 + C_2222 m U2 - lam Q) cos`` (``C`` of
:func:`outer.material.incremental_moduli`; its other entries vanish on ``A``). Top face:
``dS12 = dS22 = 0``. Bottom face ``X2 = -1`` per support: ``'free'`` the same with the sign of the
outward normal ``-e2``; ``'sliding'`` ``u2 = 0`` and ``-dS12 = 0``; ``'bonded'`` ``u1 = u2 = 0``.
Traction rows are divided by ``k``.

**Determinant.** At ``eps -> 0`` the roots coincide (``mu_1 = mu_2 = 1``) and the 4x4
determinant vanishes like ``(mu_2 - mu_1)**2``; :func:`layer_determinant` divides by that
factor (as :mod:`outer.thresholds` divides by ``(lam**-2 - 1)**2``). For the free layer the
mirror about the mid-plane maps the amplitudes ``(a, b)`` of the top- and bottom-referred pairs
to ``(-b, -a)``, so ``det M = -det(A + B) det(A - B)`` with ``A, B`` the top rows against the two
pairs: flexural modes (``b = a``) and extensional (``b = -a``), each with simple roots where the
two families' thresholds nearly coincide at short periods (:func:`family_determinants`).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .errors import ConvergenceError
from .material import Material, check_material, incremental_moduli
from .material_biot import char_poly, mode_matrices, surface_instability
from .modes import check_support
from .thresholds import Threshold
from .validate import check_int, check_period, check_real

__all__ = ["LayerModes", "layer_modes", "layer_face_system", "layer_bc_matrix", "layer_determinant",
           "family_determinants", "layer_mode_thresholds", "layer_buckling_strain",
           "search_bound", "mode_restabilisation"]

logger = logging.getLogger(__name__)

_GRID = 400
_RESOLUTION = 1e-11  # roots closer than this to eps_max are not resolved (as outer.thresholds)
_LOCK_MARGIN = 1e-9  # relative distance from lock-up of the last strain searched


@dataclass(frozen=True)
class LayerModes:
    """The four modes of the layer at one strain, for ``k = 1`` (module Notes).

    Attributes
    ----------
    eps
        Nominal compressive strain.
    mu
        The two roots with ``Re mu > 0`` (complex dtype), ordered by real then imaginary part.
    vectors
        Null vectors ``(U1, U2 = 1, Q)`` of ``mu`` (rows) and of ``-mu``, shape ``(2, 2, 3)``.
    complex_pair
        Whether ``mu`` is a complex-conjugate pair (the basis is then its real and imaginary
        parts).
    C
        The incremental moduli.
    """

    eps: float
    mu: np.ndarray
    vectors: np.ndarray
    complex_pair: bool
    C: np.ndarray

    @property
    def separation(self) -> float:
        """``|mu_2 - mu_1|``, the factor by which the determinant vanishes at ``eps -> 0``."""
        return float(abs(self.mu[1] - self.mu[0]))


def _null_vector(M: np.ndarray) -> np.ndarray:
    """Null vector of a 3x3 matrix by SVD after row and column equilibration, scaled to
    ``U2 = 1``."""
    dc = np.ones(3)
    for _ in range(8):
        dr = 1.0 / np.max(abs(M * dc), axis=1)
        dc = 1.0 / np.max(abs(dr[:, None] * M), axis=0)
    vec = dc * np.linalg.svd(dr[:, None] * M * dc)[2][-1].conj()
    return vec / vec[1]


def layer_modes(material: Material, eps: float) -> LayerModes:
    """The modes of the layer at ``eps`` (``k = 1``; any ``k`` by scaling, module Notes).

    Raises
    ------
    ConvergenceError
        If the quartic does not have two roots on each side of the imaginary axis.
    """
    material = check_material(material)
    C = incremental_moduli(material, eps)
    lam = 1.0 - eps
    M0, M1, M2 = mode_matrices(C, lam)
    coeffs = char_poly(M0, M1, M2)
    coeffs = np.trim_zeros(coeffs / np.max(abs(coeffs)), "f")
    w = np.roots(coeffs).astype(complex)
    top = w[w.real > 0]
    if len(top) != 2 or np.sum(w.real < 0) != 2:
        raise ConvergenceError(f"expected two roots on each side of Re m = 0, found {w}", history=w)
    top = top[np.lexsort((top.imag, top.real))]
    complex_pair = bool(abs(top[0].imag) > 1e-12 * abs(top[0]))
    if not complex_pair:
        top = top.real.astype(complex)
    vectors = np.array([[_null_vector(M0 + s * m * M1 + m**2 * M2) for m in top] for s in (1, -1)])
    return LayerModes(float(eps), top, vectors, complex_pair, C)


@lru_cache(maxsize=8192)
def _cached_modes(material: Material, eps: float) -> LayerModes:
    """:func:`layer_modes`, remembered: the searches of several periods share their strains."""
    return layer_modes(material, eps)


def layer_face_system(modes: LayerModes, k, support: str) -> np.ndarray:
    """The rows of :func:`layer_bc_matrix` and the top face's displacements, for an array of
    wavenumbers ``k``: shape ``k.shape + (6, 4)``, rows ``0..3`` the boundary matrix, rows
    ``4, 5`` the ``(U1, U2)`` (``sin``, ``cos`` coefficients) of each basis function at
    ``X2 = 0``; columns as :func:`layer_bc_matrix`. A top load ``(T1 sin, T2 cos)`` of
    ``dS . e2`` enters rows 0, 1 as ``(T1, T2) / k``."""
    k = np.asarray(k, dtype=float)
    C, lam = modes.C, 1.0 - modes.eps
    rows = np.zeros(k.shape + (6, 4))
    for pair, (sign, ref) in enumerate(((1.0, 0.0), (-1.0, -1.0))):
        for j in range(2):
            m = sign * k * modes.mu[j]
            U1, U2, Q1 = modes.vectors[pair, j]
            Q = k * Q1
            t1 = (C[0, 1, 0, 1] * m * U1 - C[0, 1, 1, 0] * k * U2) / k
            t2 = (C[1, 1, 0, 0] * k * U1 + C[1, 1, 1, 1] * m * U2 - lam * Q) / k
            top = np.exp(m * (0.0 - ref))
            phi = np.exp(m * (-1.0 - ref))
            bottom = {"free": (-t1, -t2), "sliding": (U2 + 0 * k, -t1),
                      "bonded": (U1 + 0 * k, U2 + 0 * k)}[support]
            col = np.stack([t1 * top, t2 * top, bottom[0] * phi, bottom[1] * phi,
                            U1 * top, U2 * top], axis=-1)
            if modes.complex_pair:  # the real and imaginary parts of the first root's mode
                if j == 0:
                    rows[..., 2 * pair], rows[..., 2 * pair + 1] = col.real, col.imag
            else:
                rows[..., 2 * pair + j] = col.real
    return rows


def layer_bc_matrix(modes: LayerModes, k: float, support: str) -> np.ndarray:
    """The 4x4 boundary matrix at wavenumber ``k``: rows top (2) then bottom (2), columns the
    top-referred pair then the bottom-referred pair (module Notes)."""
    return layer_face_system(modes, float(k), support)[:4]


def layer_determinant(modes: LayerModes, k: float, support: str) -> float:
    """``det layer_bc_matrix / (mu_2 - mu_1)**2``: nonzero at small strain, a sign change at each
    threshold of the mode ``k``."""
    return float(np.linalg.det(layer_bc_matrix(modes, k, support)) / modes.separation**2)


def family_determinants(modes: LayerModes, k: float, support: str) -> dict[str, float]:
    """Each family's scaled determinant: ``flexural``/``extensional`` for the free layer (module
    Notes), else ``surface`` (:func:`layer_determinant`)."""
    if support != "free":
        return {"surface": layer_determinant(modes, k, support)}
    M = layer_bc_matrix(modes, k, support)
    A, B = M[:2, :2], M[:2, 2:]
    s = modes.separation
    return {"flexural": float(np.linalg.det(A + B) / s),
            "extensional": float(np.linalg.det(A - B) / s)}


def search_bound(material: Material) -> tuple[float, str]:
    """Upper end of the threshold search and what it is: Biot's strain of the half-space where
    it goes unstable (it bounds the flat state of every layer), else (just below) lock-up."""
    s = surface_instability(check_material(material))
    if s.eps_B is not None:
        return s.eps_B, "eps_B"
    return s.eps_lock * (1.0 - _LOCK_MARGIN), "lock-up"


def _strain_grid(k_min: float, top: float) -> np.ndarray:
    """The grid of :func:`outer.thresholds.mode_thresholds` for the lowest wavenumber ``k_min``."""
    start = min(1e-6, 0.1 * k_min * k_min / 12.0)
    lo = min(0.02, 0.5 * top)
    grid = np.concatenate([np.geomspace(start, lo, 60 + int(np.log10(1e-6 / start) * 10)),
                           np.linspace(lo, top, _GRID)[1:]])
    return np.unique(np.append(grid[grid < top - _RESOLUTION], top - _RESOLUTION))


def _thresholds(material, ks, support, top) -> list[list[Threshold]]:
    """All thresholds below ``top`` of each wavenumber of ``ks`` (modes shared across them)."""
    from scipy.optimize import brentq

    grid = _strain_grid(min(ks), top)
    sampled = [_cached_modes(material, float(e)) for e in grid]
    if len({m.complex_pair for m in sampled}) > 1:
        logger.warning("the roots change from real to complex in the strain range: a sign change "
                       "there may be the basis's, not a threshold")
    out = []
    for k in ks:
        found = []
        vals = [family_determinants(m, k, support) for m in sampled]
        for family in vals[0]:
            d = np.array([v[family] for v in vals])

            def f(e, family=family, k=k):
                return family_determinants(layer_modes(material, e), k, support)[family]

            for j in np.flatnonzero((d[:-1] == 0.0) | (np.sign(d[:-1]) != np.sign(d[1:]))):
                root = brentq(f, grid[j], grid[j + 1], xtol=1e-13, rtol=1e-13, maxiter=200)
                found.append(Threshold(float(root), float(k), family))
        out.append(sorted(found, key=lambda t: t.eps))
    return out


def layer_mode_thresholds(material: Material, k: float, support: str,
                          eps_max: float | None = None) -> list[Threshold]:
    """All thresholds ``0 < eps < eps_max`` of the mode ``k``, ascending (default bound
    :func:`search_bound`); roots within ``1e-11`` of ``eps_max`` are not resolved."""
    material = check_material(material)
    support = check_support(support)
    k = check_real(k, "k", lo=0.0, lo_open=True, reason="a wavenumber")
    top = search_bound(material)[0] if eps_max is None else material.check_strain(eps_max, "eps_max")
    return _thresholds(material, [k], support, top)[0]


def layer_buckling_strain(material: Material, support: str, L: float, n_max: int = 8,
                          eps_max: float | None = None) -> Threshold | None:
    """Smallest threshold over ``k_n = 2 pi n / L``, ``n = 1..n_max``, below ``eps_max``
    (default :func:`search_bound`), or ``None`` (as :func:`outer.thresholds.buckling_strain`).
    Each threshold's ``family`` is ``'flexural'``/``'extensional'`` (free layer) or
    ``'surface'``.

    Examples
    --------
    >>> from outer.material import Gent
    >>> t = layer_buckling_strain(Gent(10.0), "free", 2.0)
    >>> round(t.eps, 6), t.family
    (0.439615, 'flexural')
    """
    material = check_material(material)
    support = check_support(support)
    L = check_period(L)
    n_max = check_int(n_max, "n_max", lo=1, hi=10_000, reason="harmonics searched")
    top = search_bound(material)[0] if eps_max is None else material.check_strain(eps_max, "eps_max")
    ks = [2 * math.pi * n / L for n in range(1, n_max + 1)]
    found = [t[0] for t in _thresholds(material, ks, support, top) if t]
    return min(found, key=lambda t: t.eps) if found else None


def mode_restabilisation(material: Material, onset: Threshold, support: str) -> float | None:
    """The strain above ``onset`` at which its mode (the same ``k`` and family) is stable again
    before lock-up: the next root of that family's determinant, or ``None`` if there is none
    (the mode then stays unstable up to lock-up)."""
    material = check_material(material)
    later = [t.eps for t in layer_mode_thresholds(material, onset.k, support,
                                                  material.lockup_strain * (1.0 - _LOCK_MARGIN))
             if t.family == onset.family and t.eps > onset.eps + 1e-10]
    return later[0] if later else None

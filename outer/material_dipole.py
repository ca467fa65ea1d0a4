"""The dipole response of a compressed layer of a law ``W(I1)`` (Gent, ...): the top face's
compliance per support, the half-space's, the moment of a unit-amplitude dipole, the regular
surface strain ``M(L)`` of a periodic row of dipoles and the outer part ``1/M`` of ``alpha``.

Scaling: lengths by the reference thickness (the layer is ``-1 < X2 < 0``, top face ``X2 = 0``),
stresses by the shear modulus; reference coordinates; ``L`` the reference period, harmonics
``k_n = 2 pi n / L``. Amplitudes as in :mod:`outer.layer`: a dipole of amplitude ``a`` has the
half-space field singular like ``a f1(theta)/r`` with ``f1(-pi/2) = e2``. Cost: the modes of
one strain (about 1 ms) and one batched 4x4 solve per harmonic; ``M`` of one period about 2 ms.

Notes
-----
**Compliance.** A top load ``dS . e2 = (T1 sin(k X1), T2 cos(k X1))`` with the bottom condition
of the support is the 4x4 system of :func:`outer.material_layer.layer_bc_matrix` with the
right-hand side ``(T1, T2, 0, 0) / k``; the top face's displacement ``(U1 sin, U2 cos)`` is
``U = C(k) T`` (:func:`surface_compliance`). The half-space keeps the two decaying modes
``exp(k mu_j X2)`` only: its top rows ``A`` (tractions per unit ``k``) do not depend on ``k``, so
``C = c / k`` with ``c = D A**-1`` (``D`` the modes' ``(U1, U2)`` at the face,
:func:`halfspace_compliance`); the layer's ``k C(k) - c`` decays like ``exp(-2 k mu_1)``.
The modes are those of route (b) of :mod:`outer.material_biot`, used in complex form (a
complex pair ``mu, conj(mu)`` needs no special basis). As ``eps -> 0`` the two rates coincide
(``mu_2 - mu_1 ~ 2 eps``) and the layer's basis degenerates: ``M`` loses about ``1e-9`` relative at
``eps = 1e-4``, ``1e-11`` from ``eps = 1e-3`` on.

**The half-space in closed form.** With ``U2 = 1`` the constraint ``cof A : G = 0`` gives
``U1 = -lam**2 mu U2`` and the first equilibrium row gives ``Q``; since ``C_2121 = lam**2 C_1221
= C_1212 = 2W'`` (the faces of the pre-stress are free), the mode's traction rows are ``t1 =
-2W' (lam**2 mu**2 + lam**-2)`` and ``t2 = beta mu (p + s - mu**2)``, and the decay rates solve
``beta z**2 - s beta z + p beta = 0`` in ``z = mu**2``::

    beta = lam**4 C_1212,   s beta = C_2222 - 2 lam**2 (C_1122 + C_1221) + lam**4 C_1111,
    p beta = C_2121,        p = mu_1**2 mu_2**2,   s = mu_1**2 + mu_2**2.

Zero normal traction is ``b_1 mu_1 (p + mu_2**2) + b_2 mu_2 (p + mu_1**2) = 0`` for the modal
amplitudes ``b`` (``U2_j = 1``); with unit shear traction::

    c11 = lam**2 mu_1 mu_2 (mu_1**2 - mu_2**2) / (2W' D),
    D = mu_2 (p + mu_1**2)(lam**2 mu_1**2 + lam**-2) - mu_1 (p + mu_2**2)(lam**2 mu_2**2 + lam**-2)

(:func:`halfspace_c11`; ``D = 0`` is Biot's surface instability). As ``p + mu_2**2 = mu_2**2
(mu_1**2 + 1)``, the normal row is also ``sum_j b_j (mu_j + 1/mu_j) = 0``.

**Moment per amplitude.** An isolated dipole of moment ``P`` is ``t1 = -P delta'(X1) = (P/pi)
int k sin(k X1) dk``: ``T1 = P k`` per unit ``dk/pi``. Its half-space field below the source is
``u2(0, -r) = (P/pi) sum_j b_j U2_j / (mu_j r) = g P / r``, with ``b = A**-1 e1`` the modal
amplitudes of a unit ``T1 / k`` and ``g = (1/pi) sum_j b_j U2_j / mu_j``; the amplitude is
``g P``, so ``P = a / g``
(:func:`moment_per_amplitude`). This is the construction of
:func:`outer.layer.moment_per_amplitude` with the material's decay rates ``mu_j`` and modes in
place of ``1, lam**-2``: the moment depends on the material only through the linear response of
the pre-stressed half-space at the strain, not through the inner solution. With ``c11 = -lam**2
sum_j b_j mu_j = lam**2 sum_j b_j / mu_j`` (the normal row above)::

    m c11 = pi lam**2            for every law W(I1):

the surface strain of a unit-amplitude dipole, ``u1,1(x, 0) = -m c11 / (pi x**2) = -lam**2 /
x**2``, and with it the half-space row's ``M = -pi**2 lam**2 / (3 L**2)``, do not depend on the
law; stiffening acts on ``M`` only through the layer's bottom. The amplitude ``a``
itself, the inner sulcus's far-field coefficient in this normalisation, is the inner solution's
(``a(J_m)``); :func:`outer_alpha` therefore gives ``a alpha = 1/M``.

**Regular surface strain.** A row of unit-amplitude dipoles of period ``L`` on the top face is
``T1(k_n) = m (2/L) k_n`` (``m`` the moment per amplitude); ``u1,1 = k U1 cos``. With the
half-space part subtracted mode by mode and its periodic sum added back in closed form
(:func:`outer.lattice.regular_lattice_sum`), as in :mod:`outer.layer` and :mod:`outer.growth`::

    M(L) = m [ sum_n (2/L) k_n**2 (C11(k_n) - c11 / k_n) + c11 (2/L) (2 pi/L) zeta(-1) ].

**Alpha.** At a sulcus on a traction-free face the incremental traction conditions leave the
stretch ``B11`` and an incremental rotation free for every ``W(I1)`` (``C_1212 = 2W'``,
``C_1221 = p0 = 2W'/lam**2``, so ``B = W A`` is traction-free), and compression adds ``-delta``
to the surface strain whatever the law: the bifurcation equations of
:mod:`sulcasym.theory.bifurcation` hold as they are, ``h**2 = alpha delta`` with ``alpha =
1 / (a M)`` at ``eps = eps_c(J_m)``. No stability check here: a period whose flat state has
buckled (:func:`outer.material_layer.layer_buckling_strain`) is the caller's to refuse.

Examples
--------
>>> from outer.material import Gent
>>> M = regular_surface_strains(Gent(10.0), "sliding", 0.35, [1.0, 2.0])
>>> M.shape
(2,)
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError
from .lattice import regular_lattice_sum
from .material import Material, check_material, incremental_moduli
from .material_layer import LayerModes, layer_face_system, layer_modes
from .modes import check_support
from .validate import check_choice, check_periods

__all__ = ["halfspace_compliance", "halfspace_c11", "moment_per_amplitude", "surface_compliance",
           "regular_surface_strains", "regular_surface_strain", "outer_alpha"]

_K_MODES = 48.0  # modal remainder ~ exp(-2 k mu_1): harmonics up to k = 48 / min(1, 2 mu_1)
_KINDS = {"dipole": 1, "quadrupole": 2}


def _modes(material: Material, eps) -> LayerModes:
    material = check_material(material)
    return layer_modes(material, material.check_strain(eps))


def _halfspace_rows(modes: LayerModes) -> tuple[np.ndarray, np.ndarray]:
    """Top rows ``A`` (tractions per unit ``k``) and face displacements ``D`` of the two decaying
    modes, complex, ``(2, 2)`` each (columns: ``mu_1``, ``mu_2``)."""
    C, lam = modes.C, 1.0 - modes.eps
    A = np.zeros((2, 2), complex)
    D = np.zeros((2, 2), complex)
    for j, mu in enumerate(modes.mu):
        U1, U2, Q = modes.vectors[0, j]
        A[:, j] = (C[0, 1, 0, 1] * mu * U1 - C[0, 1, 1, 0] * U2,
                   C[1, 1, 0, 0] * U1 + C[1, 1, 1, 1] * mu * U2 - lam * Q)
        D[:, j] = (U1, U2)
    return A, D


def _halfspace_compliance(modes: LayerModes) -> np.ndarray:
    A, D = _halfspace_rows(modes)
    return np.real(D @ np.linalg.inv(A))


def halfspace_compliance(material: Material, eps) -> np.ndarray:
    """``c``: the half-space's top-face compliance ``C(k) = c / k`` (``U = C T``), ``(2, 2)``.

    ``c[0, 0]`` is ``c11``, the tangential displacement per unit tangential traction times ``k``.
    """
    return _halfspace_compliance(_modes(material, eps))


def halfspace_c11(material: Material, eps) -> float:
    """``c11`` of :func:`halfspace_compliance` in closed form from the moduli (module Notes)."""
    material = check_material(material)
    C = incremental_moduli(material, material.check_strain(eps))
    lam = 1.0 - float(eps)
    beta = lam**4 * C[0, 1, 0, 1]
    s = (C[1, 1, 1, 1] - 2 * lam**2 * (C[0, 0, 1, 1] + C[0, 1, 1, 0])
         + lam**4 * C[0, 0, 0, 0]) / beta
    p = C[1, 0, 1, 0] / beta
    root = np.sqrt(complex(s * s - 4 * p))
    z1, z2 = (s - root) / 2, (s + root) / 2
    x1, x2 = np.sqrt(z1), np.sqrt(z2)
    D = x2 * (p + z1) * (lam**2 * z1 + lam**-2) - x1 * (p + z2) * (lam**2 * z2 + lam**-2)
    return float(np.real(lam**2 * x1 * x2 * (z1 - z2) / (C[0, 1, 0, 1] * D)))


def moment_per_amplitude(material: Material, eps, kind: str = "dipole") -> float:
    """Moment of the surface source whose half-space field has amplitude 1 (module Notes).

    ``kind`` ``'quadrupole'``: the normal load ``t2 = -Q delta''`` with ``u2(0, -r) = b / r**2``
    (``g = (1/pi) sum_j b_j U2_j / mu_j**2``, ``b = A**-1 e2``), as in :mod:`outer.layer`.
    """
    kind = check_choice(kind, "kind", tuple(_KINDS))
    return _moment(_modes(material, eps), kind)


def _moment(modes: LayerModes, kind: str) -> float:
    A, D = _halfspace_rows(modes)
    w = _KINDS[kind]
    b = np.linalg.solve(A, np.eye(2)[w - 1])
    g = np.real(np.sum(b * D[1] * math.factorial(w - 1) / modes.mu**w)) / np.pi
    return float(1.0 / g)


def _wavenumbers(k) -> np.ndarray:
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if k.size == 0 or not np.all(np.isfinite(k) & (k > 0)):
        raise ParameterError("wavenumbers k must be finite numbers > 0", parameter="k")
    return k


def _compliance(modes: LayerModes, k: np.ndarray, support: str) -> np.ndarray:
    rows = layer_face_system(modes, k, support)  # (K, 6, 4)
    rhs = np.zeros(k.shape + (4, 2))
    rhs[:, 0, 0] = rhs[:, 1, 1] = 1.0 / k
    return rows[:, 4:] @ np.linalg.solve(rows[:, :4], rhs)


def surface_compliance(material: Material, eps, k, support: str) -> np.ndarray:
    """Top-face compliance ``U = C(k) T`` of the layer on ``support``, shape ``k.shape + (2, 2)``.

    ``(U1, U2)``, ``(T1, T2)``: the ``(sin, cos)`` coefficients of the top face's displacement and
    of its load ``dS . e2``; ``eps`` one strain below lock-up.
    """
    support = check_support(support)
    kb = _wavenumbers(k)
    return _compliance(_modes(material, eps), kb.ravel(), support).reshape(kb.shape + (2, 2))


def regular_surface_strains(material: Material, support: str, eps, Ls) -> np.ndarray:
    """Regular surface strain ``M(L)`` (``u1,1`` at a source, its own half-space field left out)
    of a periodic row of unit-amplitude dipoles on the top face, for every period in ``Ls``.

    Parameters
    ----------
    material
        The law (``Gent(Jm)``; ``Gent(math.inf)`` gives the neo-Hookean
        :func:`outer.layer.regular_surface_strains` to 1e-11).
    support
        The bottom face: ``'free'``, ``'sliding'`` or ``'bonded'``.
    eps
        Nominal compressive strain below lock-up (``eps_c`` for ``alpha``).
    Ls
        Reference periods, each ``1e-3 <= L <= 1e3``.

    Returns
    -------
    numpy.ndarray
        ``M(L)`` per period.
    """
    support = check_support(support)
    modes = _modes(material, eps)
    Ls = check_periods(Ls)
    kmax = _K_MODES / min(1.0, 2.0 * float(modes.mu[0].real))
    ks = [2 * np.pi * np.arange(1, int(math.ceil(kmax * L / (2 * np.pi))) + 1) / L for L in Ls]
    k = np.concatenate(ks)
    weight = np.concatenate([np.full(kk.size, 2.0 / L) for kk, L in zip(ks, Ls)])
    owner = np.repeat(np.arange(len(Ls)), [kk.size for kk in ks])
    c11 = _halfspace_compliance(modes)[0, 0]
    C11 = _compliance(modes, k, support)[:, 0, 0]
    modal = np.bincount(owner, weights=weight * k**2 * (C11 - c11 / k), minlength=len(Ls))
    lattice = np.array([regular_lattice_sum(1, "cos", L) for L in Ls])
    return _moment(modes, "dipole") * (modal + c11 * lattice)


def regular_surface_strain(material: Material, support: str, eps, L: float) -> float:
    """:func:`regular_surface_strains` of one period ``L``."""
    return float(regular_surface_strains(material, support, eps, [L])[0])


def outer_alpha(material: Material, support: str, eps, Ls) -> np.ndarray:
    """``a alpha = 1 / M(L)`` per period: ``alpha`` of one sulcus a period is this divided by
    the inner dipole amplitude ``a(J_m)``, at ``eps = eps_c(J_m)`` (module Notes)."""
    return 1.0 / regular_surface_strains(material, support, eps, Ls)

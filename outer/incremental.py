"""Incremental (linearised) operators of incompressible neo-Hookean plane strain about ``A(eps)``.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; all fields are
functions of the reference coordinates ``X`` of the uniformly compressed state
(:class:`outer.prestress.HomogeneousState`).

Array conventions: a displacement gradient is ``grad[i, j] = du_i/dX_j`` with shape
``(2, 2, ...)``; pressures have shape ``(...)``; a face normal has shape ``(2,)`` or
``(2, ...)``.

Notes
-----
The nominal stress of ``W = 1/2 (|F|^2 - 2)`` with the constraint ``det F = 1`` is
``S(F, p) = F - p cof F``, where in 2D ``cof B = [[B22, -B21], [-B12, B11]]`` is *linear* in
``B``: ``cof(B)_ij = e_ik e_jl B_kl`` with the 2D permutation symbol ``e``. Put
``F = A + t grad u``, ``p = p0 + t q`` and differentiate at ``t = 0``
(:func:`derive_incremental_operators` does this symbolically and the tests compare it with the
numerical functions):

    dS = grad u - p0 cof(grad u) - q cof A,        (cof A = diag(1/lam, lam), p0 = lam**-2)
    d(det F) = cof A : grad u = u1,1 / lam + lam u2,2          (constraint: = 0).

In components, ``dS = C : grad u - q cof A`` with the incremental moduli

    C_ijkl = d_ik d_jl - p0 e_ik e_jl,

which have the major symmetry ``C_ijkl = C_klij`` (Betti reciprocity holds for pairs of
incompressible increments). The cofactor part is a null Lagrangian, so the equilibrium
``div dS = 0`` reads ``Lap u1 = q,1 / lam`` and ``Lap u2 = lam q,2``. The incremental traction on
a face with reference normal ``n`` is ``dS . n``; on ``X2 = const`` (``n = e2``):

    t1 = u1,2 + p0 u2,1,        t2 = u2,2 - p0 u1,1 - lam q.

The homogeneous state itself is traction-free on such faces: ``S(A, p0) e2 = 0``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .prestress import check_strain

__all__ = [
    "cofactor",
    "constraint",
    "derive_incremental_operators",
    "face_traction",
    "incremental_moduli",
    "incremental_stress",
    "nominal_stress",
]


def _stretch(eps: float) -> float:
    """Validated nominal stretch ``lam = 1 - eps`` (``0 < eps < 1``: local algebra only)."""
    return 1.0 - check_strain(eps, allow_beyond_biot=True)


def cofactor(B: np.ndarray) -> np.ndarray:
    """2D cofactor ``[[B22, -B21], [-B12, B11]]`` of an array of shape ``(2, 2, ...)``."""
    B = np.asarray(B)
    return np.stack([np.stack([B[1, 1], -B[1, 0]]), np.stack([-B[0, 1], B[0, 0]])])


def nominal_stress(F: np.ndarray, p: np.ndarray | float) -> np.ndarray:
    """Nonlinear nominal (first Piola) stress ``S = F - p cof F``.

    Parameters
    ----------
    F
        Deformation gradient, shape ``(2, 2, ...)``.
    p
        Pressure, shape ``(...)`` or scalar.

    Returns
    -------
    numpy.ndarray
        ``S`` with the shape of ``F``.
    """
    F = np.asarray(F, dtype=float)
    return F - np.asarray(p, dtype=float) * cofactor(F)


def incremental_stress(grad: np.ndarray, q: np.ndarray | float, eps: float) -> np.ndarray:
    """Nominal stress increment ``dS = grad u - p0 cof(grad u) - q cof A``.

    Parameters
    ----------
    grad
        Displacement gradient ``grad[i, j] = du_i/dX_j``, shape ``(2, 2, ...)``.
    q
        Pressure increment, shape ``(...)`` or scalar.
    eps
        Nominal compressive strain of the base state, ``0 < eps < 1``.

    Returns
    -------
    numpy.ndarray
        ``dS`` with the shape of ``grad``.

    Examples
    --------
    >>> import numpy as np
    >>> lam = 0.8
    >>> G = np.diag([lam**2, -1.0])            # uniform compression increment
    >>> dS = incremental_stress(G, -2 / lam, 0.2)
    >>> bool(abs(dS[1, 1]) < 1e-14)            # traction-free on X2 = const
    True
    """
    lam = _stretch(eps)
    grad = np.asarray(grad, dtype=float)
    q = np.asarray(q, dtype=float)
    dS = grad - lam**-2 * cofactor(grad)
    dS[0, 0] -= q / lam
    dS[1, 1] -= q * lam
    return dS


def constraint(grad: np.ndarray, eps: float) -> np.ndarray:
    """Linearised incompressibility ``cof A : grad u = u1,1/lam + lam u2,2`` (0 if admissible)."""
    lam = _stretch(eps)
    grad = np.asarray(grad, dtype=float)
    return grad[0, 0] / lam + lam * grad[1, 1]


def face_traction(
    grad: np.ndarray, q: np.ndarray | float, eps: float, normal: np.ndarray
) -> np.ndarray:
    """Incremental nominal traction ``dS . n`` on a face with reference normal ``n``.

    Parameters
    ----------
    grad, q, eps
        As in :func:`incremental_stress`.
    normal
        Reference normal, shape ``(2,)`` (broadcast) or ``(2, ...)``.

    Returns
    -------
    numpy.ndarray
        Traction of shape ``(2, ...)``.
    """
    dS = incremental_stress(grad, q, eps)
    n = np.asarray(normal, dtype=float)
    n = n.reshape(n.shape + (1,) * (dS.ndim - 1 - n.ndim))
    return np.einsum("ij...,j...->i...", dS, n)


def incremental_moduli(eps: float) -> np.ndarray:
    """Incremental moduli ``C_ijkl = d_ik d_jl - p0 e_ik e_jl``, shape ``(2, 2, 2, 2)``.

    ``dS = einsum('ijkl,kl->ij', C, grad) - q cof A``.
    """
    lam = _stretch(eps)
    d = np.eye(2)
    e = np.array([[0.0, 1.0], [-1.0, 0.0]])
    return np.einsum("ik,jl->ijkl", d, d) - lam**-2 * np.einsum("ik,jl->ijkl", e, e)


@lru_cache(maxsize=1)
def derive_incremental_operators() -> "dict[str, sympy.Expr | sympy.Matrix]":
    """Linearise ``S(F, p) = F - p cof F`` and ``det F`` about ``(A, p0)`` symbolically.

    Returns
    -------
    dict
        ``'lam'``, ``'grad'`` (2x2 matrix of symbols ``G_ij``), ``'q'``: the symbols;
        ``'dS'``: the stress increment (2x2 matrix); ``'constraint'``: ``d(det F)``;
        ``'moduli'``: nested list ``C[i][j][k][l] = dS_ij / dG_kl``;
        ``'face_e2'``: the traction ``dS . e2``;
        ``'base_traction_e2'``: ``S(A, p0) . e2`` (zero: the base state is traction-free);
        ``'cofA'``: ``det(A) A^-T`` computed from its definition.
    """
    import sympy as sp  # here only: sympy costs 0.35 s of import for every command

    lam = sp.symbols("lam", positive=True)
    t, q = sp.symbols("t q")
    G = sp.Matrix(2, 2, lambda i, j: sp.Symbol(f"G{i + 1}{j + 1}"))
    A = sp.diag(lam, 1 / lam)
    p0 = lam**-2

    def S(F: sp.Matrix, p: sp.Expr) -> sp.Matrix:
        return F - p * sp.Matrix([[F[1, 1], -F[1, 0]], [-F[0, 1], F[0, 0]]])

    F = A + t * G
    dS = sp.simplify(sp.diff(S(F, p0 + t * q), t).subs(t, 0))
    ddet = sp.expand(sp.diff(F.det(), t).subs(t, 0))
    moduli = [
        [[[sp.diff(dS[i, j], G[k, m]) for m in range(2)] for k in range(2)] for j in range(2)]
        for i in range(2)
    ]
    return {
        "lam": lam,
        "grad": G,
        "q": q,
        "dS": dS,
        "constraint": ddet,
        "moduli": moduli,
        "face_e2": sp.simplify(dS[:, 1]),
        "base_traction_e2": sp.simplify(S(A, p0)[:, 1]),
        "cofA": sp.simplify(A.det() * A.inv().T),
    }

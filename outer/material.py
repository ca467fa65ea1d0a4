"""Incompressible isotropic solids whose strain energy depends on ``I1`` only, pre-stressed by
plane-strain uniaxial compression: the energy laws, the lock-up of the loading, the nominal
stress and the incremental moduli about the homogeneous state.

Scaling: stresses by the shear modulus (``mu = 1``, i.e. ``W'(3) = 1/2``); the homogeneous state
is ``F = A = diag(lam, 1/lam)``, ``lam = 1 - eps`` (out of plane stretch 1), traction-free on the
faces ``X2 = const`` (:mod:`outer.prestress` for the neo-Hookean solid).

Notes
-----
**Laws.** ``NeoHookean``: ``W = (I1 - 3)/2``. ``Gent(Jm)``: ``W = -(Jm/2) ln(1 - (I1 - 3)/Jm)``,
which tends to the neo-Hookean law as ``Jm -> inf`` (``Gent(math.inf)`` *is* it) and stiffens
without bound as ``I1 - 3 -> Jm``. In plane strain ``I1 = |F|**2 + 1`` (``F`` the in-plane
2x2 gradient), so ``I1 - 3 = |F|**2 - 2``.

**Lock-up.** Along the loading ``I1 - 3 = lam**2 + lam**-2 - 2 = (1/lam - lam)**2``; it reaches
``Jm`` at ``1/lam - lam = sqrt(Jm)``, i.e. ``lam_lock = (sqrt(Jm + 4) - sqrt(Jm)) / 2`` and
``eps_lock = 1 - lam_lock`` (``Jm = 1``: 0.381966; ``Jm = inf``: 1). Strains ``eps >= eps_lock``
have no finite energy and are refused.

**Stress.** With the constraint ``det F = 1`` and the 2D cofactor ``cof F = det(F) F^-T`` (linear in
``F``, :func:`outer.incremental.cofactor`), the nominal stress is

    S(F, p) = 2 W'(I1) F - p cof F.

On ``A`` the face ``X2 = const`` is free (``S22 = 2 W' / lam - p lam = 0``) for
``p0 = 2 W'(I1) / lam**2``; then ``S11 = 2 W' (lam - lam**-3)``.

**Incremental moduli** (derived by hand and, in :func:`derive_incremental_moduli`, by sympy from
``W`` itself). Put ``F = A + t G``, ``p = p0 + t q``; ``d I1 = 2 A : G``, so

    dS = C : G - q cof A,    C_iakb = 2 W' d_ik d_ab + 4 W'' A_ia A_kb - p0 e_ik e_ab,

with ``e`` the 2D permutation symbol and ``W', W''`` at ``I1(A)``; the constraint is
``cof A : G = G11/lam + lam G22 = 0``. ``C`` has the major symmetry ``C_iakb = C_kbia``. For
the neo-Hookean solid ``2W' = 1``, ``W'' = 0``, ``p0 = lam**-2``: the moduli of
:func:`outer.incremental.incremental_moduli`. For Gent, with ``E = I1 - 3``,
``2 W' = 1 / (1 - E/Jm)`` and ``4 W'' = 2 (2 W')**2 / Jm``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .incremental import cofactor
from .validate import check_instance, check_real

__all__ = ["Material", "NeoHookean", "Gent", "check_material", "lockup_stretch",
           "lockup_strain", "nominal_stress", "homogeneous_pressure", "homogeneous_stress",
           "incremental_moduli", "derive_incremental_moduli"]

JM_REASON = ("Gent's locking parameter J_m = I1 - 3 at lock-up: below 1e-2 the compression locks "
             "before 5% strain, above 1e8 the law is the neo-Hookean one to 4e-9 in Biot's strain; "
             "math.inf is the neo-Hookean solid")
#: The finite locking parameters accepted (see :data:`JM_REASON`).
JM_MIN, JM_MAX = 1e-2, 1e8


def lockup_stretch(Jm: float) -> float:
    """Stretch ``lam_lock = (sqrt(Jm + 4) - sqrt(Jm)) / 2`` at which plane-strain compression
    reaches ``I1 - 3 = Jm`` (0 for ``Jm = inf``)."""
    if math.isinf(Jm):
        return 0.0
    return 2.0 / (math.sqrt(Jm + 4.0) + math.sqrt(Jm))  # the same, without cancellation


def lockup_strain(Jm: float) -> float:
    """Nominal compressive strain ``eps_lock = 1 - lam_lock`` at lock-up (1 if ``Jm = inf``)."""
    return 1.0 - lockup_stretch(Jm)


class Material:
    """Base of the incompressible laws ``W(I1)`` (``mu = 1``); subclasses are frozen dataclasses.

    A subclass provides :meth:`energy`, :meth:`denergy`, :meth:`d2energy` (``W``, ``dW/dI1``,
    ``d2W/dI1**2``, NumPy-vectorised), :meth:`symbolic_energy` (the same ``W`` as a sympy
    expression, for :func:`derive_incremental_moduli`) and the attribute ``Jm`` (``inf`` when
    the law does not lock).
    """

    Jm: float = math.inf
    name: str = "material"

    def energy(self, I1):  # pragma: no cover - abstract
        raise NotImplementedError

    def denergy(self, I1):  # pragma: no cover - abstract
        raise NotImplementedError

    def d2energy(self, I1):  # pragma: no cover - abstract
        raise NotImplementedError

    def symbolic_energy(self, I1):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def lockup_strain(self) -> float:
        """Strain ``eps_lock`` at which the loading reaches lock-up (1: never before collapse)."""
        return lockup_strain(self.Jm)

    def check_strain(self, eps, name: str = "eps") -> float:
        """A compressive strain ``0 < eps < eps_lock`` (below lock-up and collapse)."""
        return check_real(eps, name, lo=0.0, hi=self.lockup_strain, lo_open=True, hi_open=True,
                          reason=f"beyond eps_lock = {self.lockup_strain:.6g} the {self.name} "
                                 "solid has no finite energy (lock-up)")


@dataclass(frozen=True)
class NeoHookean(Material):
    """``W = (I1 - 3) / 2``.

    Examples
    --------
    >>> float(NeoHookean().denergy(3.0))
    0.5
    """

    name = "neo-Hookean"

    @property
    def Jm(self) -> float:
        return math.inf

    def energy(self, I1):
        return 0.5 * (np.asarray(I1, dtype=float) - 3.0)

    def denergy(self, I1):
        return 0.5 + 0.0 * np.asarray(I1, dtype=float)

    def d2energy(self, I1):
        return 0.0 * np.asarray(I1, dtype=float)

    def symbolic_energy(self, I1):
        return (I1 - 3) / 2


@dataclass(frozen=True)
class Gent(Material):
    """``W = -(Jm/2) ln(1 - (I1 - 3)/Jm)``; ``Jm = math.inf`` is the neo-Hookean law.

    Parameters
    ----------
    Jm
        Locking parameter, a real ``> 0`` (finite, or ``math.inf``).

    Examples
    --------
    >>> g = Gent(1.0)
    >>> round(g.lockup_strain, 6)
    0.381966
    """

    Jm: float = math.inf
    name = "Gent"

    def __post_init__(self):
        object.__setattr__(self, "Jm", check_real(self.Jm, "Jm", lo=0.0, lo_open=True,
                                                  reason=JM_REASON, allow_inf=True))
        if math.isfinite(self.Jm) and not JM_MIN <= self.Jm <= JM_MAX:
            raise ParameterError(f"Jm = {self.Jm!r} is outside the valid range {JM_MIN:g} <= Jm <= "
                                 f"{JM_MAX:g} (or inf) ({JM_REASON})", parameter="Jm")
        if self.Jm < 0:  # -inf passes allow_inf
            raise ParameterError(f"Jm = {self.Jm!r} is outside the valid range 0 < Jm "
                                 f"({JM_REASON})", parameter="Jm")

    def _ratio(self, I1):
        """``(I1 - 3)/Jm``, refused at or past lock-up."""
        x = (np.asarray(I1, dtype=float) - 3.0) / self.Jm
        if np.any(x >= 1.0):
            raise ParameterError(f"I1 - 3 reaches Jm = {self.Jm:g}: past the lock-up of the Gent "
                                 "solid", parameter="I1")
        return x

    def energy(self, I1):
        if math.isinf(self.Jm):
            return 0.5 * (np.asarray(I1, dtype=float) - 3.0)
        return -0.5 * self.Jm * np.log1p(-self._ratio(I1))

    def denergy(self, I1):
        return 0.5 / (1.0 - self._ratio(I1))

    def d2energy(self, I1):
        return 0.5 / (self.Jm * (1.0 - self._ratio(I1)) ** 2)

    def symbolic_energy(self, I1):
        import sympy as sp

        if math.isinf(self.Jm):
            return (I1 - 3) / 2
        Jm = sp.nsimplify(self.Jm) if float(self.Jm).is_integer() else sp.Float(self.Jm, 30)
        return -Jm / 2 * sp.log(1 - (I1 - 3) / Jm)


def check_material(value, name: str = "material") -> Material:
    """A :class:`Material` instance (``NeoHookean()``, ``Gent(Jm)``)."""
    return check_instance(value, name, Material, "a material (NeoHookean() or Gent(Jm))")


def nominal_stress(material: Material, F, p) -> np.ndarray:
    """Nominal stress ``S = 2 W'(|F|**2 + 1) F - p cof F`` of a plane-strain gradient.

    Parameters
    ----------
    material
        The law.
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
    I1 = np.einsum("ij...,ij...->...", F, F) + 1.0
    return 2.0 * material.denergy(I1) * F - np.asarray(p, dtype=float) * cofactor(F)


def _state(material: Material, eps) -> tuple[float, float, float, float]:
    """``lam``, ``I1``, ``2 W'``, ``4 W''`` of the homogeneous state (strain validated)."""
    lam = 1.0 - check_material(material).check_strain(eps)
    I1 = lam**2 + lam**-2 + 1.0
    return lam, I1, 2.0 * float(material.denergy(I1)), 4.0 * float(material.d2energy(I1))


def homogeneous_pressure(material: Material, eps) -> float:
    """Pressure ``p0 = 2 W'(I1) / lam**2`` that frees the faces ``X2 = const`` of ``A(eps)``."""
    lam, _, mu, _ = _state(material, eps)
    return mu / lam**2


def homogeneous_stress(material: Material, eps) -> float:
    """Nominal compressive stress ``-S11 = 2 W' (lam**-3 - lam)`` of the homogeneous state."""
    lam, _, mu, _ = _state(material, eps)
    return mu * (lam**-3 - lam)


def incremental_moduli(material: Material, eps) -> np.ndarray:
    """Lagrangian incremental moduli ``C_iakb`` about ``A(eps)``, shape ``(2, 2, 2, 2)``.

    ``dS = einsum('iakb,kb->ia', C, G) - q cof A`` (module Notes), with
    ``C_iakb = 2 W' d_ik d_ab + 4 W'' A_ia A_kb - p0 e_ik e_ab``.

    Parameters
    ----------
    material
        The law.
    eps
        Nominal compressive strain, ``0 < eps < eps_lock``.

    Returns
    -------
    numpy.ndarray
    """
    lam, _, mu, w2 = _state(material, eps)
    A = np.diag([lam, 1.0 / lam])
    d = np.eye(2)
    e = np.array([[0.0, 1.0], [-1.0, 0.0]])
    return (mu * np.einsum("ik,ab->iakb", d, d) + w2 * np.einsum("ia,kb->iakb", A, A)
            - mu / lam**2 * np.einsum("ik,ab->iakb", e, e))


def derive_incremental_moduli(material: Material, eps) -> np.ndarray:
    """The moduli of :func:`incremental_moduli`, derived by sympy from ``W`` (no hand algebra).

    Differentiates ``S(F, p) = dW/dF - p cof F`` (``W`` of ``I1 = |F|**2 + 1``) along
    ``F = A + t G`` at ``t = 0`` and reads off ``C_iakb = d(dS_ia)/dG_kb``, with ``p0`` from
    ``S22(A, p0) = 0``; evaluated at ``eps`` to 30 digits. Imports sympy (slow: for tests).

    Returns
    -------
    numpy.ndarray
        Shape ``(2, 2, 2, 2)``.
    """
    import sympy as sp

    lam_val = 1.0 - check_material(material).check_strain(eps)
    lam, t, p = sp.symbols("lam t p", positive=True)
    G = sp.Matrix(2, 2, lambda i, j: sp.Symbol(f"G{i + 1}{j + 1}"))
    Fs = sp.Matrix(2, 2, lambda i, j: sp.Symbol(f"F{i + 1}{j + 1}"))
    I1 = sum(Fs[i, j] ** 2 for i in range(2) for j in range(2)) + 1
    W = material.symbolic_energy(I1)
    cof = sp.Matrix([[Fs[1, 1], -Fs[1, 0]], [-Fs[0, 1], Fs[0, 0]]])
    S = sp.Matrix(2, 2, lambda i, j: sp.diff(W, Fs[i, j])) - p * cof
    A = sp.diag(lam, 1 / lam)
    at_A = dict(zip(Fs, A))
    p0 = sp.solve(sp.Eq(S[1, 1].subs(at_A), 0), p)[0]
    F = A + t * G
    dS = sp.diff(S.subs(dict(zip(Fs, F))).subs(p, p0), t).subs(t, 0)
    C = np.empty((2, 2, 2, 2))
    val = sp.Float(repr(lam_val), 30)
    for i in range(2):
        for a in range(2):
            for k in range(2):
                for b in range(2):
                    C[i, a, k, b] = float(sp.diff(dS[i, a], G[k, b]).subs(lam, val).evalf(30))
    return C

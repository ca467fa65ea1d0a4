"""The uniformly compressed reference state ``x_r`` of an incompressible neo-Hookean slab.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus.

The state is ``x_r = (lam X1, X2 / lam)`` with nominal stretch ``lam = 1 - eps``, deformation
gradient ``A = diag(lam, 1/lam)`` and the pressure ``p0 = lam**-2`` that makes the faces
``X2 = const`` traction-free (``S = A - p0 cof A`` has ``S22 = 0``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .biot import eps_biot
from .errors import ParameterError

__all__ = ["HomogeneousState", "check_period", "check_strain"]


def check_strain(eps: float, *, name: str = "eps", allow_beyond_biot: bool = False) -> float:
    """Validate a nominal compressive strain and return it as a float.

    Raises :class:`ParameterError` unless ``0 < eps < eps_B`` (Biot's threshold), or
    ``0 < eps < 1`` when ``allow_beyond_biot``.
    """
    try:
        value = float(eps)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {eps!r}") from None
    upper = 1.0 if allow_beyond_biot else eps_biot()
    if not (0.0 < value < upper) or math.isnan(value):
        what = "1" if allow_beyond_biot else f"Biot's threshold eps_B = {upper:.6f}"
        raise ParameterError(f"{name} = {value!r} is outside the valid range 0 < {name} < {what}")
    return value


def check_period(L, *, name: str = "L", allow_inf: bool = False) -> float:
    """Validate a reference period ``0 < L < inf`` (``L = inf`` too when ``allow_inf``).

    Raises :class:`ParameterError` naming the parameter and the valid range.
    """
    try:
        value = float(L)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {L!r}") from None
    upper = "(or inf)" if allow_inf else "< inf"
    if math.isnan(value) or not value > 0 or (math.isinf(value) and not allow_inf):
        raise ParameterError(f"{name} = {L!r} is invalid: the period must satisfy 0 < {name} {upper}")
    return value


@dataclass(frozen=True)
class HomogeneousState:
    """Uniform plane-strain compression with nominal strain ``eps`` along ``X1``.

    Parameters
    ----------
    eps
        Nominal compressive strain, ``0 < eps < eps_B``.
    allow_beyond_biot
        Accept ``eps_B <= eps < 1`` (for nonlinear branches that pass Biot's threshold).
    """

    eps: float
    allow_beyond_biot: bool = False

    def __post_init__(self):
        object.__setattr__(
            self, "eps", check_strain(self.eps, allow_beyond_biot=self.allow_beyond_biot)
        )

    @property
    def lam(self) -> float:
        """Nominal stretch along the surface, ``1 - eps``."""
        return 1.0 - self.eps

    @property
    def p0(self) -> float:
        """Pressure of the traction-free homogeneous state, ``lam**-2``."""
        return self.lam**-2

    @property
    def A(self) -> np.ndarray:
        """Deformation gradient ``diag(lam, 1/lam)``."""
        return np.diag([self.lam, 1.0 / self.lam])

    @property
    def cofA(self) -> np.ndarray:
        """Cofactor ``det(A) A^-T = diag(1/lam, lam)``."""
        return np.diag([1.0 / self.lam, self.lam])

    def dx_deps(self, X: np.ndarray) -> np.ndarray:
        """``d x_r / d eps`` at reference points ``X`` (shape (2, ...)): ``(-X1, X2/lam**2)``."""
        X = np.asarray(X, dtype=float)
        return np.stack([-X[0], X[1] / self.lam**2])

"""The uniformly compressed reference state ``x_r`` of an incompressible neo-Hookean slab.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus.

The state is ``x_r = (lam X1, X2 / lam)`` with nominal stretch ``lam = 1 - eps``, deformation
gradient ``A = diag(lam, 1/lam)`` and the pressure ``p0 = lam**-2`` that makes the faces
``X2 = const`` traction-free (``S = A - p0 cof A`` has ``S22 = 0``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .validate import check_period, check_strain

__all__ = ["HomogeneousState", "check_period", "check_strain"]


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

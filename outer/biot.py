"""Biot's surface instability of a compressed incompressible neo-Hookean half-space.

Scaling: shear modulus 1; nominal stretch ``lam = 1 - eps`` along the surface, ``1/lam`` normal
to it (plane strain).

Notes
-----
A surface mode ``u ~ exp(i k X1 + m X2)`` of the incremental problem about ``A = diag(lam,
1/lam)`` decays into ``X2 < 0`` with ``m = |k|`` and ``m = |k| / lam**2`` (see
:mod:`outer.layer`). Imposing zero incremental traction on ``X2 = 0`` gives a 2x2 determinant
whose vanishing, with ``z = lam**2`` (the principal stretch ratio), reduces to Biot's cubic

    z**3 + z**2 + 3 z - 1 = 0.

Its single real root in ``(0, 1)`` gives the threshold; the test suite checks the cubic against
the determinant of the spectral solver.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["biot_stretch_ratio", "eps_biot"]


def biot_stretch_ratio() -> float:
    """Real root ``z = lam**2`` of ``z**3 + z**2 + 3 z - 1`` in (0, 1), polished by Newton."""
    roots = np.roots([1.0, 1.0, 3.0, -1.0])
    z = float(next(r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < 1.0))
    for _ in range(4):  # polish to round-off; the root is simple
        z -= (z**3 + z**2 + 3 * z - 1) / (3 * z**2 + 2 * z + 3)
    return z


def eps_biot() -> float:
    """Biot's critical nominal compressive strain ``eps_B = 1 - sqrt(z)``."""
    return 1.0 - math.sqrt(biot_stretch_ratio())

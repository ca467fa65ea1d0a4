"""Smooth radial cutoffs for the singular-part subtraction and the Betti extraction.

Scaling: lengths by the reference slab thickness (radii from the source at the origin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError

__all__ = ["Cutoff", "default_cutoffs"]


@dataclass(frozen=True)
class Cutoff:
    """Radial cutoff ``chi(r)``: 1 for ``r <= r0``, 0 for ``r >= r1``, C-infinity between.

    ``chi = 1 - S(s)``, ``s = (r - r0)/(r1 - r0)``, ``S = a/(a + b)`` with ``a = exp(-1/s)``,
    ``b = exp(-1/(1 - s))``. Smooth (not just C^k) so that Gauss quadrature of the load
    converges fast on elements cut by the circles ``r = r0, r1``.
    """

    r0: float = 0.25
    r1: float = 0.75

    def __post_init__(self):
        if not (0 < self.r0 < self.r1):
            raise ParameterError(f"Cutoff needs 0 < r0 < r1, got r0={self.r0}, r1={self.r1}")

    def radial(self, r: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``chi, chi', chi''`` as functions of ``r``."""
        d = self.r1 - self.r0
        s = np.asarray((np.asarray(r, dtype=float) - self.r0) / d)
        inside = (s > 0) & (s < 1)
        S = np.where(s >= 1, 1.0, 0.0)
        dS = np.zeros_like(s)
        ddS = np.zeros_like(s)
        t = s[inside]
        # S = 1 / (1 + exp(1/t - 1/(1 - t))), written to avoid overflow
        S_in = 1.0 / (1.0 + np.exp(np.clip(1.0 / t - 1.0 / (1.0 - t), -700.0, 700.0)))
        g = 1.0 / t**2 + 1.0 / (1.0 - t) ** 2
        dg = -2.0 / t**3 + 2.0 / (1.0 - t) ** 3
        d1 = S_in * (1 - S_in) * g
        S[inside] = S_in
        dS[inside] = d1
        ddS[inside] = d1 * (1 - 2 * S_in) * g + S_in * (1 - S_in) * dg
        return 1.0 - S, -dS / d, -ddS / d**2

    def gradient(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``grad chi`` (2, ...) and ``Lap chi`` (...) at points ``X`` (2, ...)."""
        r = np.hypot(X[0], X[1])
        _, d1, d2 = self.radial(r)
        rs = np.where(r > 0, r, 1.0)
        return np.stack([d1 * X[0] / rs, d1 * X[1] / rs]), d2 + d1 / rs


def default_cutoffs(L: float) -> tuple[Cutoff, Cutoff]:
    """``chi`` on ``(0.3 a, 0.9 a)`` and ``eta`` on ``(0.05 a, 0.3 a)``, ``a = min(1, L/2)``."""
    a = min(1.0, 0.5 * L)
    return Cutoff(0.3 * a, 0.9 * a), Cutoff(0.05 * a, 0.3 * a)

"""Translation equations: sulci sit where the residual surface strain is stationary.

Scaling: lengths by the reference slab thickness; ``L`` the reference period.

Notes
-----
The second matching condition (paper Eq. translation-equation) is that the gradient along the
surface of the residual surface-parallel strain vanishes at every sulcus::

    T_i = sum_j a h_j**2 D_ij = 0,   D_ij = d(u1,1)/dX1 at i due to a unit dipole at j.

The uniform increment has no gradient, and a sulcus' own regular field is even about it, so
``D_ii = 0``: a single sulcus per period satisfies the equation by symmetry, and so does any
mirror-symmetric pattern. For general configurations the depths ``h_j**2 = alpha_j delta`` come
from the bifurcation equations at the current positions and the positions are solved for with
the first sulcus pinned (the pattern may translate freely).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from outer.errors import ConvergenceError
from outer.layer import Source, interaction_matrix
from outer.modes import Slab

from .bifurcation import bifurcation_system
from .constants import InnerConstants

__all__ = ["translation_residual", "TranslationResult", "solve_positions"]


def translation_residual(sources, slab: Slab, constants: InnerConstants,
                         L: float | None = None) -> np.ndarray:
    """``T_i / delta`` at every sulcus, with depths from the bifurcation equations."""
    system = bifurcation_system(sources, slab, constants, L)
    alpha = system.depths_squared_per_delta()
    D = interaction_matrix(system.sources, slab, constants.eps_c, L, component="u111")
    return constants.a * D @ alpha


@dataclass(frozen=True)
class TranslationResult:
    """Positions solving the translation equations, with the Newton history."""

    x1: np.ndarray
    alpha: np.ndarray
    residual_history: tuple
    iterations: int


def solve_positions(x1_start, faces, slab: Slab, constants: InnerConstants,
                    L: float | None = None, *, tol: float = 1e-10, max_iter: int = 40,
                    step: float = 1e-5) -> TranslationResult:
    """Newton (finite-difference Jacobian, damped) for the sulcus positions; ``x1[0]`` pinned.

    Raises :class:`ConvergenceError` with the residual history if ``max_iter`` is reached.
    """
    x = np.asarray(x1_start, dtype=float).copy()
    faces = list(faces)

    def residual(xs):
        srcs = [Source(xi, f) for xi, f in zip(xs, faces)]
        return translation_residual(srcs, slab, constants, L)[1:]

    history = []
    r = residual(x)
    for it in range(max_iter):
        norm = float(np.max(np.abs(r))) if r.size else 0.0
        history.append(norm)
        if norm < tol:
            srcs = [Source(xi, f) for xi, f in zip(x, faces)]
            alpha = bifurcation_system(srcs, slab, constants, L).depths_squared_per_delta()
            return TranslationResult(x, alpha, tuple(history), it)
        J = np.empty((r.size, r.size))
        for j in range(r.size):
            xp = x.copy()
            xp[j + 1] += step
            J[:, j] = (residual(xp) - r) / step
        dx = np.linalg.solve(J, -r)
        t = 1.0
        for _ in range(20):  # backtracking on the residual norm
            xn = x.copy()
            xn[1:] += t * dx
            rn = residual(xn)
            if np.max(np.abs(rn)) < norm:
                break
            t *= 0.5
        x, r = xn, rn
    raise ConvergenceError(
        f"translation equations did not converge in {max_iter} iterations", history)

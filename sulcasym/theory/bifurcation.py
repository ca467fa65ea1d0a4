"""Bifurcation equations: the sulcus depths ``h_i**2`` as linear functions of ``delta``.

Scaling: lengths by the reference slab thickness, strains nominal; ``delta = eps - eps_c``.

Notes
-----
**Reduction to one scalar per sulcus.** Let ``B = grad U`` be the residual incremental
deformation gradient at a sulcus point on a traction-free face, with pressure increment ``q``.
The incremental nominal stress is ``dS = B - p0 cof B - q cof A`` with ``A = diag(lam, 1/lam)``,
``p0 = lam**-2``. The five unknowns ``(B11, B12, B21, B22, q)`` obey three conditions:
incompressibility ``B11/lam + lam B22 = 0`` and zero traction ``dS12 = B12 + p0 B21 = 0``,
``dS22 = B22 - p0 B11 - lam q = 0`` (the last fixes ``q``). Two free numbers remain: the
surface-parallel stretch ``B11`` and ``B21``, with ``B12 = -B21/lam**2``. An infinitesimal
rotation ``W`` of the prestressed state, ``B = W A = [[0, -w/lam], [w lam, 0]]``, has exactly
``B11 = 0`` and ``B12/B21 = -1/lam**2``: the second free number *is* a rotation (objectivity).
Hence "the residual deformation gradient is a pure incremental rotation" (paper Eq.
bifurcation-equations) is the single scalar condition ``B11 = dU1/dX1 = 0`` at each sulcus.
(:func:`free_face_gradient_basis` makes this checkable.)

**The linear system.** The residual field at sulcus ``i`` is the uniform increment ``delta d x_r /
d eps`` (surface strain ``-delta``) plus the regular part of its own dipole field and the full
fields of the others (with periodic images). Sulcus ``j`` of depth ``h_j`` is a dipole of
amplitude ``a h_j**2``, so::

    -delta + sum_j a M_ij h_j**2 = 0,   M_ij = u1,1 at i due to a unit dipole at j,

(``M_ii`` the regular part), i.e. ``h**2 = delta (a M)**-1 1``. For a pattern of equal sulci
``h**2 = alpha delta`` with ``alpha = 1 / (a sum_j M_ij)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError
from outer.layer import Source, interaction_matrix, moment_per_amplitude
from outer.modes import Slab

from ..constants import InnerConstants

__all__ = ["BifurcationSystem", "bifurcation_system", "free_face_gradient_basis"]


def free_face_gradient_basis(lam: float) -> np.ndarray:
    """Basis ``(stretch, rotation)`` of gradients ``B`` allowed at a traction-free face point.

    Returns shape ``(2, 2, 2)``: ``[0]`` has ``B11 = 1``, ``[1]`` is the rotation ``W A`` with
    ``w = 1``. Both satisfy incompressibility and zero traction with a suitable ``q``.
    """
    stretch = np.array([[1.0, 0.0], [0.0, -1.0 / lam**2]])
    rotation = np.array([[0.0, -1.0 / lam], [lam, 0.0]])
    return np.stack([stretch, rotation])


@dataclass(frozen=True)
class BifurcationSystem:
    """``M`` (surface-strain interaction of unit dipoles), the sources, and the constants."""

    sources: tuple
    M: np.ndarray
    constants: InnerConstants
    L: float | None

    def depths_squared_per_delta(self) -> np.ndarray:
        """``alpha_i``: ``h_i**2 = alpha_i delta`` from ``(a M) h**2 = delta 1``."""
        A = self.constants.a * self.M
        cond = np.linalg.cond(A)
        if not np.isfinite(cond) or cond > 1e12:
            raise ParameterError(
                f"the bifurcation system is singular (condition number {cond:.3g}): these "
                "sulcus positions do not determine their depths")
        return np.linalg.solve(A, np.ones(len(self.sources)))

    def residual_strain(self, h2: np.ndarray, delta: float) -> np.ndarray:
        """Residual surface-parallel strain ``-delta + a M h**2`` at every sulcus."""
        return -delta + self.constants.a * self.M @ np.asarray(h2, dtype=float)


def bifurcation_system(sources, slab: Slab, constants: InnerConstants,
                       L: float | None = None) -> BifurcationSystem:
    """Assemble the bifurcation equations for ``sources`` (unit dipoles at the sulcus points).

    The caller checks that the flat layer is stable at ``eps_c`` for period ``L``
    (:meth:`outer.problem.Problem.check_flat_stable`): an expansion about an unstable flat state
    has no meaning.
    """
    sources = tuple(Source(s.x1, s.face, "dipole", 1.0) for s in sources)
    M = interaction_matrix(sources, slab, constants.eps_c, L, component="u11")
    return BifurcationSystem(sources, M, constants, L)


def one_sulcus_curve(problem, Ls, constants: InnerConstants) -> tuple[np.ndarray, np.ndarray]:
    """``(alpha, Delta E~)`` of one sulcus a period at every period of ``Ls``, in one batched
    modal solve: ``alpha = 1 / (a M)``, ``M`` the regular surface strain of the row of dipoles
    (:meth:`outer.problem.Problem.regular_surface_strains`), ``Delta E~ = m a alpha / (2 L)``
    (``m`` the moment per amplitude). No stability check: the caller's."""
    Ls = np.atleast_1d(np.asarray(Ls, dtype=float))
    M = problem.regular_surface_strains(constants.eps_c, Ls)
    alpha = 1.0 / (constants.a * M)
    return alpha, moment_per_amplitude(constants.eps_c) * constants.a * alpha / (2.0 * Ls)

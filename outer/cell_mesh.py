"""Quad meshes of the periodic mirror cell ``0 <= X1 <= L/2``, ``-1 <= X2 <= 0`` of a slab.

Scaling: lengths by the reference slab thickness (reference coordinates, top face ``X2 = 0``);
``L`` is the reference period, so the cell between two mirror planes is half a period wide.

The mesh is a tensor product of two 1D grids. Each grid is uniform (``grading = 1``) or graded
geometrically toward the load point at the origin, with ratio ``grading`` between the largest
and the smallest element:

    x(xi) = (exp(c xi) - 1) / (exp(c) - 1),   c = ln(grading)   (0 <= xi <= 1),

so the smallest element sits at ``X1 = 0`` (and at ``X2 = 0``). The number of elements across
the thickness is ``n``; across the half period it is ``ceil(n L / (2 aspect))``, so that
elements are ``aspect`` times wider than tall.

**Why flat elements.** The Q2/P1disc tangent of the compressed state on a mesh of square
reference elements has spurious, mesh-scale unstable surface modes from ``eps ~ 0.22`` (their
number grows like the number of surface elements), far below Biot's ``eps_B = 0.456``; with
``aspect = 2`` they appear between 0.30 and 0.354, with ``3`` between 0.36 and 0.40, with ``4``
between 0.40 and 0.43 (``tests/outer/test_linear_fe.py`` counts them). A reference element of aspect
``a`` has aspect ``lam**2 a`` in the compressed configuration; near-square *current* elements
are what the discrete surface needs. The default ``aspect = 4`` is free of them up to 0.40. Boundaries are named ``mirror0`` (``X1 = 0``),
``mirror1`` (``X1 = L/2``), ``top`` (``X2 = 0``) and ``bottom`` (``X2 = -1``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from skfem import MeshQuad

from .errors import ParameterError
from .modes import check_support

__all__ = ["CellSpec", "cell_mesh", "graded_grid"]


@dataclass(frozen=True)
class CellSpec:
    """A periodic mirror cell of a single slab and its mesh.

    Parameters
    ----------
    L
        Reference period (the cell is ``0 <= X1 <= L/2``), finite and positive.
    bottom
        Support of the bottom face ``X2 = -1``: ``'sliding'``, ``'bonded'`` or ``'free'``.
        The top face ``X2 = 0`` is traction-free (apart from the applied load).
    n
        Elements across the thickness (``>= 2``).
    aspect
        Reference element width over height (``dX1 / dX2``, ``> 0``). Elements that are flat
        in the reference configuration are near-square in the compressed one; this keeps the
        Q2/P1disc tangent free of spurious surface modes (module notes).
    grading
        Ratio of largest to smallest element size of each 1D grid (``>= 1``); the smallest
        elements are at the load point ``(0, 0)``.

    Examples
    --------
    >>> spec = CellSpec(L=2.0, n=16)
    >>> spec.nx, spec.h
    (4, 0.25)
    """

    L: float = 2.0
    bottom: str = "sliding"
    n: int = 32
    aspect: float = 4.0
    grading: float = 1.0

    def __post_init__(self):
        try:
            L = float(self.L)
        except (TypeError, ValueError):
            raise ParameterError(f"CellSpec.L must be a number, got {self.L!r}") from None
        if not (math.isfinite(L) and L > 0):
            raise ParameterError(f"CellSpec.L = {self.L!r} is invalid: need 0 < L < inf")
        object.__setattr__(self, "L", L)
        check_support(self.bottom, name="CellSpec.bottom")
        if isinstance(self.n, bool) or int(self.n) != self.n or self.n < 2:
            raise ParameterError(f"CellSpec.n = {self.n!r} must be an integer >= 2")
        object.__setattr__(self, "n", int(self.n))
        if not (math.isfinite(self.aspect) and self.aspect > 0):
            raise ParameterError(f"CellSpec.aspect = {self.aspect!r} must be > 0")
        if not (math.isfinite(self.grading) and self.grading >= 1.0):
            raise ParameterError(f"CellSpec.grading = {self.grading!r} must be >= 1")

    @property
    def nx(self) -> int:
        """Elements across the half period."""
        return max(1, int(math.ceil(self.n * self.L / (2 * self.aspect) - 1e-9)))

    @property
    def h(self) -> float:
        """Largest element edge length (the ``h`` of convergence studies)."""
        return max(_largest_step(self.L / 2, self.nx, self.grading),
                   _largest_step(1.0, self.n, self.grading))


def _largest_step(length: float, n: int, grading: float) -> float:
    x = graded_grid(n, grading)
    return float(length * np.max(np.diff(x)))


def graded_grid(n: int, grading: float = 1.0) -> np.ndarray:
    """``n + 1`` points on ``[0, 1]``, geometrically graded toward 0 (size ratio ``grading``)."""
    xi = np.linspace(0.0, 1.0, n + 1)
    if grading == 1.0:
        return xi
    c = math.log(grading)
    return np.expm1(c * xi) / math.expm1(c)


def cell_mesh(spec: CellSpec) -> MeshQuad:
    """The tensor-product quad mesh of the mirror cell with named boundaries.

    Examples
    --------
    >>> m = cell_mesh(CellSpec(L=2.0, n=8))
    >>> sorted(m.boundaries), m.t.shape[1]
    (['bottom', 'mirror0', 'mirror1', 'top'], 16)
    """
    x = 0.5 * spec.L * graded_grid(spec.nx, spec.grading)
    y = -graded_grid(spec.n, spec.grading)[::-1]
    mesh = MeshQuad.init_tensor(x, y)
    tol = 1e-10
    fac = mesh.boundary_facets()
    ends = mesh.p[:, mesh.facets[:, fac]]  # (2, 2, nf)

    def on(coord: int, value: float) -> np.ndarray:
        return fac[np.all(np.abs(ends[coord] - value) < tol, axis=0)]

    return mesh.with_boundaries({
        "mirror0": on(0, 0.0), "mirror1": on(0, 0.5 * spec.L),
        "top": on(1, 0.0), "bottom": on(1, -1.0),
    })

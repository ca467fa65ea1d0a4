"""Finite-element cross-checks of the film-on-substrate theory (linear, Q2/P1disc).

Scaling: lengths by the reference film thickness, stresses by the film's shear modulus. The
mirror cell ``0 <= X1 <= L/2`` holds the film ``-1 < X2 < 0`` and a substrate layer of depth
``D`` and modulus ratio ``R`` on a rigid (bonded) base at ``X2 = -1 - D``; only a substrate of
finite depth can be meshed.

Notes
-----
Two independent checks of :mod:`outer.substrate` and of :mod:`outer.layer` on the bilayer:

- the **unstable-mode count** of the discrete tangent of the flat bilayer
  (:func:`outer.linear_fe.saddle_matrix` with a modulus per element,
  :func:`outer.fe.count_unstable_modes`), which must go from 0 to 1 at the wrinkling strain
  of period ``L`` (:func:`outer.substrate.wrinkling_strain`);
- the **regular surface strain** of a periodic row of top-face dipoles
  (:func:`outer.linear_fe.solve_regular` on the bilayer mesh), which fixes
  ``alpha = 1 / (a M)`` of the creases.

The mesh is a tensor product: ``n`` uniform rows across the film, rows in the substrate
growing geometrically (ratio ``_GROWTH``) from the film's row height up to elements as tall as
they are wide, and columns ``aspect`` times wider than the film's rows (flat reference elements:
the Q2/P1disc tangent then has no spurious surface modes below ~0.40,
:mod:`outer.cell_mesh`). An element row boundary lies on the interface ``X2 = -1``.
"""

from __future__ import annotations

import math

import numpy as np
from skfem import MeshQuad

from .cell_mesh import CellSpec
from .errors import ParameterError
from .fe import FixedPattern, MixedSpace, count_unstable_modes
from .linear_fe import dirichlet_dofs, saddle_matrix, solve_regular
from .prestress import check_period
from .substrate import Substrate

__all__ = ["bilayer_cell_mesh", "with_substrate", "element_modulus", "unstable_mode_counts",
           "regular_surface_strain_fe"]

_GROWTH = 1.25  # row-height ratio in the substrate


def bilayer_cell_mesh(L: float, depth: float, n: int, aspect: float = 4.0) -> MeshQuad:
    """Quad mesh of the film-on-substrate cell with boundaries ``mirror0``, ``mirror1``,
    ``top``, ``bottom`` (the rigid base) and the interface on a row boundary."""
    L = check_period(L)
    if isinstance(n, bool) or int(n) != n or n < 2:
        raise ParameterError(f"n = {n!r} must be an integer >= 2 (rows across the film)")
    D = Substrate(1.0, depth).depth
    h0 = 1.0 / n
    nx = max(1, int(math.ceil(n * L / (2 * aspect) - 1e-9)))
    x = np.linspace(0.0, 0.5 * L, nx + 1)
    y = np.concatenate([_rows(D, h0, 0.5 * L / nx, _GROWTH)[::-1], np.linspace(-1.0, 0.0, n + 1)[1:]])
    mesh = MeshQuad.init_tensor(x, y)
    tol = 1e-10
    fac = mesh.boundary_facets()
    ends = mesh.p[:, mesh.facets[:, fac]]

    def on(coord: int, value: float) -> np.ndarray:
        return fac[np.all(np.abs(ends[coord] - value) < tol, axis=0)]

    return mesh.with_boundaries({"mirror0": on(0, 0.0), "mirror1": on(0, 0.5 * L),
                                 "top": on(1, 0.0), "bottom": on(1, -1.0 - D)})


def element_modulus(mesh: MeshQuad, R: float) -> np.ndarray:
    """Shear modulus per element: 1 in the film (centroid above ``X2 = -1``), ``R`` below."""
    yc = mesh.p[1, mesh.t].mean(axis=0)
    return np.where(yc > -1.0, 1.0, Substrate(R).modulus)


def unstable_mode_counts(substrate: Substrate, L: float, eps_values, n: int = 8,
                         aspect: float = 4.0) -> list[int]:
    """Unstable modes of the flat bilayer's discrete tangent at each strain (mirror cell)."""
    if substrate.depth is None:
        raise ParameterError("the FE check needs a substrate of finite depth D")
    mesh = bilayer_cell_mesh(L, substrate.depth, n, aspect)
    mu = element_modulus(mesh, substrate.modulus)
    space = MixedSpace(mesh)
    pattern = FixedPattern(space.dofs, space.n)
    fixed = dirichlet_dofs(space, CellSpec(L, "bonded", n))
    p_index = np.arange(space.n_u, space.n)
    return [int(count_unstable_modes(saddle_matrix(space, pattern, e, mu), p_index, fixed))
            for e in eps_values]


def regular_surface_strain_fe(substrate: Substrate, eps: float, L: float, n: int = 64,
                              aspect: float = 4.0) -> float:
    """FE counterpart of :func:`outer.layer.regular_surface_strain` on the bilayer."""
    if substrate.depth is None:
        raise ParameterError("the FE check needs a substrate of finite depth D")
    mesh = bilayer_cell_mesh(L, substrate.depth, n, aspect)
    spec = CellSpec(L, "bonded", n, aspect)
    return solve_regular(spec, eps, mesh=mesh, modulus=element_modulus(mesh, substrate.modulus)
                         ).u11


def with_substrate(mesh: MeshQuad, depth: float, growth: float = _GROWTH,
                   h_max: float | None = None) -> MeshQuad:
    """``mesh`` of a film cell (bottom face ``X2 = -1``) with a substrate of depth ``D`` below.

    The substrate is a tensor-product block whose columns are the film's bottom-face nodes
    (so the meshes conform on the interface) and whose rows grow from the smallest bottom edge
    by ``growth`` up to ``h_max`` (default the largest bottom edge). Boundaries keep their
    names: ``mirror0``, ``mirror1``, ``top`` and ``bottom`` (now the base ``X2 = -1 - D``).
    """
    D = Substrate(1.0, depth).depth
    tol = 1e-12
    on_bottom = np.abs(mesh.p[1] + 1.0) < tol
    xb = np.unique(mesh.p[0, on_bottom])
    w = float(mesh.p[0].max())
    edges = np.diff(xb)
    rows = _rows(D, float(edges.min()), float(edges.max()) if h_max is None else h_max, growth)
    block = MeshQuad.init_tensor(xb, rows[::-1])
    pts = np.hstack([mesh.p, block.p])
    t = np.hstack([mesh.t, block.t + mesh.p.shape[1]])
    key = np.round(pts.T / 1e-11).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    joined = MeshQuad(pts[:, first].copy(), inv.ravel()[t].copy())
    fac = joined.boundary_facets()
    ends = joined.p[:, joined.facets[:, fac]]

    def on(coord: int, value: float) -> np.ndarray:
        return fac[np.all(np.abs(ends[coord] - value) < 1e-10, axis=0)]

    return joined.with_boundaries({"mirror0": on(0, 0.0), "mirror1": on(0, w),
                                   "top": on(1, 0.0), "bottom": on(1, -1.0 - D)})


def _rows(depth: float, h0: float, h_max: float, growth: float) -> np.ndarray:
    """Row boundaries from ``-1`` to ``-1 - depth``, heights ``h0 growth**i`` capped at ``h_max``."""
    heights, total, h = [], 0.0, h0
    while total + h < depth - 1e-12:
        heights.append(h)
        total += h
        h = min(h * growth, h_max)
    heights = np.array(heights + [depth - total])
    if heights.size > 1 and heights[-1] < 0.5 * heights[-2]:
        heights = np.append(heights[:-2], heights[-2] + heights[-1])
    return -1.0 - np.concatenate([[0.0], np.cumsum(heights)])

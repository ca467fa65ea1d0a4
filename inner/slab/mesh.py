"""Quad meshes of the periodic mirror cell of a slab, graded geometrically toward the creases.

Scaling: lengths by the reference slab thickness; reference coordinates, top face ``X2 = 0``,
bottom ``X2 = -1``; ``L`` is the reference period, the cell is ``0 <= X1 <= L/2``.

Notes
-----
Each crease point, ``P = (0, 0)`` at the top and ``P' = (L/2, -1)`` at the bottom (where the
bottom sulcus of the both-faces pattern sits), is the right-angle corner of a right triangle:
for ``1 <= L/2 <= 1.5`` the two halves of the cell cut by its diagonal, otherwise isosceles
with legs ``s = min(L/2, 1)``; each triangle is meshed as a self-similar fan about its
corner: "rings" are the segments parallel to its hypotenuse (the "diagonal") at fractions
``r_k = q**(k - n)`` of it, each split into ``n_seg`` equal pieces, with the ring ratio ``q``
chosen so that the cells between rings are near-square; the corner triangle ``r < r_min`` is a
fan of ``n_seg`` triangles. Between two isosceles fans lies a parallelogram, meshed as a
structured grid with the same ``n_seg`` pieces along the diagonals, so the fans see the same
angular resolution at every period (a single diagonal cut of a wide cell leaves few pieces near
the vertical below the top crease, and ``alpha_fe`` comes out far too low at long periods;
the measurements are in ``docs/slab_simulations.md``, "Measurements behind the choices").
Every cell is cut into four triangles by its centre and every triangle into three quads
(:func:`outer.fe.mesh.split_triangles`), the construction of the isolated-sulcus mesh, so the
element size is proportional to the distance from the corner, down to ``~(q - 1) r_min s``.
Meshes with the same ``n_seg`` but a smaller ``r_min`` coincide with coarser ones outside the
coarser ``r_min`` (rings are geometric from the diagonal inward).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from skfem import MeshQuad, MeshTri

from outer.errors import ParameterError
from outer.fe.mesh import graded_fan, split_triangles

__all__ = ["SlabMeshSpec", "slab_cell_mesh"]

WIDE = 1.5  # cells wider than this (L/2) get isosceles fans and a parallelogram between them
STRETCH = 4.0  # length / height of the parallelogram's cells


@dataclass(frozen=True)
class SlabMeshSpec:
    """Parameters of the graded mirror-cell mesh.

    Parameters
    ----------
    L
        Reference period (cell width ``L/2``).
    r_min
        Innermost ring fraction at the top crease (local size ``~(q - 1) r_min``, in thicknesses
        times the corner-to-diagonal distance).
    r_min_bottom
        The same at the bottom corner ``(L/2, -1)`` (small for a bottom sulcus, ~0.05 otherwise).
    n_seg
        Pieces of each ring (even, >= 2); sets the angular resolution at every scale.
    aspect
        Radial over tangential size of the ring cells.
    fan
        ``"auto"`` (the rule above) or ``"unit"``: isosceles fans with legs 1 whenever
        ``L/2 >= 1``, so that every such cell has the same mesh about its top crease (for
        ``1 < L/2 <= 1.5`` the parallelogram between the fans is then narrow; used by
        ``validation/unit_fan_cells.py``).
    """

    L: float = 2.0
    r_min: float = 1e-5
    r_min_bottom: float = 0.05
    n_seg: int = 8
    aspect: float = 1.0
    fan: str = "auto"

    def __post_init__(self):
        if not (math.isfinite(self.L) and self.L > 0):
            raise ParameterError(f"SlabMeshSpec.L = {self.L!r} must be a finite positive period")
        for name in ("r_min", "r_min_bottom"):
            v = getattr(self, name)
            if not (0 < v < 1):
                raise ParameterError(f"SlabMeshSpec.{name} = {v!r} must satisfy 0 < {name} < 1")
        if self.n_seg < 2 or self.n_seg % 2:
            raise ParameterError(f"SlabMeshSpec.n_seg = {self.n_seg!r} must be even and >= 2")
        if not self.aspect > 0:
            raise ParameterError("SlabMeshSpec.aspect must be positive")
        if self.fan not in ("auto", "unit"):
            raise ParameterError(f"SlabMeshSpec.fan = {self.fan!r} must be 'auto' or 'unit'")

    @property
    def legs(self) -> tuple[float, float]:
        """Horizontal and vertical legs of the fan triangles: ``(L/2, 1)`` (one diagonal cut)
        for ``1 <= L/2 <= 1.5``, else isosceles ``s = min(L/2, 1)`` with a parallelogram
        between the fans (see the module notes)."""
        w = 0.5 * self.L
        if self.fan == "unit" and w >= 1.0:
            return (1.0, 1.0)
        return (w, 1.0) if 1.0 <= w <= WIDE else (min(w, 1.0), min(w, 1.0))

    @property
    def unit_fan(self) -> bool:
        """True when the top crease sits in the isosceles fan with legs 1: the same mesh about
        the tip for every such cell (:mod:`inner.slab.tip_threshold`)."""
        return self.legs == (1.0, 1.0)

    @property
    def ratio(self) -> float:
        """Ring ratio ``q``: radial step ``(q - 1) r d`` equals ``aspect`` times the piece
        ``r |diag| / n_seg`` (``d`` the corner-to-diagonal distance)."""
        a, b = self.legs
        return math.exp(self.aspect * (a * a + b * b) / (a * b * self.n_seg))

    def radii(self, r_min: float) -> np.ndarray:
        """Ring fractions from ``q**-n <= r_min`` to 1."""
        q = self.ratio
        n = int(math.ceil(math.log(1.0 / r_min) / math.log(q) - 1e-9))
        return q ** (np.arange(n + 1) - n)

    def tip_size(self) -> float:
        """Smallest element edge at the top crease (thicknesses), about ``(q-1) r_min / 2``."""
        return 0.5 * (self.ratio - 1.0) * self.radii(self.r_min)[0] * min(1.0, 0.5 * self.L)


def _fan(P, A, B, radii, n_seg):
    """Triangles of the graded fan about corner ``P`` with the straight outer ring ``A -> B``
    in ``n_seg`` pieces (:func:`outer.fe.mesh.graded_fan`)."""
    P, A, B = (np.asarray(v, float) for v in (P, A, B))
    t = np.arange(n_seg + 1) / n_seg
    ring = (1 - t)[:, None] * (A - P) + t[:, None] * (B - P)  # (n_seg+1, 2) at r = 1
    return graded_fan(P, ring, radii)


def _parallelogram(A, B, v, n_seg, s):
    """Triangles of the parallelogram ``A + t (B - A) + sigma v`` (``0 <= t, sigma <= 1``):
    ``n_seg`` pieces along ``A -> B`` (matching the fans' diagonals) and cells ``STRETCH``
    times longer along ``v`` than the pieces' height ``s / n_seg``, each cut into four
    triangles by its centre. (Near-square skewed cells on the free top face give spurious
    unstable surface modes of Q2/P1disc below Biot's strain, as for the linear cell mesh of
    :mod:`outer.cell_mesh`; measured in ``docs/slab_simulations.md``.)"""
    A, B, v = (np.asarray(x, float) for x in (A, B, v))
    m = max(1, int(math.ceil(np.linalg.norm(v) * n_seg / (STRETCH * s))))
    t, sig = np.meshgrid(np.arange(n_seg + 1) / n_seg, np.arange(m + 1) / m, indexing="ij")
    pts = A + t.ravel()[:, None] * (B - A) + sig.ravel()[:, None] * v
    nid = lambda i, j: i * (m + 1) + j  # noqa: E731
    i, j = np.meshgrid(np.arange(n_seg), np.arange(m), indexing="ij")
    i, j = i.ravel(), j.ravel()
    c = np.column_stack([nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)])
    centre = pts.shape[0] + np.arange(c.shape[0])
    pts = np.vstack([pts, pts[c].mean(axis=1)])
    return pts, np.vstack([np.column_stack([c[:, k], c[:, (k + 1) % 4], centre]) for k in range(4)])


def slab_cell_mesh(spec: SlabMeshSpec) -> MeshQuad:
    """Graded quad mesh of the mirror cell with boundaries ``mirror0`` (``X1 = 0``),
    ``mirror1`` (``X1 = L/2``), ``top`` (``X2 = 0``) and ``bottom`` (``X2 = -1``).

    Examples
    --------
    >>> m = slab_cell_mesh(SlabMeshSpec(L=2.0, r_min=1e-2, n_seg=4))
    >>> sorted(m.boundaries)
    ['bottom', 'mirror0', 'mirror1', 'top']
    """
    w = 0.5 * spec.L
    a, b = spec.legs
    p1, t1 = _fan((0.0, 0.0), (0.0, -b), (a, 0.0), spec.radii(spec.r_min), spec.n_seg)
    p2, t2 = _fan((w, -1.0), (w, -1.0 + b), (w - a, -1.0), spec.radii(spec.r_min_bottom), spec.n_seg)
    parts = [(p1, t1), (p2, t2)]
    v = np.array([w - a, b - 1.0])  # from the top fan's diagonal to the bottom fan's
    if np.linalg.norm(v) > 1e-12:
        parts.append(_parallelogram((0.0, -b), (a, 0.0), v, spec.n_seg, a))
    pts = np.vstack([p for p, _ in parts])
    offs = np.cumsum([0] + [p.shape[0] for p, _ in parts[:-1]])
    tri = np.vstack([t + o for (_, t), o in zip(parts, offs)])
    # merge the coincident diagonal nodes
    key = np.round(pts / 1e-12).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    pts_u = pts[first]
    tri = inv[tri]
    # snap boundary coordinates exactly
    for c, vals in ((0, (0.0, w)), (1, (0.0, -1.0))):
        for v in vals:
            pts_u[np.abs(pts_u[:, c] - v) < 1e-12, c] = v
    area = 0.5 * ((pts_u[tri[:, 1], 0] - pts_u[tri[:, 0], 0]) * (pts_u[tri[:, 2], 1] - pts_u[tri[:, 0], 1])
                  - (pts_u[tri[:, 2], 0] - pts_u[tri[:, 0], 0]) * (pts_u[tri[:, 1], 1] - pts_u[tri[:, 0], 1]))
    tri[area < 0] = tri[area < 0][:, ::-1]
    mesh = split_triangles(MeshTri(pts_u.T.copy(), tri.T.copy()))
    return _tag(mesh, w)


def _tag(mesh: MeshQuad, w: float) -> MeshQuad:
    tol = 1e-12
    fac = mesh.boundary_facets()
    ends = mesh.p[:, mesh.facets[:, fac]]

    def on(c, v):
        return fac[np.all(np.abs(ends[c] - v) < tol, axis=0)]

    return mesh.with_boundaries({"mirror0": on(0, 0.0), "mirror1": on(0, w), "top": on(1, 0.0), "bottom": on(1, -1.0)})

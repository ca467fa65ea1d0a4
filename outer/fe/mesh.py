"""Quadrilateral meshes graded geometrically toward a point (the crease tip).

Scaling: lengths in whatever unit the caller uses (the inner solver uses the domain radius).

The mesh of the quarter disc ``{X1 > 0, X2 < 0, |X| < R}`` is self-similar: rings of radii
``r_k = R q**-(n - k)`` split into ``n_theta`` angular sectors, with ``q = exp(aspect * pi /
(2 n_theta))`` so that each quad has radial/angular size ratio ``aspect``. The disc ``|X| <
r_min`` is filled by ``n_theta / 2`` convex quads meeting at the origin. Element size is then
proportional to the distance from the origin (``~ (q - 1) r``) down to ``r_min``: the geometric
grading toward the crease tip that the literature uses, with the same angular resolution at
every scale (the tip field is self-similar).

Boundaries are named from the geometry (:func:`tag_quarter_disc`), so a mesh built with a
smaller ``r_min`` (finer tip) carries the same names; nothing here relies on refinement
keeping tags.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from skfem import MeshQuad, MeshTri

from ..errors import ParameterError

__all__ = ["QuarterDiscSpec", "graded_fan", "graded_quarter_disc", "graded_triangles", "split_triangles",
           "tag_quarter_disc"]


@dataclass(frozen=True)
class QuarterDiscSpec:
    """Parameters of a graded quarter-disc mesh.

    Parameters
    ----------
    R
        Outer radius.
    r_min
        Radius of the innermost ring (local element size near the tip is about
        ``(q - 1) r_min``); rounded down to ``R q**-n`` with integer ``n``.
    n_theta
        Angular sectors over the quarter (even, >= 2).
    aspect
        Radial over angular element size (1 gives near-square quads).
    """

    R: float = 1.0
    r_min: float = 1e-5
    n_theta: int = 8
    aspect: float = 1.0

    def __post_init__(self):
        if not (self.R > 0 and 0 < self.r_min < self.R):
            raise ParameterError(f"need 0 < r_min < R, got r_min={self.r_min}, R={self.R}")
        if self.n_theta < 2 or self.n_theta % 2:
            raise ParameterError(f"n_theta must be even and >= 2, got {self.n_theta}")
        if not self.aspect > 0:
            raise ParameterError(f"aspect must be positive, got {self.aspect}")

    @property
    def ratio(self) -> float:
        """Geometric ring ratio ``q``."""
        return math.exp(self.aspect * math.pi / (2 * self.n_theta))

    @property
    def n_rings(self) -> int:
        """Number of rings between ``r_min`` and ``R``."""
        return int(math.ceil(math.log(self.R / self.r_min) / math.log(self.ratio) - 1e-9))

    def radii(self) -> np.ndarray:
        """Ring radii from the innermost ``R q**-n`` to ``R``."""
        n = self.n_rings
        return self.R * self.ratio ** (np.arange(n + 1) - n)


def split_triangles(mt: MeshTri) -> MeshQuad:
    """Split every triangle into three quads (vertex, two edge midpoints, centroid)."""
    p, t, nv = mt.p, mt.t, mt.p.shape[1]
    nf, nt = mt.facets.shape[1], t.shape[1]
    P = np.hstack([p, p[:, mt.facets].mean(axis=1), p[:, t].mean(axis=1)])
    m01, m12, m02 = nv + mt.t2f[0], nv + mt.t2f[1], nv + mt.t2f[2]
    g = nv + nf + np.arange(nt)
    Q = np.hstack([np.vstack([t[0], m01, g, m02]), np.vstack([t[1], m12, g, m01]), np.vstack([t[2], m02, g, m12])])
    return MeshQuad(P, _ccw(P, Q))


def _ccw(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    x = P[:, Q]
    area = 0.5 * np.sum(x[0] * np.roll(x[1], -1, 0) - np.roll(x[0], -1, 0) * x[1], axis=0)
    Q = Q.copy()
    Q[:, area < 0] = Q[::-1][:, area < 0]
    return Q


def graded_fan(P, ring: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points and triangles of a self-similar fan about the corner ``P``.

    Parameters
    ----------
    P
        The corner (2,).
    ring
        (n + 1, 2) offsets from ``P`` of the outer ring's points (at scale 1), in order.
    radii
        Increasing scale factors of the rings (the last usually 1).

    Returns
    -------
    pts, tris
        (n_pts, 2) points: ``P``, then ring ``k`` at ``P + radii[k] ring``, then the centres of
        the cells between consecutive rings; (n_tri, 3) triangles: the ``n`` of the innermost
        fan, then each cell cut into four by its centre (orientation not normalised).
    """
    P = np.asarray(P, float)
    n = ring.shape[0] - 1
    pts = np.vstack([P[None, :]] + [P + r * ring for r in radii])
    nid = lambda k, j: 1 + k * (n + 1) + j  # noqa: E731
    k, j = np.meshgrid(np.arange(len(radii) - 1), np.arange(n), indexing="ij")
    k, j = k.ravel(), j.ravel()
    c = np.column_stack([nid(k, j), nid(k + 1, j), nid(k + 1, j + 1), nid(k, j + 1)])
    centre = pts.shape[0] + np.arange(c.shape[0])
    pts = np.vstack([pts, pts[c].mean(axis=1)])
    tris = [np.column_stack([c[:, i], c[:, (i + 1) % 4], centre]) for i in range(4)]
    fan = np.column_stack([np.zeros(n, dtype=int), nid(0, np.arange(n)), nid(0, np.arange(n) + 1)])
    return pts, np.vstack([fan] + tris)


def graded_triangles(spec: QuarterDiscSpec) -> MeshTri:
    """Graded triangle mesh of the quarter disc: polar rings (:func:`graded_fan` about the
    origin), each cell cut in 4 by its centre."""
    nt = spec.n_theta
    theta = -0.5 * math.pi + 0.5 * math.pi * np.arange(nt + 1) / nt
    ring = np.column_stack([np.cos(theta), np.sin(theta)])
    ring[0, 0] = ring[-1, 1] = 0.0  # exactly on the mirror and on the surface
    pts, t = graded_fan(np.zeros(2), ring, spec.radii())
    return MeshTri(pts.T.copy(), _ccw(pts.T, t.T))


def graded_quarter_disc(spec: QuarterDiscSpec) -> MeshQuad:
    """Graded quad mesh of the quarter disc with boundaries ``mirror``, ``surface``, ``far``.

    Built by splitting each triangle of :func:`graded_triangles` into three quads (the surface
    layer of such meshes is free of the mesh-scale surface modes that a plain polar quad mesh
    shows under compression with Q2/P1disc; see ``tests/inner/test_fe_stability.py``).
    ``mirror`` is ``X1 = 0``, ``surface`` is ``X2 = 0`` and ``far`` the outer polygonal arc
    ``|X| = R``. The origin is node 0.

    Examples
    --------
    >>> m = graded_quarter_disc(QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4))
    >>> sorted(m.boundaries)
    ['far', 'mirror', 'surface']
    """
    return tag_quarter_disc(split_triangles(graded_triangles(spec)), spec.R)


def tag_quarter_disc(mesh: MeshQuad, R: float) -> MeshQuad:
    """Name the boundary facets of a quarter disc from geometry; returns a new mesh."""
    tol = 1e-9 * R
    fac = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, fac]].mean(axis=1)
    ends = mesh.p[:, mesh.facets[:, fac]]  # (2, 2 ends, nf)
    on_mirror = np.all(np.abs(ends[0]) < tol, axis=0)
    on_surface = np.all(np.abs(ends[1]) < tol, axis=0)
    on_far = ~(on_mirror | on_surface) & (np.hypot(mid[0], mid[1]) > 0.5 * R)
    return mesh.with_boundaries(
        {"mirror": fac[on_mirror], "surface": fac[on_surface], "far": fac[on_far]}
    )

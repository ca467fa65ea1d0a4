"""The self-similar predictor of the tip-depth continuation.

Scaling: lengths by the reference slab thickness; ``h`` the top crease's tip depth.

Notes
-----
Near its tip a crease of depth ``h`` is the scale-free sulcus plus corrections of relative size
``O(h)``: the displacement perturbation ``w = u - u_r`` is ``h W(X/h)`` and the pressure
perturbation ``P(X/h)``, with ``W = W_0 + h W_1 + ...`` (``X`` about the crease point; a bottom
sulcus, for ``faces='both'``, the same about its own). The fan about the crease
(:mod:`inner.slab.mesh`) is self-similar with ring ratio ``q`` and the depth grid steps by
powers of ``q``, so within the fan ``X -> X / rho`` (``rho = h'/h = q**k``) maps nodes onto nodes
and elements onto elements (the P1disc pressure coefficients, in the element's own scaled
basis, carry over unchanged). The predictor is the secant in the scaled variables,
``W_(k+1) = W_k + t (W_k - W_(k-1))`` with ``t = (h_(k+1) - h_k) / (h_k - h_(k-1))``:

    w_(k+1)(X) = (1 + t) rho w_k(X / rho) - t rho_2 w_(k-1)(X / rho_2),

``rho = h_(k+1) / h_k``, ``rho_2 = h_(k+1) / h_(k-1)`` (pressures without the factors ``rho``).
The scale-free part is mapped exactly and the secant extrapolates only the ``O(h)`` deviation;
the crease's far field, a dipole ``~ h**2 / r``, is mapped correctly too. The strain is the
secant in ``h**2`` (``eps - eps_c ~ h**2 / alpha``), the active contact set the mapped one. Where
a node or element has no image (outside the fan, inside its innermost ring) or when ``rho`` is
not a power of ``q`` (an inserted midpoint), the plain secant of the state is used there; when
only ``h_(k-1)`` is off the grid, the scaled state ``rho w_k(X / rho)`` alone.

Measured on the sliding slab at ``L = 2`` (full resolution, docs/performance.md): the first
scaled residual of a depth step falls from 1.5 (plain secant) to 0.14, a step takes 3 Newton
iterations and the chord step instead of 5 and the chord step, and steps of ``q**2``, where the
plain secant fails, converge as fast.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.continuation import State

__all__ = ["SimilarityMaps", "SimilarityPredictor", "predict"]


class SimilarityMaps:
    """The node and element correspondences ``X -> C + (X - C) / rho`` of a cell's crease
    fans (about the top crease point ``C = (0, 0)``, and for ``faces='both'`` about the bottom
    one, ``(L/2, -1)``, whose sulcus is the top one's image), for ``rho`` a power of the ring
    ratio (built on first use, kept per power)."""

    def __init__(self, cell):
        from scipy.spatial import cKDTree

        s = cell.space
        mesh = cell.mesh
        self.cell = cell
        self.q = mesh.ratio
        self.legs = mesh.legs
        # (corner, orientation of the fan's legs, innermost ring fraction)
        self.fans = [(np.array([0.0, 0.0]), np.array([1.0, -1.0]), float(mesh.radii(mesh.r_min)[0]))]
        if cell.faces == "both":
            self.fans.append((np.array([cell.w, -1.0]), np.array([-1.0, 1.0]),
                              float(mesh.radii(mesh.r_min_bottom)[0])))
        self.node_x = s.node_x
        self.centroids = np.einsum("ieq,eq->ie", s.xq, s.dx) / s.elem_area
        self._trees = (cKDTree(self.node_x.T), cKDTree(self.centroids.T))
        self._maps: dict[int, tuple] = {}

    def power(self, rho: float) -> int | None:
        """``k`` with ``rho = q**k`` (to 1e-9), or None."""
        k = math.log(rho) / math.log(self.q)
        n = round(k)
        return n if n != 0 and abs(k - n) < 1e-9 else None

    def _in_fan(self, X: np.ndarray, fan) -> np.ndarray:
        """Points of the fan's self-similar rings (its corner triangle and its outer edge left
        out: the edge, for two fans, is shared)."""
        C, o, inner = fan
        Y = o[:, None] * (X - C[:, None])  # legs along +Y1 and +Y2
        f = Y[0] / self.legs[0] + Y[1] / self.legs[1]  # the ring fraction (rings are f = q**-k)
        return (Y[0] >= -1e-14) & (Y[1] >= -1e-14) & (f < 1.0 - 1e-12) & (f >= inner * (1 - 1e-9))

    def _match(self, tree, X: np.ndarray, rho: float) -> tuple[np.ndarray, np.ndarray]:
        ok = np.zeros(X.shape[1], bool)
        src = np.zeros(X.shape[1], int)
        for fan in self.fans:
            C = fan[0][:, None]
            P = C + (X - C) / rho
            d, j = tree.query(P.T)
            hit = (d <= 1e-8 * np.hypot(*(P - C))) & self._in_fan(X, fan) & self._in_fan(P, fan)
            ok |= hit
            src[hit] = j[hit]
        return ok, src

    def get(self, rho: float) -> tuple | None:
        """``(node_ok, node_src, elem_ok, elem_src)`` of the map for ``rho``, or None when
        ``rho`` is not a power of ``q``."""
        k = self.power(rho)
        if k is None:
            return None
        if k not in self._maps:
            exact = self.q ** k
            self._maps[k] = (*self._match(self._trees[0], self.node_x, exact),
                             *self._match(self._trees[1], self.centroids, exact))
        return self._maps[k]


def _mapped(space, w: np.ndarray, m: tuple, factor: float, out: np.ndarray, ok_n, ok_e) -> np.ndarray:
    """Add ``factor`` times the mapped ``w`` (displacements also times ``rho`` by the caller's
    ``factor``) on the nodes ``ok_n`` and elements ``ok_e`` of ``out`` (full vectors)."""
    node_ok, node_src, elem_ok, elem_src = m
    n = space.n_scalar
    ou, op = out[: space.n_u].reshape(n, 2), out[space.n_u:].reshape(-1, 3)
    wu, wp = w[: space.n_u].reshape(n, 2), w[space.n_u:].reshape(-1, 3)
    ou[ok_n] += factor[0] * wu[node_src[ok_n]]
    op[ok_e] += factor[1] * wp[elem_src[ok_e]]
    return out


def predict(cell, maps: SimilarityMaps, st: State, prev: State, h_new: float) -> State:
    """The guess for the equilibrium at tip depth ``h_new`` from the converged states ``st``
    and ``prev`` at two other depths (module notes)."""
    s = cell.space
    h, hp = cell.h(st), cell.h(prev)
    rho, t = h_new / h, (h_new - h) / (h - hp)
    eps = st.eps + (h_new**2 - h**2) * (st.eps - prev.eps) / (h**2 - hp**2)
    w_k = st.z - cell.reference_field(st.eps)
    w_p = prev.z - cell.reference_field(prev.eps)
    w = w_k + t * (w_k - w_p)  # the plain secant, kept where the map has no image
    m1, m2 = maps.get(rho), maps.get(h_new / hp)
    if m1 is not None:  # with m2 the scaled secant, without it the scaled state alone
        ok_n, ok_e = (m1[0] & m2[0], m1[2] & m2[2]) if m2 is not None else (m1[0], m1[2])
        n = s.n_scalar
        w[: s.n_u].reshape(n, 2)[ok_n] = 0.0
        w[s.n_u:].reshape(-1, 3)[ok_e] = 0.0
        if m2 is None:
            _mapped(s, w_k, m1, (rho, 1.0), w, ok_n, ok_e)
        else:
            _mapped(s, w_k, m1, ((1 + t) * rho, 1 + t), w, ok_n, ok_e)
            _mapped(s, w_p, m2, (-t * h_new / hp, -t), w, ok_n, ok_e)
    active = st.active.copy()
    if m1 is not None:
        nodes = cell.contact.nodes
        where = np.full(s.n_scalar, -1)
        where[nodes] = np.arange(nodes.size)
        src = where[m1[1][nodes]]
        ok = m1[0][nodes] & (src >= 0)
        active[ok] = st.active[src[ok]]
    return State(cell.reference_field(eps) + w, float(eps), active)


class SimilarityPredictor:
    """The predictor of a crease's tip-depth continuation on ``cell``
    (:func:`inner.slab.branch.trace_depths`): :func:`predict` from two converged states where
    the depth ratio is a power of the ring ratio, else None (the continuation's own guess).
    (From one state alone, the scaled state at the strain ``eps_c + (eps - eps_c) rho**2``,
    ``eps_c`` estimated from its energy zero, converges in 7 iterations to a contact set one
    node short of the one reached from the pinned state itself, and the branch that follows
    needs 6 iterations a point instead of 4: measured on the sliding slab at ``L = 2``.)"""

    def __init__(self, cell):
        self.cell = cell
        self.maps = SimilarityMaps(cell)

    def __call__(self, st: State, prev: State | None, h_new: float) -> State | None:
        h = self.cell.h(st)
        if prev is None or not h > 0 or self.maps.get(h_new / h) is None:
            return None
        return predict(self.cell, self.maps, st, prev, h_new)

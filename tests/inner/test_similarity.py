"""The self-similar predictor of the tip-depth continuation (inner.slab.similarity)."""

import numpy as np
import pytest

from inner.core.continuation import State
from inner.slab.cell import SlabCell
from inner.slab.mesh import SlabMeshSpec
from inner.slab.similarity import SimilarityMaps, predict


@pytest.fixture(scope="module", params=["one", "both"])
def cell(request):
    support = "free" if request.param == "both" else "sliding"
    return SlabCell(support, SlabMeshSpec(L=2.0, r_min=1e-3, r_min_bottom=1e-3, n_seg=4), request.param)


def _field(cell, W, h):
    """A crease-like state: the perturbation ``h W(Y / h)`` about the nearer crease point, and a
    pressure perturbation ``P(Y / h)`` read at the element centroids (constant per element)."""
    s = cell.space
    z = cell.reference_field(0.35)
    corners = [np.zeros(2)] + ([np.array([cell.w, -1.0])] if cell.faces == "both" else [])

    def local(X):
        d = np.stack([np.hypot(*(X - c[:, None])) for c in corners])
        return X - np.stack(corners, axis=1)[:, np.argmin(d, axis=0)]

    Y = local(s.node_x)
    z[: s.n_u] += (h * W(Y / h)).T.ravel()
    c = np.einsum("ieq,eq->ie", s.xq, s.dx) / s.elem_area
    z[s.p_dofs[:, 0]] += W(local(c) / h)[0]
    z[cell.depth_dof] = -h
    return State(z, 0.35, np.zeros(cell.contact.nodes.size, bool))


def W(xi):
    """A smooth scale-free field (any will do)."""
    r = np.hypot(*xi)
    return np.stack([np.sin(xi[0]) / (1 + r), np.cos(xi[1]) * np.exp(-0.1 * r)])


def test_maps_take_ring_nodes_to_ring_nodes(cell):
    # reason: within a fan the rings are geometric with ratio q, so X -> C + (X - C) / q**k
    # lands on a node (to round-off, 1e-8 relative to the distance from the crease point) for
    # every node whose image stays in the fan; on this mesh most nodes of the fan qualify
    maps = SimilarityMaps(cell)
    X = cell.space.node_x
    for k in (1, -1, 2):
        ok, src, eok, esrc = maps.get(maps.q ** k)
        assert ok.sum() > 0.3 * X.shape[1] / len(maps.fans)  # measured 0.45-0.55 of the nodes
        top = ok & (np.hypot(*X) < 0.5)
        err = np.hypot(*(X[:, src[top]] - X[:, top] / maps.q ** k)) / np.hypot(*(X[:, top] / maps.q ** k))
        assert err.max() < 1e-8
    assert maps.get(1.01 * maps.q) is None  # not a power of q: no map


def test_predictor_is_exact_on_a_scale_free_field(cell):
    # reason: for w = h W(Y/h) the scaled variables do not change with h, so the secant in
    # them gives h' W(Y/h') exactly on every node and element the maps reach (round-off), for
    # a step of q and of q**2 (the deep part of the depth grid)
    maps = SimilarityMaps(cell)
    q = maps.q
    h0 = 0.02
    prev, st = _field(cell, W, h0), _field(cell, W, h0 * q)
    for k in (1, 2):
        h_new = h0 * q ** (1 + k)
        guess = predict(cell, maps, st, prev, h_new)
        exact = _field(cell, W, h_new)
        ok, _, eok, _ = maps.get(q ** k)
        ok2, _, eok2, _ = maps.get(q ** (k + 1))
        nodes, elems = ok & ok2, eok & eok2
        s = cell.space
        du = (guess.z - exact.z)[: s.n_u].reshape(-1, 2)[nodes]
        dp = (guess.z - exact.z)[s.p_dofs[:, 0]][elems]
        assert np.abs(du).max() < 1e-12 * h_new
        assert np.abs(dp).max() < 1e-12
        assert nodes.sum() > 0.2 * s.n_scalar / len(maps.fans)

"""Graded quarter-disc meshes and the Q2/P1disc space."""

import math

import numpy as np

from outer.fe.mesh import QuarterDiscSpec, graded_quarter_disc
from outer.fe.space import MixedSpace


def test_grading_and_named_boundaries():
    # reason: tip size must follow r_min (geometric grading) and the names must exist on
    # every mesh of the family (finer tips are new meshes, tagged from geometry)
    for r_min in (1e-3, 1e-6):
        spec = QuarterDiscSpec(R=1.0, r_min=r_min, n_theta=4, aspect=1.5)
        m = graded_quarter_disc(spec)
        assert set(m.boundaries) == {"mirror", "surface", "far"}
        s = MixedSpace(m)
        near = s.elem_h[np.hypot(*s.xq.mean(axis=2)) < 2 * r_min]
        assert near.max() < 2 * r_min and near.min() > 0.05 * r_min
        # surface and mirror each run from the origin to R
        for name, axis in (("surface", 0), ("mirror", 1)):
            xs = m.p[axis, np.unique(m.facets[:, m.boundaries[name]])]
            assert abs(abs(xs).max() - 1.0) < 1e-12 and abs(xs).min() == 0.0


def test_space_reproduces_quadratics_and_area():
    # reason: Q2 is exact for quadratic fields (gradients at quadrature points to round-off);
    # the P1disc basis has the element centroid mean; the area is that of the inscribed polygon
    spec = QuarterDiscSpec(R=1.0, r_min=1e-2, n_theta=4)
    s = MixedSpace(graded_quarter_disc(spec))
    X = s.node_x
    u = np.stack([X[0] ** 2 - 3 * X[0] * X[1], 2 * X[1] ** 2 + X[0]])
    z = np.zeros(s.n)
    z[: s.n_u] = u.T.ravel()
    G = s.grad_u(z)
    x, y = s.xq
    assert np.abs(G[0, 0] - (2 * x - 3 * y)).max() < 1e-10
    assert np.abs(G[1, 1] - 4 * y).max() < 1e-10
    assert np.abs(G[1, 0] - 1.0).max() < 1e-10
    assert abs(np.sum(s.psi[:, 1] * s.dx)) < 1e-12
    polygon = 0.5 * spec.n_theta * math.sin(math.pi / (2 * spec.n_theta))
    assert abs(s.dx.sum() - polygon) < 1e-12

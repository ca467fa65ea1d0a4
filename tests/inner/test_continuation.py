"""Continuation on the slab cell: the buckled branch of the free slab (it must start at the
linear flexural threshold) and pseudo-arclength against tip-depth control (same branch)."""

import numpy as np
import pytest

from inner.slab.branch import trace_arclength
from inner.slab.buckled import BuckledSpec, buckled_branch, trough_strain
from outer.errors import ParameterError


@pytest.fixture(scope="module")
def short_buckled():
    return buckled_branch(BuckledSpec(L=2.4, h_min=2e-3, h_max=1e-2, n_points=4))


def test_buckled_branch_starts_at_linear_threshold(short_buckled):
    # reason: the branch bifurcates from the flat state at the flexural strain of the spectral
    # linear theory; its amplitude obeys eps - eps_b ~ -c h^2 (a pitchfork), so a quadratic fit
    # of eps(h) must extrapolate to eps_b within 3e-4 (the mesh's threshold error measured in
    # test_slab_cell is ~1e-3 at n_seg 4; this mesh is finer) and the branch is subcritical
    r = short_buckled
    h = np.array([p.h for p in r.points])
    eps = np.array([p.eps for p in r.points])
    c = np.polyfit(h**2, eps, 1)
    assert abs(c[1] - r.eps_buckling) < 3e-4
    assert c[0] < 0
    assert all(p.n_active == 0 for p in r.points)  # a smooth flexure: no fold, no contact


def test_trough_strain_of_flat_state_is_the_applied_strain(short_buckled):
    # reason: the one-sided Q2 difference is exact for the linear homogeneous field
    cell = short_buckled.cell
    assert trough_strain(cell, cell.homogeneous(0.3)) == pytest.approx(0.3, abs=1e-12)


def test_arclength_follows_the_depth_controlled_branch(short_buckled):
    # reason: pseudo-arclength and tip-depth control solve the same discrete equations; every
    # arclength point must be an equilibrium of the depth-controlled problem at its own h
    # (re-solving moves eps by < 1e-9) and satisfy its arclength condition (step lengths in the
    # scaled (h, eps) plane equal to the requested ds within 1e-6 relative)
    r = short_buckled
    c = r.cell
    ds = 2e-3
    pts, sts = trace_arclength(c, r.states[0], r.states[1], 3, ds)
    assert len(pts) == 3
    sigma = abs(r.points[1].eps - r.points[0].eps) / abs(r.points[1].h - r.points[0].h)
    chain = [r.points[0], r.points[1]] + pts
    for k in range(2, len(chain)):
        a, b, p = chain[k - 2], chain[k - 1], chain[k]
        t = np.array([b.h - a.h, (b.eps - a.eps) / sigma])
        t /= np.linalg.norm(t)
        step = t @ np.array([p.h - b.h, (p.eps - b.eps) / sigma])
        assert step == pytest.approx(ds, rel=1e-6)
    for p, st in zip(pts, sts):
        assert abs(c.solve(st, depth=p.h).eps - p.eps) < 1e-9


def test_buckled_branch_refuses_a_slab_that_does_not_buckle():
    # reason: a very short period has no flexural threshold below Biot's strain: the call
    # must say so instead of tracing nothing
    with pytest.raises(ParameterError, match="does not buckle"):
        buckled_branch(BuckledSpec(L=0.2))

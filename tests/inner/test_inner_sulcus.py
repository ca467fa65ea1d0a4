"""The isolated sulcus on a coarse graded mesh: nucleation, contact, branch, tip.

One module-scoped nucleation (about 10-20 s) feeds all tests.
"""

import numpy as np
import pytest

from inner.sulcus.branch import fit_eps_c, follow_branch, nucleate, relax, surface_penetration, transfer
from inner.sulcus.multipole import tip_pressure_log_coefficient
from inner.sulcus.domain import SulcusDomain
from outer.fe.mesh import QuarterDiscSpec
from outer.fe.stability import count_unstable_modes


@pytest.fixture(scope="module")
def branch():
    seed = SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5))
    st0 = relax(seed, nucleate(seed, 0.36, n_push=15, n_hold=3, n_release=8, n_relax=5))
    dom = SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=4, aspect=1.5))
    st = relax(dom, transfer(st0, seed, dom))
    pts, states = follow_branch(dom, st, [0.04, 0.03, 0.02, 0.015, 0.01])
    return dom, pts, states


def test_crease_contact_is_exact_and_compressive(branch):
    # reason: the active set pins contact nodes exactly (no penalty), reactions must push the
    # surface away from the mirror (>= 0) and the penetration between nodes (quadratic edges)
    # stays below 0.5% of the tip depth on this coarse mesh (measured ~0.26%)
    dom, pts, states = branch
    for p, st in zip(pts, states):
        X1 = dom.space.node_x[0, dom.contact_nodes]
        gap = X1 + st.z[2 * dom.contact_nodes]
        assert st.active.sum() > 3
        assert gap.min() > -1e-12
        assert np.all(st.result.contact_force[st.active] >= 0.0)
        assert surface_penetration(dom, st) < 5e-3 * p.h


def test_branch_static_check(branch):
    # reason: undamped equilibrium (tiny scaled residual), no inversion, and the scaling law
    # of a finite domain: eps - eps_c ~ k h^2 (+ O(h^4)) with k > 0 (supercritical in a
    # displacement-controlled disc); a quadratic in h^2 must leave residuals < 3e-4 (the
    # mesh-phase scatter of this coarse self-similar mesh, ring ratio 1.8, is ~2e-4)
    dom, pts, states = branch
    assert all(st.result.history[-1]["res"] < 1e-8 for st in states)
    assert all(dom.model.min_det(st.z) > 0.1 for st in states)
    h = np.array([p.h for p in pts])
    eps = np.array([p.eps for p in pts])
    ec, se, coef = fit_eps_c(h, eps, degree=2)
    assert coef[1] > 0 and se < 5e-4
    assert np.abs(eps - (coef[0] + coef[1] * h**2 + coef[2] * h**4)).max() < 3e-4
    # literature eps_c ~ 0.354 (Hong et al. 2009; paper 35.3%): a coarse mesh must land near it
    assert abs(ec - 0.354) < 0.004


def test_depth_controlled_state_is_stable(branch):
    # reason: with the tip depth held (bordered control), the creased equilibrium must be a
    # local energy minimum on this coarse mesh: no unstable mode of the constrained tangent
    dom, pts, states = branch
    st = states[2]
    K = dom.model.tangent(st.z)
    fixed = np.concatenate([dom.dirichlet, 2 * dom.contact_nodes[st.active], [1]])
    assert count_unstable_modes(K, np.arange(dom.space.n_u, dom.space.n), fixed) == 0


def test_tip_gradient_bounded_pressure_logarithmic(branch):
    # reason: paper (citing Silling): |grad u| bounded, p ~ c ln r at the tip. The log slope
    # must be the same on two decades of r (within 3%) and |grad u| of order one
    dom, pts, states = branch
    st = states[-1]
    c1, g1 = tip_pressure_log_coefficient(dom, st, (1e-3, 1e-2))
    c2, g2 = tip_pressure_log_coefficient(dom, st, (1e-2, 1e-1))
    assert abs(c1 - c2) < 0.03 * abs(c2)
    assert c1 < 0 and g1 < 5.0

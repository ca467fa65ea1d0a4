"""The finite-domain (image) correction of the dipole strength (:mod:`inner.sulcus.domain_correction`).

Cheap: one linear solve on a coarse mesh (~1 s) plus the committed full-mode cache.
"""

import numpy as np
import pytest

from inner import cache
from inner.sulcus.domain_correction import corrected_dipole, dirichlet_image, dirichlet_image_coefficients, local_strain
from inner.sulcus.multipole import dipole_from_energy_slope
from inner.sulcus.domain import SulcusDomain
from outer.fe.mesh import QuarterDiscSpec
from outer.halfspace import homogeneous_solution

EPS = 0.3525


@pytest.fixture(scope="module")
def coarse():
    return SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5))


@pytest.fixture(scope="module")
def finest_row():
    return cache.load()["convergence"][-1]


def test_image_of_dipole_is_a_regular_field_with_a_translation(coarse):
    # reason: the image of F_-1 in the unit quarter disc (arc data -F_-1, face free) is a
    # regular field; its degree-0 part (u2 at the origin) must equal the degree-0 coefficient
    # of a least-squares fit by the regular families 0..8 in the interior (|X| < 0.6), and it
    # is about -1.23 (mesh sequence -1.242 / -1.232 / -1.229 / -1.227 for n_theta 4/6/8/12),
    # the degree-1 (strain) part about -3.1
    dom = coarse
    c = dirichlet_image_coefficients(dom, EPS)
    assert c.d0 == pytest.approx(-1.23, abs=0.03) and c.d1 == pytest.approx(-3.1, abs=0.15)
    du = dirichlet_image(dom, EPS)
    u = dom.space.u_of(du)
    X = dom.space.node_x
    far = dom.far_nodes
    assert np.allclose(u[:, far], -homogeneous_solution(-1, X[:, far], EPS).u, atol=1e-12)
    r = np.hypot(X[0], X[1])
    sel = (r < 0.6) & (r > 1e-3)
    cols = [homogeneous_solution(m, X[:, sel], EPS).u for m in range(9)]
    A = np.stack([np.concatenate(cc) for cc in cols], axis=1)
    coef, *_ = np.linalg.lstsq(A, np.concatenate(u[:, sel]), rcond=None)
    assert coef[0] == pytest.approx(c.d0, rel=2e-3)
    assert coef[1] == pytest.approx(c.d1, rel=2e-2)


def _raw_and_corrected(row, dom):
    h = np.array(row["energy_depths"])
    eps = np.array([p["eps"] for p in row["branch"]])
    a_raw = np.array([dipole_from_energy_slope(k, e) for k, e in zip(row["energy_slope_over_h2"], eps)])
    if "image_d0" in row:  # computed on the same mesh by inner.sulcus.inner_constants
        d0, d1 = np.array(row["image_d0"]), np.array(row["image_d1"])
    else:  # coarse-mesh image (d0 1.2% off the fine-mesh value)
        c = dirichlet_image_coefficients(dom, float(np.mean(eps)))
        d0, d1 = np.full(h.shape, c.d0), np.full(h.shape, c.d1)
    return h, eps, a_raw, corrected_dipole(a_raw, h, d0), d0, d1


def test_effective_depth_removes_the_domain_size_drift_of_a(finest_row, coarse):
    # reason: the O(h/R) drift of the dipole (-1.192 at R/h = 25 ... -1.072 at 200, spread
    # 0.12) is the image translation t = a d0 h^2/R of the local surface: normalising by
    # h_eff = h + t must leave a constant within the residual second-order effects (measured
    # spread 0.0042 over R/h = 25-200, 0.0015 over 50-200; residual slope 0.12 vs 3.4 raw)
    h, eps, a_raw, a_cor, d0, d1 = _raw_and_corrected(finest_row, coarse)
    assert np.ptp(a_raw) > 0.1
    assert np.ptp(a_cor) < 0.008
    assert np.ptp(a_cor[h <= 0.02 + 1e-12]) < 0.003
    s_raw = np.polyfit(h, a_raw, 1)[0]
    s_cor = np.polyfit(h, a_cor, 1)[0]
    assert abs(s_cor) < 0.08 * abs(s_raw)
    # t > 0: the image lifts the surface near the crease (a < 0, d0 < 0), so h_eff > h
    assert np.all(a_raw * d0 > 0)


def test_degree1_image_accounts_for_the_branch_slope(finest_row, coarse):
    # reason: the image's uniform strain shifts the strain seen by the crease by
    # -lam^2 a d1 (h/R)^2; the branch eps(h) varies by 2.3e-3 over h = 0.005-0.04, the local
    # strain by < 3e-4 (measured 1.7e-4, the remainder O(h^3)), second order as expected
    h, eps, a_raw, a_cor, d0, d1 = _raw_and_corrected(finest_row, coarse)
    e_loc = local_strain(eps, a_raw, h, d1)
    assert np.ptp(eps) > 2e-3
    assert np.ptp(e_loc) < 3e-4

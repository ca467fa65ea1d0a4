"""Newton's method of the nonlinear core: quadratic convergence, loud failure."""

import numpy as np
import pytest

from inner.core.newton import NewtonOptions, newton
from inner.sulcus.domain import SulcusDomain
from outer.errors import ConvergenceError
from outer.fe.mesh import QuarterDiscSpec


@pytest.fixture(scope="module")
def dom():
    return SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5))


def test_quadratic_convergence(dom):
    # reason: exact tangent => error_{k+1} ~ C error_k^2; we require the observed order
    # log(r_{k+1}) / log(r_k) (residuals made relative to the first) to reach >= 1.8 on the
    # last pre-asymptotic step, and convergence to 1e-11 in a few iterations
    eps = 0.30
    cons = dom.constraints(load=dom.surface_load(0.1, 0.05))
    st = dom.homogeneous(eps)
    r = newton(dom.model, cons, st.z, eps, st.active, NewtonOptions(tol_res=1e-11, tol_inc=1e-12), solver=dom.solver)
    res = np.array([h["res"] for h in r.history])
    assert res[-1] < 1e-11 and r.iterations <= 8
    rel = res / res[0]
    orders = np.log(rel[2:]) / np.log(rel[1:-1])
    assert orders.max() >= 1.8, res


def test_failure_raises_with_history(dom):
    # reason: a bounded iteration that cannot converge must raise and carry its history
    eps = 0.30
    cons = dom.constraints(load=dom.surface_load(0.1, 0.05))
    st = dom.homogeneous(eps)
    with pytest.raises(ConvergenceError) as info:
        newton(dom.model, cons, st.z, eps, st.active, NewtonOptions(max_iter=1), solver=dom.solver)
    assert len(info.value.history) == 2 and info.value.history[0]["res"] > 1e-3

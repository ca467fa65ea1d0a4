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


class _Floored:
    """The domain's model with a residual floor, as round-off makes on strongly graded meshes:
    every evaluation adds ``+-A`` (units of the residual scale, fresh signs from a seeded
    generator per call, so the run is reproducible) that the tangent knows nothing of, so no
    Newton step can bring the scaled residual below about ``A``."""

    def __init__(self, model, A, seed=0):
        self._m, self._A = model, A
        self._s = model.residual_scale()
        self._rng = np.random.default_rng(seed)

    def __getattr__(self, name):
        return getattr(self._m, name)

    def residual(self, z):
        return self._m.residual(z) + self._A * self._s * self._rng.choice((-1.0, 1.0), self._s.size)


@pytest.mark.parametrize("A, accepted", [(3e-11, True), (1e-9, False)])
def test_residual_floor_is_accepted_only_just_above_the_tolerance(dom, A, accepted):
    # reason: a residual stuck at a floor a few times above tol_res (here 3e-11 against 1e-11),
    # with full Newton steps below floor_inc that the line search must shorten (the noise drives
    # full steps of 1e-8 .. 2e-7 on this small mesh, around the default 1e-7, hence 1e-5 here), is converged
    # to a ten times looser residual tolerance; it must be accepted with the "floor" flag, and
    # the state must agree with the floor-free solve to 1e-7 (measured: 3e-9 for floors of
    # this size); a floor above floor_factor * tol_res (1e-9 against 1e-10) must still raise
    eps = 0.30
    cons = dom.constraints(load=dom.surface_load(0.1, 0.05))
    st = dom.homogeneous(eps)
    opt = NewtonOptions(tol_res=1e-11, tol_inc=1e-9, max_iter=30, floor_inc=1e-5)
    model = _Floored(dom.model, A)
    if accepted:
        r = newton(model, cons, st.z, eps, st.active, opt, solver=dom.solver)
        last = r.history[-1]
        assert last.get("floor") is True and 1e-11 <= last["res"] < 1e-10
        exact = newton(dom.model, cons, st.z, eps, st.active, NewtonOptions(tol_res=1e-11, tol_inc=1e-12),
                       solver=dom.solver)
        assert np.max(np.abs(r.z - exact.z)) < 1e-7
    else:
        with pytest.raises(ConvergenceError):
            newton(model, cons, st.z, eps, st.active, opt, solver=dom.solver)

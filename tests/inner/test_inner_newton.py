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
    # reason: exact tangent => error_{k+1} ~ C error_k^2; the test requires the observed order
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

    def residual(self, z, eps=None):
        return self._m.residual(z, eps) + self._A * self._s * self._rng.choice((-1.0, 1.0), self._s.size)


class _Stiffer:
    """The domain's model with its tangent doubled: Newton then converges linearly (the error
    halves per step), taking every full step, through the band between tol_res and 10 tol_res."""

    def __init__(self, model):
        self._m = model

    def __getattr__(self, name):
        return getattr(self._m, name)

    def tangent(self, z, eps=None):
        K = self._m.tangent(z, eps).copy()
        K.data *= 2.0
        return K


def _floor_case(dom):
    eps = 0.30
    return dom.constraints(load=dom.surface_load(0.1, 0.05)), dom.homogeneous(eps), eps


def test_residual_floor_is_accepted_just_above_the_tolerance(dom):
    # reason: a residual stuck at a floor a few times above tol_res (3e-11 against 1e-11; the
    # +-A model keeps it in [A, 2A]), with full Newton steps below floor_inc that the line
    # search must shorten and no progress, is converged to a ten times looser residual
    # tolerance: it must be accepted with the "floor" flag (in the history and the result),
    # and the state must agree with the floor-free solve to 1e-8 (measured: 1.8-2.5e-9 over
    # eight seeds). The +-A noise drives full steps of 1e-8 .. 2e-7 on this small mesh, around
    # the default floor_inc (100 tol_inc = 1e-7), hence floor_inc = 1e-5 here.
    cons, st, eps = _floor_case(dom)
    opt = NewtonOptions(tol_res=1e-11, tol_inc=1e-9, max_iter=30, floor_inc=1e-5)
    r = newton(_Floored(dom.model, 3e-11), cons, st.z, eps, st.active, opt, solver=dom.solver)
    assert r.floor and r.history[-1].get("floor") is True and 1e-11 <= r.history[-1]["res"] < 1e-10
    exact = newton(dom.model, cons, st.z, eps, st.active, NewtonOptions(tol_res=1e-11, tol_inc=1e-12),
                   solver=dom.solver)
    assert not exact.floor and np.max(np.abs(r.z - exact.z)) < 1e-8


@pytest.mark.parametrize("change", [dict(), dict(floor_inc=1e-12), dict(max_backtracks=0), dict(floor_iters=0)])
def test_residual_floor_is_refused_outside_its_conditions(dom, change):
    # reason: each condition of the floor acceptance must be needed. With the same floored
    # model the solve must raise when the floor is ten times the tolerance band (A = 1e-9
    # against 10 tol_res = 1e-10; no change), when the full steps are not tiny (floor_inc below
    # them), when the line search never shortens a step (max_backtracks = 0) and when the
    # acceptance is switched off (floor_iters = 0); the last three with A = 3e-11, which is
    # accepted otherwise (test above)
    cons, st, eps = _floor_case(dom)
    opt = dict(tol_res=1e-11, tol_inc=1e-9, max_iter=30, floor_inc=1e-5)
    opt.update(change)
    A = 1e-9 if not change else 3e-11
    with pytest.raises(ConvergenceError, match="did not converge"):
        newton(_Floored(dom.model, A), cons, st.z, eps, st.active, NewtonOptions(**opt), solver=dom.solver)


def test_linear_convergence_is_not_taken_for_a_floor(dom):
    # reason: a clean iteration that converges slowly (tangent doubled: the residual halves per
    # step, every full step taken) passes through the band tol_res < res < 10 tol_res and must
    # go on to the ordinary convergence test, never be flagged as a floor
    cons, st, eps = _floor_case(dom)
    r = newton(_Stiffer(dom.model), cons, st.z, eps, st.active, NewtonOptions(tol_res=1e-11, tol_inc=1e-9, max_iter=80),
               solver=dom.solver)
    res = [h["res"] for h in r.history]
    assert not r.floor and res[-1] < 1e-11 and any(1e-11 < x < 1e-10 for x in res)
    assert not any(h.get("floor") for h in r.history)


def _replay(history, options):
    """The first iteration of ``history`` (a stored :class:`ConvergenceError` history) at which
    :class:`FloorWatch` accepts, or None."""
    from inner.core.newton import FloorWatch

    w = FloorWatch(options)
    for e in history:
        if w.update(e["res"], e["alpha"], e["full_inc"]):
            return e["iter"]
    return None


def test_floor_watch_accepts_the_stored_n16_floor_and_not_a_descent():
    # reason: the two Newton histories of the failed n_seg = 16 both-faces branch (committed
    # data: residual oscillating in 2.2-4.9e-8 against tol_res 1e-8, eps constant to 1e-14,
    # full steps 3e-7 .. 1e-5 that the line search shortened) are a floor; the default options
    # must accept each within its 25 iterations (replayed: at iterations 12 and 9), and not
    # with the former default floor_inc = 100 tol_inc = 1e-7 (the steps are larger). A history
    # whose residual keeps falling by half per iteration in the same band must not be accepted.
    import json
    import os

    from inner.core.newton import FloorWatch

    path = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "data", "next_order", "free_L1.5_both_n16.failed.json")
    with open(path) as f:
        chain = json.load(f)["chain"]
    opt = NewtonOptions()
    assert opt.floor_increment == pytest.approx(1e-5, rel=1e-12)
    for c in chain:
        it = _replay(c["history"], opt)
        assert it is not None and it <= c["history"][-1]["iter"]
        assert max(e["res"] for e in c["history"] if e["iter"] >= it - 3) < opt.floor_factor * opt.tol_res
        assert _replay(c["history"], NewtonOptions(floor_inc=1e-7)) is None
    falling = [{"iter": i, "res": 9e-8 * 0.5**i, "alpha": 0.5, "full_inc": 1e-6} for i in range(4)]
    assert _replay(falling, opt) is None
    w = FloorWatch(opt)
    assert not any(w.update(3e-8, 0.5, 1e-6) for _ in range(3)) and w.stalled == 2
    w.reset()
    assert w.stalled == 0 and w.best == np.inf

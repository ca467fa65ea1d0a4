"""The one Newton solver of the nonlinear core: constrained mixed neo-Hookean equilibrium with
frictionless unilateral contact, optional damping and an optional bordered unknown (the strain
``eps``, for tip-depth or pseudo-arclength control).

Scaling: shear modulus 1, reference coordinates, lengths in the mesh unit.

Notes
-----
Unknowns: ``z = [u, p]`` (see :class:`outer.fe.MixedSpace`). The solved equations are

    R(z) - f + eta L (u - u_prev) = 0   on free dofs,

with ``R`` the gradient of the mixed energy (:class:`inner.core.neohooke.NeoHookeMixed`),
``f`` a dead load, ``L`` the vector Laplacian and ``eta >= 0`` a pseudo-time damping that
vanishes at steady state. What distinguishes the domains is data, a :class:`Constraints`:

- Dirichlet dofs with values ``g(eps)`` exact in ``eps`` (re-imposed at every trial state);
- a :class:`ContactSet`: node ``n`` has the gap ``g_n = s_n (x1_n - o_n(eps)) >= 0`` with
  ``o_n = o0_n + eps o1_n``, ``s_n = +-1``, and the multiplier ``s_n R_{u1,n} >= 0`` (the
  isolated sulcus: ``x1 >= 0``; the slab cell also ``x1 <= lam L/2`` at a bottom crease). A
  primal-dual active set is updated inside the loop (active if the gap is negative or, when
  already active, the multiplier is positive); active nodes sit on their plane.

Bordered mode (``depth_dof`` given): that dof is pinned at ``depth_value`` and ``eps`` is an
unknown fixed by ``R[depth_dof] = 0``. With ``d`` the direction of the state per unit ``eps``
(the homogeneous one on free dofs, ``g'(eps)`` on Dirichlet dofs, ``o1`` on active contact
dofs), block elimination gives ``dz = a + (b + d) deps`` with ``K_c a = -r_f``,
``K_c b = -(K d)_f`` (one factorisation) and ``deps = -(r_t + k_t . a) / (k_t . (b + d))``.
With ``arc = (t_h, t_eps, s)`` the depth dof is free and the line ``t_h h + t_eps eps = s``
(``h = -z[depth_dof]``) closes the system instead: ``deps = -(g - t_h a_t) / (t_eps - t_h
(b_t + d_t))`` (pseudo-arclength in the ``(h, eps)`` plane).

Line search (:func:`backtracking`): halve the step until the scaled residual norm decreases,
rejecting states with ``det F <= min_det``; the smallest step is taken if none decreases it.
Convergence: active set unchanged, scaled residual ``max |R_i| / s_i`` (``s`` =
:meth:`NeoHookeMixed.residual_scale`; in bordered mode also the depth equation) below
``tol_res`` and scaled increment ``max |du| / h_node`` below ``tol_inc`` (or the residual a
thousand times below ``tol_res``). **At the residual's floor**: on strongly graded meshes (the
both-faces slab cell, smallest element 2e-7) the scaled residual can stall a little above
``tol_res`` (1.2-2.7e-8 against 1e-8): the full Newton steps (scaled increments 1e-10 .. 2e-7)
no longer reduce it, the line search shortens every one of them (to 1/64 .. 1/256 late in the
stall) and the residual falls by under 1% per iteration, with ``eps`` constant to 1e-16. What
is left is at the precision of the residual and of the linear solves, not an error of the
state. Such a state is accepted, with a warning and ``"floor": True`` in the last history entry
(and :attr:`NewtonResult.floor`), after ``floor_iters`` consecutive iterations in which the line
search had to shorten a full step whose scaled increment was below ``floor_inc`` (default
``1e4 tol_inc = 1e-5``) and the residual stayed above 90% of the smallest since the stall began
(:class:`FloorWatch`), if the residual is below ``floor_factor * tol_res``. Anything else still
raises; ``floor_iters = 0`` switches the acceptance off. (On the finer ``n_seg = 16`` both-faces
cell the floor is rougher: full steps of 3e-7 .. 1e-5 and a residual oscillating in 2.2-4.9e-8,
``eps`` still constant to 1e-14; the earlier rule, ``100 tol_inc`` and a fall against the last
step, never fired there and the branch failed twice, docs/data/next_order/
free_L1.5_both_n16.failed.json.) (A run with ``tol_res = 3e-8`` and no floor acceptance converges to the same
states by the ordinary test; docs/next_order.md compares the branches.)

Redundant work avoided (docs/performance.md): the accepted line-search trial's residual is the
next iteration's (not recomputed); an iteration taken only for the increment test (residual
already below ``tol_res``, active set unchanged since the last factorisation) is a chord step
with the previous tangent and factors.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable

import numpy as np

from outer.errors import ConvergenceError, ParameterError
from outer.fe.linear import LinearSolver

from .neohooke import NeoHookeMixed

__all__ = ["NewtonOptions", "FloorWatch", "ContactSet", "Constraints", "NewtonResult", "newton", "backtracking"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class NewtonOptions:
    """Bounds and tolerances of :func:`newton`."""

    max_iter: int = 40
    tol_res: float = 1e-8
    tol_inc: float = 1e-9
    max_backtracks: int = 10
    min_det: float = 0.02
    max_active_changes: int = 60
    floor_factor: float = 10.0
    floor_iters: int = 3
    floor_inc: float | None = None  # None: 1e4 * tol_inc

    @property
    def floor_increment(self) -> float:
        """The largest scaled full step counted as stalled at the floor."""
        return 1e4 * self.tol_inc if self.floor_inc is None else self.floor_inc

    def __post_init__(self):
        if self.max_iter < 1 or self.max_backtracks < 0:
            raise ParameterError("max_iter must be >= 1 and max_backtracks >= 0")
        if not (self.tol_res > 0 and self.tol_inc > 0):
            raise ParameterError("tolerances must be positive")
        if self.floor_factor < 1 or self.floor_iters < 0 or not self.floor_increment > 0:
            raise ParameterError("floor_factor must be >= 1, floor_iters >= 0 (0: off) and floor_inc > 0")


class FloorWatch:
    """The floor acceptance of :func:`newton` (module notes), one iteration at a time.

    An iteration is *stuck* when the line search shortened the last full step (``alpha < 1``)
    and that step's scaled increment was below :attr:`NewtonOptions.floor_increment`;
    :attr:`stalled` counts consecutive stuck iterations whose residual stays above 90% of the
    smallest residual since the stall began. Against the smallest so far, not the last: at the
    floor the residual oscillates (2.2-4.9e-8 on the ``n_seg = 16`` both-faces cell,
    docs/data/next_order/free_L1.5_both_n16.failed.json), so a test against the last step reset
    the count on every rise. :meth:`update` is true when the state is to be accepted."""

    def __init__(self, options: NewtonOptions):
        self.options = options
        self.reset()

    def reset(self) -> None:
        """Start afresh (a new active set)."""
        self.stalled, self.best = 0, np.inf

    def update(self, res: float, alpha_last: float, full_last: float | None) -> bool:
        o = self.options
        stuck = alpha_last < 1.0 and full_last is not None and full_last < o.floor_increment
        self.stalled = self.stalled + 1 if (stuck and res > 0.9 * self.best) else 0
        self.best = min(self.best, res) if stuck else res
        return bool(o.floor_iters and self.stalled >= o.floor_iters and res < o.floor_factor * o.tol_res)


@dataclass(frozen=True)
class ContactSet:
    """Nodes with a unilateral bound on ``x1``: ``sign * (x1 - (o0 + eps o1)) >= 0``."""

    nodes: np.ndarray
    sign: np.ndarray
    o0: np.ndarray
    o1: np.ndarray

    @classmethod
    def mirror(cls, nodes: np.ndarray) -> "ContactSet":
        """The fixed mirror plane ``x1 >= 0``."""
        nodes = np.asarray(nodes, int)
        return cls(nodes, np.ones(nodes.size), np.zeros(nodes.size), np.zeros(nodes.size))

    def offset(self, eps: float) -> np.ndarray:
        """Position ``o(eps)`` of each node's plane."""
        return self.o0 + eps * self.o1

    def gap(self, x1: np.ndarray, eps: float) -> np.ndarray:
        """``sign (x1 - o(eps))`` for the deformed ``x1`` of the contact nodes."""
        return self.sign * (x1 - self.offset(eps))


@dataclass(frozen=True)
class Constraints:
    """Boundary conditions and loads of a problem (inputs; never modified by the solver).

    Parameters
    ----------
    dirichlet
        Fixed dofs (global indices into ``z``).
    values, dvalues
        ``values(eps)``: the exact fixed values; ``dvalues(eps)`` their ``eps``-derivative.
    direction
        ``direction(eps)``: a new full-length vector, the homogeneous state's change per unit
        ``eps`` (used by the bordered solve on the free dofs).
    contact
        The unilateral contact set.
    load
        Dead load vector ``f`` (full length) or None.
    """

    dirichlet: np.ndarray
    values: Callable[[float], np.ndarray]
    dvalues: Callable[[float], np.ndarray]
    direction: Callable[[float], np.ndarray]
    contact: ContactSet
    load: np.ndarray | None = None


@dataclass
class NewtonResult:
    """Converged state and diagnostics of :func:`newton`."""

    z: np.ndarray
    eps: float
    active: np.ndarray
    iterations: int
    history: list
    energy: float
    max_penetration: float
    contact_force: np.ndarray
    floor: bool = False  #: accepted at the residual's floor (module notes), not by the ordinary test


def backtracking(trial: Callable[[float], tuple], merit: float, options: NewtonOptions) -> tuple:
    """The line search of :func:`newton`: halve ``alpha`` from 1 until ``trial(alpha)`` gives a
    state with ``det F > min_det`` whose merit (scaled residual norm) is below ``merit``; the
    smallest step (``2**-max_backtracks``) is accepted whatever its merit.

    ``trial(alpha)`` returns ``(state, eps, min_det, merit_or_None)``, computing the merit only
    when asked through ``merit_or_None`` being a callable. Returns the accepted
    ``(alpha, state, eps)``; raises :class:`ConvergenceError` (by the caller) when every trial
    inverts.
    """
    alpha = 1.0
    for _ in range(options.max_backtracks + 1):
        zt, et, det, merit_of = trial(alpha)
        if det > options.min_det:
            if merit_of() < merit or alpha < 2.0 ** -options.max_backtracks * 1.5:
                return alpha, zt, et, det
        alpha *= 0.5
    return alpha, zt, et, det


def newton(model: NeoHookeMixed, cons: Constraints, z0: np.ndarray, eps: float,
           active0: np.ndarray | None = None, options: NewtonOptions = NewtonOptions(), *,
           depth_dof: int | None = None, depth_value: float = 0.0, eta: float = 0.0,
           z_prev: np.ndarray | None = None, laplacian=None, solver: LinearSolver | None = None,
           arc: tuple | None = None, label: str = "newton") -> NewtonResult:
    """Solve the constrained equilibrium equations (see the module notes).

    Parameters
    ----------
    model, cons
        The material on its space, and the problem's constraints and load.
    z0, eps, active0
        Starting state, strain (the start value when bordered) and active contact set.
    options
        Bounds and tolerances.
    depth_dof, depth_value
        Bordered mode: pin ``z[depth_dof] = depth_value`` and solve for ``eps``.
    arc
        ``(t_h, t_eps, s)``: pseudo-arclength instead of the pinned depth (needs ``depth_dof``).
    eta, z_prev, laplacian
        Pseudo-time damping ``eta L (u - u_prev)``.
    solver
        The linear solver (reused across calls to keep its analysis).

    Returns
    -------
    NewtonResult
        Raises :class:`ConvergenceError` (with the iteration history) when the bounds of
        ``options`` are exhausted or the state inverts.
    """
    sp_ = model.space
    solver = solver or LinearSolver()
    scale = model.residual_scale()
    X1 = sp_.node_x[0]
    cs = cons.contact
    cn = np.asarray(cs.nodes, int)
    cdofs = 2 * cn
    dirichlet = cons.dirichlet
    active = np.zeros(cn.size, dtype=bool) if active0 is None else np.asarray(active0, bool).copy()
    z = np.array(z0, dtype=float)
    f = cons.load if cons.load is not None else 0.0
    bordered = depth_dof is not None
    pinned = bordered and arc is None
    if arc is not None and not bordered:
        raise ParameterError("pseudo-arclength needs the monitored depth dof")
    damp = eta > 0.0
    if damp and (laplacian is None or z_prev is None):
        raise ParameterError("damping needs laplacian and z_prev")

    def enforce(z, eps, active):
        z[dirichlet] = cons.values(eps)
        z[cdofs[active]] = cs.offset(eps)[active] - X1[cn[active]]
        if pinned:
            z[depth_dof] = depth_value
        return z

    def arc_gap(z, eps):
        return arc[0] * -z[depth_dof] + arc[1] * eps - arc[2]

    def full_residual(z):
        r = model.residual(z) - f
        if damp:
            r = r + eta * (laplacian @ (z - z_prev))
        return r

    def fixed_set(active):
        fx = [dirichlet, cdofs[active]]
        if pinned:
            fx.append([depth_dof])
        return np.concatenate(fx).astype(int)

    def measure(r, fixed, z, eps):
        """Free residual, its scaled max (with the bordered equation) and the merit."""
        rf = r.copy()
        rf[fixed] = 0.0
        extra = abs(r[depth_dof]) / scale[depth_dof] if pinned else 0.0
        if arc is not None:
            extra = abs(arc_gap(z, eps)) / scale[depth_dof]
        return rf, max(float(np.max(np.abs(rf) / scale)), extra), float(np.linalg.norm(rf / scale)) + extra

    def direction(eps, active):
        d = cons.direction(eps)
        d[dirichlet] = cons.dvalues(eps)
        d[cdofs[active]] = cs.o1[active]
        if arc is None:
            d[depth_dof] = 0.0
        return d

    def scaled_increment(dz):
        """``max |du| / h_node`` over the nodes (displacement dofs only)."""
        return float((np.abs(dz[: sp_.n_u]).reshape(-1, 2).max(axis=1) / sp_.node_h).max())

    def gap_of(z, eps):
        return cs.gap(X1[cn] + z[cdofs], eps)

    history = []
    changes = 0
    z = enforce(z, eps, active)
    last_inc = np.inf
    alpha_last = 0.0
    full_last = None  # the scaled increment of the last full Newton step (before the line search)
    watch = FloorWatch(options)
    floor = False
    r_next = None  # the accepted line-search trial's residual (reused: bit-identical, -7% CPU)
    K = None
    for it in range(options.max_iter + 1):
        r = r_next if r_next is not None else full_residual(z)
        r_next = None
        # active-set update (primal-dual): release tensile, activate penetrating
        new_active = np.where(active, cs.sign * r[cdofs] > 0.0, gap_of(z, eps) < 0.0)
        if np.any(new_active != active):
            changes += 1
            if changes > options.max_active_changes:
                raise ConvergenceError("contact active set does not settle", history)
            active = new_active
            z = enforce(z, eps, active)
            r = full_residual(z)
            last_inc = np.inf
            watch.reset()
        fixed = fixed_set(active)
        rf, res, merit = measure(r, fixed, z, eps)
        history.append(
            {"iter": it, "res": res, "inc": last_inc, "eps": eps, "n_active": int(active.sum()), "alpha": alpha_last,
             "full_inc": full_last}
        )
        log.debug("%s %d: res %.3e inc %.3e eps %.6f active %d", label, it, res, last_inc, eps, active.sum())
        if not np.isfinite(res):
            raise ConvergenceError("non-finite residual", history)
        if res < options.tol_res and (last_inc < options.tol_inc or res < 1e-3 * options.tol_res):
            break
        if watch.update(res, alpha_last, full_last):
            history[-1]["floor"] = floor = True
            log.warning("%s: accepted at the residual floor: res %.2e (tol %.1e) after %d full steps below "
                        "%.1e that the line search had to shorten", label, res, options.tol_res, watch.stalled,
                        options.floor_increment)
            break
        if it == options.max_iter:
            raise ConvergenceError(f"Newton did not converge in {options.max_iter} iterations (res {res:.2e})", history)
        # Only the increment test is left (residual passed, active set unchanged since the last
        # factorisation: last_inc is finite): a chord step with the previous tangent and factors.
        # Its error, |dz| |z_k - z_(k-1)|, is far below the tolerances (docs/performance.md, R2).
        if not (res < options.tol_res and np.isfinite(last_inc) and K is not None):
            K = model.tangent(z)
            if damp:  # same fixed pattern: add data (a sparse sum would drop explicit zeros)
                K.data += eta * laplacian.data
            solver.factorize(model.pattern.constrain(K, fixed))
        if bordered:  # block elimination: dz = a + (b + d) deps, one factorisation
            dvec = direction(eps, active)
            Kd = K @ dvec
            Kdf = Kd.copy()
            Kdf[fixed] = 0.0
            ab = solver.solve(np.column_stack([-rf, -Kdf]))
            a, b = ab[:, 0], ab[:, 1]
            a[fixed] = 0.0
            b[fixed] = 0.0
            if arc is None:
                kt = K[[depth_dof]].toarray().ravel()
                den = float(kt @ b + Kd[depth_dof])
                deps = -float(r[depth_dof] + kt @ a) / den
            else:
                t_h, t_e = arc[0], arc[1]
                deps = -(arc_gap(z, eps) - t_h * a[depth_dof]) / (t_e - t_h * (b[depth_dof] + dvec[depth_dof]))
            dz = a + (b + dvec) * deps
        else:
            dz, deps = solver.solve(-rf), 0.0
            dz[fixed] = 0.0

        last_trial = {}  # the accepted trial is always the last whose merit was computed

        def trial(alpha, z=z, eps=eps, dz=dz, deps=deps, fixed=fixed, active=active):
            et = eps + alpha * deps
            zt = enforce(z + alpha * dz, et, active)

            def merit_of():
                last_trial["r"] = full_residual(zt)
                return measure(last_trial["r"], fixed, zt, et)[2]
            return zt, et, model.min_det(zt), merit_of

        full_inc = scaled_increment(dz)
        alpha, zt, et, det = backtracking(trial, merit, options)
        if det <= options.min_det:
            raise ConvergenceError("state inverts (det F too small) for every step of the line search", history)
        r_next = last_trial.get("r")
        last_inc = scaled_increment(zt - z)
        z, eps = zt, et
        alpha_last, full_last = alpha, full_inc
    gap = gap_of(z, eps)
    energy = model.energy(z) - (float(np.dot(f, z)) if cons.load is not None else 0.0)
    if damp:  # the reactions of the undamped equations
        r = model.residual(z) - f
    return NewtonResult(z=z, eps=float(eps), active=active, iterations=it, history=history, energy=energy,
                        max_penetration=float(max(0.0, -gap.min())) if gap.size else 0.0,
                        contact_force=np.where(active, cs.sign * r[cdofs], 0.0), floor=floor)

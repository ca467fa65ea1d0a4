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
free_L1.5_both_n16.failed.json.) (A run with ``tol_res = 3e-8`` and no floor acceptance
converges to the same states by the ordinary test; docs/next_order.md compares the branches.)

Redundant work avoided (docs/performance.md): the accepted line-search trial's residual is the
next iteration's (not recomputed); an iteration taken only for the increment test (residual
already below ``tol_res``, active set unchanged since the last factorisation) is a chord step
with the previous tangent and factors.

An iteration of :func:`newton` is these steps, in this order (private helpers of this module):
update the active set (``_update_active``), measure the residual and record the iteration
(``_record``), the convergence test (``_converged``), the floor acceptance
(``_accept_at_floor``), the bound on iterations, the linearised step (``_newton_step``, solved
by ``_Equations.step``) and the line search (``_line_search``, by :func:`backtracking`). The
equations themselves (imposed values, residual, fixed dofs, scaled measures, bordered
direction) are an ``_Equations``, built once per call; what passes from one iteration to the
next is an ``_Iterate``.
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
        """Count this iteration (residual ``res``; the last step's line-search factor and full
        scaled increment) and say whether the state is accepted at the floor."""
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

    ``trial(alpha)`` returns ``(state, eps, min_det, merit_of)``, with ``merit_of()`` computing
    the trial's merit only when called. Returns the last trial's ``(alpha, state, eps,
    min_det)``; the caller raises :class:`ConvergenceError` when every trial inverts (its
    ``min_det`` is then at most ``options.min_det``).
    """
    alpha = 1.0
    for _ in range(options.max_backtracks + 1):
        zt, et, det, merit_of = trial(alpha)
        if det > options.min_det:
            if merit_of() < merit or alpha < 2.0 ** -options.max_backtracks * 1.5:
                return alpha, zt, et, det
        alpha *= 0.5
    return alpha, zt, et, det


class _Equations:
    """The equations :func:`newton` solves (module notes), as functions of a state ``(z, eps,
    active)``: the imposed values, the (damped) residual, the fixed dofs, the scaled measures,
    the contact gaps and the linearised step. Holds no iteration state; built once per call,
    it checks that the mode's inputs are there."""

    def __init__(self, model: NeoHookeMixed, cons: Constraints, depth_dof: int | None, depth_value: float,
                 arc: tuple | None, eta: float, z_prev: np.ndarray | None, laplacian):
        self.model, self.cons, self.contact = model, cons, cons.contact
        self.scale = model.residual_scale()
        self.X1 = model.space.node_x[0]
        self.nodes = np.asarray(self.contact.nodes, int)
        self.cdofs = 2 * self.nodes  # the x1 dof of each contact node
        self.load = cons.load if cons.load is not None else 0.0
        self.depth_dof, self.depth_value, self.arc = depth_dof, depth_value, arc
        self.bordered = depth_dof is not None
        self.pinned = self.bordered and arc is None
        if arc is not None and not self.bordered:
            raise ParameterError("pseudo-arclength needs the monitored depth dof")
        self.eta, self.z_prev, self.laplacian = eta, z_prev, laplacian
        self.damped = eta > 0.0
        if self.damped and (laplacian is None or z_prev is None):
            raise ParameterError("damping needs laplacian and z_prev")

    def enforce(self, z: np.ndarray, eps: float, active: np.ndarray) -> np.ndarray:
        """Impose on ``z`` (in place; returned) the Dirichlet values ``g(eps)``, the active
        contact nodes on their planes and, when pinned, the depth."""
        z[self.cons.dirichlet] = self.cons.values(eps)
        z[self.cdofs[active]] = self.contact.offset(eps)[active] - self.X1[self.nodes[active]]
        if self.pinned:
            z[self.depth_dof] = self.depth_value
        return z

    def residual(self, z: np.ndarray, eps: float) -> np.ndarray:
        """``R(z; eps) - f``, plus ``eta L (u - u_prev)`` when damped."""
        r = self.model.residual(z, eps) - self.load
        if self.damped:
            r = r + self.eta * (self.laplacian @ (z - self.z_prev))
        return r

    def arc_gap(self, z: np.ndarray, eps: float) -> float:
        """The pseudo-arclength equation ``t_h h + t_eps eps - s`` with ``h = -z[depth_dof]``."""
        return self.arc[0] * -z[self.depth_dof] + self.arc[1] * eps - self.arc[2]

    def gap(self, z: np.ndarray, eps: float) -> np.ndarray:
        """The contact gaps ``g_n`` of the state."""
        return self.contact.gap(self.X1[self.nodes] + z[self.cdofs], eps)

    def active_set(self, r: np.ndarray, z: np.ndarray, eps: float, active: np.ndarray) -> np.ndarray:
        """The primal-dual update: an active node stays if its multiplier is positive (not
        tensile), an inactive one becomes active if it penetrates."""
        return np.where(active, self.contact.sign * r[self.cdofs] > 0.0, self.gap(z, eps) < 0.0)

    def fixed(self, active: np.ndarray) -> np.ndarray:
        """The fixed dofs: Dirichlet, active contact and, when pinned, the depth dof."""
        fx = [self.cons.dirichlet, self.cdofs[active]]
        if self.pinned:
            fx.append([self.depth_dof])
        return np.concatenate(fx).astype(int)

    def measure(self, r: np.ndarray, fixed: np.ndarray, z: np.ndarray, eps: float) -> tuple:
        """``(rf, res, merit)``: the free residual, its scaled max (with the bordered equation)
        and the merit of the line search (scaled norm plus the bordered equation)."""
        rf = r.copy()
        rf[fixed] = 0.0
        extra = abs(r[self.depth_dof]) / self.scale[self.depth_dof] if self.pinned else 0.0
        if self.arc is not None:
            extra = abs(self.arc_gap(z, eps)) / self.scale[self.depth_dof]
        return rf, max(float(np.max(np.abs(rf) / self.scale)), extra), float(np.linalg.norm(rf / self.scale)) + extra

    def scaled_increment(self, dz: np.ndarray) -> float:
        """``max |du| / h_node`` over the nodes (displacement dofs only)."""
        sp = self.model.space
        return float((np.abs(dz[: sp.n_u]).reshape(-1, 2).max(axis=1) / sp.node_h).max())

    def direction(self, eps: float, active: np.ndarray) -> np.ndarray:
        """``d``, the state's change per unit ``eps``: homogeneous on free dofs, ``g'(eps)`` on
        Dirichlet dofs, ``o1`` on active contact dofs (and 0 on a pinned depth dof)."""
        d = self.cons.direction(eps)
        d[self.cons.dirichlet] = self.cons.dvalues(eps)
        d[self.cdofs[active]] = self.contact.o1[active]
        if self.arc is None:
            d[self.depth_dof] = 0.0
        return d

    def tangent(self, z: np.ndarray, eps: float):
        """The tangent of :meth:`residual` (the damping added to the same sparsity pattern)."""
        K = self.model.tangent(z, eps)
        if self.damped:  # same fixed pattern: add data (a sparse sum would drop explicit zeros)
            K.data += self.eta * self.laplacian.data
        return K

    def step(self, K, solver: LinearSolver, r: np.ndarray, rf: np.ndarray, fixed: np.ndarray, z: np.ndarray,
             eps: float, active: np.ndarray) -> tuple:
        """The Newton step ``(dz, deps)`` with ``solver`` holding the factorised constrained
        ``K``; bordered, by block elimination ``dz = a + (b + d) deps`` (module notes)."""
        if not self.bordered:
            dz = solver.solve(-rf)
            dz[fixed] = 0.0
            return dz, 0.0
        j = self.depth_dof
        d = self.direction(eps, active)
        Kd = K @ d  # dR/d eps along d, plus the equations' own dependence on eps (if any)
        explicit = self.model.strain_residual(z, eps)
        if explicit is not None:
            Kd = Kd + explicit
        Kdf = Kd.copy()
        Kdf[fixed] = 0.0
        ab = solver.solve(np.column_stack([-rf, -Kdf]))
        a, b = ab[:, 0], ab[:, 1]
        a[fixed] = 0.0
        b[fixed] = 0.0
        if self.arc is None:  # the depth equation R[j] = 0
            kt = K[[j]].toarray().ravel()
            deps = -float(r[j] + kt @ a) / float(kt @ b + Kd[j])
        else:  # the arclength line
            t_h, t_e = self.arc[0], self.arc[1]
            deps = -(self.arc_gap(z, eps) - t_h * a[j]) / (t_e - t_h * (b[j] + d[j]))
        return a + (b + d) * deps, deps


@dataclass
class _Iterate:
    """What :func:`newton` carries from one iteration to the next."""

    z: np.ndarray
    eps: float
    active: np.ndarray
    r: np.ndarray | None = None  #: the accepted line-search trial's residual (reused: bit-identical, -7% CPU)
    inc: float = np.inf  #: scaled increment of the last step (inf after an active-set change)
    alpha: float = 0.0  #: the line search's factor of the last step
    full_inc: float | None = None  #: scaled increment of the last full Newton step
    K: object = None  #: the tangent last factorised
    changes: int = 0  #: active-set changes so far


def _update_active(eq: _Equations, s: _Iterate, r: np.ndarray, watch: FloorWatch, options: NewtonOptions,
                   history: list) -> np.ndarray:
    """Update the active set of ``s`` (:meth:`_Equations.active_set`); on a change re-impose
    the contact, forget the last increment and restart the floor watch. Returns the residual
    of the state; raises when the set has changed more than ``max_active_changes`` times."""
    new_active = eq.active_set(r, s.z, s.eps, s.active)
    if np.any(new_active != s.active):
        s.changes += 1
        if s.changes > options.max_active_changes:
            raise ConvergenceError("contact active set does not settle", history)
        s.active = new_active
        s.z = eq.enforce(s.z, s.eps, s.active)
        r = eq.residual(s.z, s.eps)
        s.inc = np.inf
        watch.reset()
    return r


def _record(history: list, it: int, res: float, s: _Iterate, label: str) -> None:
    """Append iteration ``it`` to ``history`` (what :class:`ConvergenceError` carries)."""
    history.append(
        {"iter": it, "res": res, "inc": s.inc, "eps": s.eps, "n_active": int(s.active.sum()), "alpha": s.alpha,
         "full_inc": s.full_inc}
    )
    log.debug("%s %d: res %.3e inc %.3e eps %.6f active %d", label, it, res, s.inc, s.eps, s.active.sum())


def _converged(res: float, inc: float, options: NewtonOptions, history: list) -> bool:
    """The ordinary test: residual below ``tol_res`` and increment below ``tol_inc`` (or the
    residual a thousand times below ``tol_res``). Raises on a non-finite residual."""
    if not np.isfinite(res):
        raise ConvergenceError("non-finite residual", history)
    return res < options.tol_res and (inc < options.tol_inc or res < 1e-3 * options.tol_res)


def _accept_at_floor(watch: FloorWatch, res: float, s: _Iterate, options: NewtonOptions, history: list,
                     label: str) -> bool:
    """Whether the state is accepted at the residual's floor (:class:`FloorWatch`); if so,
    flag the last history entry and warn."""
    if not watch.update(res, s.alpha, s.full_inc):
        return False
    history[-1]["floor"] = True
    log.warning("%s: accepted at the residual floor: res %.2e (tol %.1e) after %d full steps below "
                "%.1e that the line search had to shorten", label, res, options.tol_res, watch.stalled,
                options.floor_increment)
    return True


def _newton_step(eq: _Equations, s: _Iterate, solver: LinearSolver, r: np.ndarray, rf: np.ndarray,
                 fixed: np.ndarray, chord: bool) -> tuple:
    """Factorise the constrained tangent at ``s`` and solve for the step ``(dz, deps)``. With
    ``chord`` (only the increment test is left: the residual passed) and the active set
    unchanged since the last factorisation, the previous tangent and factors are reused; the
    error, ``|dz| |z_k - z_(k-1)|``, is far below the tolerances (docs/performance.md, R2)."""
    if not (chord and np.isfinite(s.inc) and s.K is not None):
        s.K = eq.tangent(s.z, s.eps)
        solver.factorize(eq.model.pattern.constrain(s.K, fixed))
    return eq.step(s.K, solver, r, rf, fixed, s.z, s.eps, s.active)


def _line_search(eq: _Equations, s: _Iterate, dz: np.ndarray, deps: float, fixed: np.ndarray, merit: float,
                 options: NewtonOptions, history: list) -> None:
    """Move ``s`` along ``(dz, deps)`` by :func:`backtracking` (each trial with the constraints
    re-imposed exactly at its ``eps``), keeping the accepted trial's residual for the next
    iteration. Raises when every trial inverts."""
    z, eps, active = s.z, s.eps, s.active
    last_trial = {}  # the accepted trial is always the last whose merit was computed

    def trial(alpha):
        et = eps + alpha * deps
        zt = eq.enforce(z + alpha * dz, et, active)

        def merit_of():
            last_trial["r"] = eq.residual(zt, et)
            return eq.measure(last_trial["r"], fixed, zt, et)[2]
        return zt, et, eq.model.min_det(zt), merit_of

    full_inc = eq.scaled_increment(dz)
    alpha, zt, et, det = backtracking(trial, merit, options)
    if det <= options.min_det:
        raise ConvergenceError("state inverts (det F too small) for every step of the line search", history)
    s.r, s.inc = last_trial.get("r"), eq.scaled_increment(zt - z)
    s.z, s.eps, s.alpha, s.full_inc = zt, et, alpha, full_inc


def _result(eq: _Equations, s: _Iterate, iterations: int, history: list, r: np.ndarray, floor: bool) -> NewtonResult:
    """The :class:`NewtonResult` of the accepted state ``s`` with residual ``r``: the energy
    with the load's potential, the contact forces from the undamped equations."""
    gap = eq.gap(s.z, s.eps)
    energy = eq.model.energy(s.z, s.eps) - (float(np.dot(eq.load, s.z)) if eq.cons.load is not None else 0.0)
    if eq.damped:  # the reactions of the undamped equations
        r = eq.model.residual(s.z, s.eps) - eq.load
    return NewtonResult(z=s.z, eps=float(s.eps), active=s.active, iterations=iterations, history=history,
                        energy=energy, max_penetration=float(max(0.0, -gap.min())) if gap.size else 0.0,
                        contact_force=np.where(s.active, eq.contact.sign * r[eq.cdofs], 0.0), floor=floor)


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
    label
        The name of the solve in log messages.

    Returns
    -------
    NewtonResult
        Raises :class:`ConvergenceError` (with the iteration history) when the bounds of
        ``options`` are exhausted or the state inverts.
    """
    eq = _Equations(model, cons, depth_dof, depth_value, arc, eta, z_prev, laplacian)
    solver = solver or LinearSolver()
    active = np.zeros(eq.nodes.size, dtype=bool) if active0 is None else np.asarray(active0, bool).copy()
    s = _Iterate(z=eq.enforce(np.array(z0, dtype=float), eps, active), eps=eps, active=active)
    history, watch, floor = [], FloorWatch(options), False
    for it in range(options.max_iter + 1):
        r = _update_active(eq, s, s.r if s.r is not None else eq.residual(s.z, s.eps), watch, options, history)
        fixed = eq.fixed(s.active)
        rf, res, merit = eq.measure(r, fixed, s.z, s.eps)
        _record(history, it, res, s, label)
        if _converged(res, s.inc, options, history):
            break
        if _accept_at_floor(watch, res, s, options, history, label):
            floor = True
            break
        if it == options.max_iter:
            raise ConvergenceError(f"Newton did not converge in {options.max_iter} iterations (res {res:.2e})", history)
        dz, deps = _newton_step(eq, s, solver, r, rf, fixed, chord=res < options.tol_res)
        _line_search(eq, s, dz, deps, fixed, merit, options, history)
    return _result(eq, s, it, history, r, floor)

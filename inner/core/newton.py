"""Reusable nonlinear core: constrained mixed neo-Hookean problem, Newton with line search,
frictionless unilateral contact with the mirror plane ``x1 = 0``, optional damping and an
optional bordered unknown (the strain ``eps``, for tip-depth control).

Scaling: shear modulus 1, reference coordinates, lengths in the mesh unit.

Notes
-----
Unknowns: ``z = [u, p]`` (see :class:`outer.fe.MixedSpace`). The solved equations are

    R(z) - f + eta L (u - u_prev) = 0   on free dofs,

with ``Pi`` the mixed energy (:class:`inner.core.neohooke.NeoHookeMixed`), ``f`` a dead load,
``L`` the vector Laplacian and ``eta >= 0`` a pseudo-time damping that vanishes at steady
state. Dirichlet dofs take values ``g0 + eps * g1`` (``g1`` the direction in which the far
field moves with ``eps``). Contact: each node ``n`` of ``contact_nodes`` has gap
``x1 = X1 + u1 >= 0`` and reaction ``lam_n = R_{u1,n} >= 0``; a primal-dual active set is
updated inside the Newton loop (active if ``gap < 0`` or, when already active, ``lam > 0``)
and active nodes are pinned to ``x1 = 0``. Convergence: active set unchanged, scaled residual
``max |R_i| / s_i`` (``s`` = :meth:`NeoHookeMixed.residual_scale`) below ``tol_res`` and scaled
increment ``max |du| / h_node`` below ``tol_inc``.

Bordered mode (``depth_dof`` given): the dof ``depth_dof`` is pinned to ``depth_value`` and
``eps`` becomes an unknown determined by ``R[depth_dof] = 0`` (no force is needed to hold the
tip). Each Newton step solves two right-hand sides with one factorisation (block elimination).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from outer.errors import ConvergenceError, ParameterError
from outer.fe.linear import LinearSolver

from .neohooke import NeoHookeMixed

__all__ = ["NewtonOptions", "Constraints", "NewtonResult", "newton"]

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

    def __post_init__(self):
        if self.max_iter < 1 or self.max_backtracks < 0:
            raise ParameterError("max_iter must be >= 1 and max_backtracks >= 0")
        if not (self.tol_res > 0 and self.tol_inc > 0):
            raise ParameterError("tolerances must be positive")


@dataclass
class Constraints:
    """Boundary conditions and loads of a problem (inputs; never modified by the solver).

    Parameters
    ----------
    dirichlet
        Fixed dofs (global indices into ``z``).
    g0, g1
        Fixed values are ``g0 + eps * g1`` (arrays of the same length as ``dirichlet``).
    eps_direction
        Full-length vector ``d``: the change of the state per unit ``eps`` used by the bordered
        solve (it must equal ``g1`` on the Dirichlet dofs and vanish on contact and depth dofs).
    contact_nodes
        Scalar node indices subject to ``x1 >= 0``.
    load
        Dead load vector ``f`` (full length) or None.
    values_fn, direction_fn
        Optional exact ``eps``-dependence: ``values_fn(eps)`` gives the Dirichlet values and
        ``direction_fn(eps)`` the full direction ``d`` (overriding ``g0 + eps g1`` and
        ``eps_direction``), so the bordered solve needs no re-linearisation.
    """

    dirichlet: np.ndarray
    g0: np.ndarray
    g1: np.ndarray
    eps_direction: np.ndarray | None = None
    contact_nodes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    load: np.ndarray | None = None
    values_fn: object = None
    direction_fn: object = None

    def values(self, eps: float) -> np.ndarray:
        """Dirichlet values at ``eps``."""
        return self.values_fn(eps) if self.values_fn is not None else self.g0 + eps * self.g1

    def direction(self, eps: float) -> np.ndarray:
        """State change per unit ``eps`` at ``eps``."""
        return self.direction_fn(eps) if self.direction_fn is not None else self.eps_direction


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


def newton(
    model: NeoHookeMixed,
    cons: Constraints,
    z0: np.ndarray,
    eps: float,
    active0: np.ndarray | None = None,
    options: NewtonOptions = NewtonOptions(),
    *,
    depth_dof: int | None = None,
    depth_value: float = 0.0,
    eta: float = 0.0,
    z_prev: np.ndarray | None = None,
    laplacian=None,
    solver: LinearSolver | None = None,
) -> NewtonResult:
    """Solve the constrained equilibrium equations by Newton's method with backtracking.

    Returns a :class:`NewtonResult`; raises :class:`ConvergenceError` (with the iteration
    history) when the bounds of ``options`` are exhausted or the state inverts.
    """
    cn = np.asarray(cons.contact_nodes, dtype=int)
    cdofs = 2 * cn
    if depth_dof is not None and cons.eps_direction is None and cons.direction_fn is None:
        raise ParameterError("bordered solve needs cons.eps_direction")

    def direction(eps, active):
        dvec = cons.direction(eps).copy()
        dvec[cdofs[active]] = 0.0
        dvec[depth_dof] = 0.0
        return dvec

    core = _newton_core(
        model, z0, eps, active0, options, dirichlet=cons.dirichlet, values=cons.values, load=cons.load,
        contact_nodes=cn, sign=None, offset=None, direction=direction,
        exact_values=False, depth_dof=depth_dof, depth_value=depth_value, eta=eta, z_prev=z_prev,
        laplacian=laplacian, solver=solver, label="newton",
    )
    z, active = core[0], core[2]
    r = model.residual(z) - (cons.load if cons.load is not None else 0.0)
    return NewtonResult(*core, contact_force=np.where(active, r[cdofs], 0.0))


def _newton_core(model, z0, eps, active0, options, *, dirichlet, values, load, contact_nodes, sign,
                 offset, direction, exact_values, depth_dof, depth_value, eta, z_prev, laplacian,
                 solver, label, arc=None) -> tuple:
    """Shared Newton loop of :func:`newton` and :func:`inner.core.cell_newton.cell_newton`.

    Contact: node ``n`` of ``contact_nodes`` has gap ``sign_n (x1_n - offset(eps)_n) >= 0`` and
    multiplier ``sign_n R_{u1,n}`` (``sign`` and ``offset`` None: the mirror plane ``x1 >= 0``).
    ``direction(eps, active)`` gives the full direction ``d`` of the bordered solve.
    ``exact_values`` (the slab cell) re-imposes the exact Dirichlet values and contact offsets
    at every trial state of the line search, zeroes the fixed dofs of both bordered solutions
    and measures the increment on the enforced states; otherwise (the isolated sulcus) the step
    is taken as solved and, in bordered mode, only the Dirichlet values are re-imposed after
    acceptance. ``arc = (t_h, t_eps, s)`` (slab cell only) replaces the pinned depth by the
    pseudo-arclength condition ``g = t_h h + t_eps eps - s = 0`` with ``h = -z[depth_dof]``:
    the depth dof is then free and ``deps = -(g - t_h a_t) / (t_eps - t_h (b_t + d_t))``.
    Returns ``(z, eps, active, iterations, history, energy, max_penetration)``.
    """
    sp_ = model.space
    solver = solver or LinearSolver()
    scale = model.residual_scale()
    X1 = sp_.node_x[0]
    cn = contact_nodes
    cdofs = 2 * cn
    active = np.zeros(cn.size, dtype=bool) if active0 is None else np.asarray(active0, bool).copy()
    z = np.array(z0, dtype=float)
    f = load if load is not None else 0.0
    bordered = depth_dof is not None
    pinned = bordered and arc is None
    if arc is not None and not (bordered and exact_values):
        raise ParameterError("pseudo-arclength needs the monitored depth dof and exact Dirichlet values")
    damp = eta > 0.0
    if damp and (laplacian is None or z_prev is None):
        raise ParameterError("damping needs laplacian and z_prev")

    def enforce(z, eps, active):
        z[dirichlet] = values(eps)
        z[cdofs[active]] = -X1[cn[active]] if offset is None else offset(eps)[active] - X1[cn[active]]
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

    def measure(r, fixed, z=None, eps=None):
        rf = r.copy()
        rf[fixed] = 0.0
        extra = abs(r[depth_dof]) / scale[depth_dof] if pinned else 0.0
        if arc is not None:
            extra = abs(arc_gap(z, eps)) / scale[depth_dof]
        return rf, max(float(np.max(np.abs(rf) / scale)), extra), float(np.linalg.norm(rf / scale)) + extra

    def gap_of(z, eps):
        return X1[cn] + z[cdofs] if offset is None else sign * (X1[cn] + z[cdofs] - offset(eps))

    def multiplier(r):
        return r[cdofs] if sign is None else sign * r[cdofs]

    history = []
    changes = 0
    z = enforce(z, eps, active)
    last_inc = np.inf
    alpha_last = 0.0
    for it in range(options.max_iter + 1):
        r = full_residual(z)
        # active-set update (primal-dual): release tensile, activate penetrating
        new_active = np.where(active, multiplier(r) > 0.0, gap_of(z, eps) < 0.0)
        if np.any(new_active != active):
            changes += 1
            if changes > options.max_active_changes:
                raise ConvergenceError("contact active set does not settle", history)
            active = new_active
            z = enforce(z, eps, active)
            r = full_residual(z)
            last_inc = np.inf
        fixed = fixed_set(active)
        rf, res, merit = measure(r, fixed, z, eps)
        history.append(
            {"iter": it, "res": res, "inc": last_inc, "eps": eps, "n_active": int(active.sum()), "alpha": alpha_last}
        )
        log.debug("%s %d: res %.3e inc %.3e eps %.6f active %d", label, it, res, last_inc, eps, active.sum())
        if not np.isfinite(res):
            raise ConvergenceError("non-finite residual", history)
        if res < options.tol_res and (last_inc < options.tol_inc or res < 1e-3 * options.tol_res):
            break
        if it == options.max_iter:
            raise ConvergenceError(f"Newton did not converge in {options.max_iter} iterations (res {res:.2e})", history)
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
            if exact_values:
                a[fixed] = 0.0
                b[fixed] = 0.0
            if arc is None:
                kt = K[[depth_dof]].toarray().ravel()
                den = float(kt @ b + Kd[depth_dof])
                deps = -float(r[depth_dof] + kt @ a) / den
            else:
                t_h, t_e = arc[0], arc[1]
                deps = -(arc_gap(z, eps) - t_h * a[depth_dof]) / (t_e - t_h * (b[depth_dof] + dvec[depth_dof]))
            dz = a + (b + dvec) * deps if exact_values else a + b * deps + dvec * deps
        else:
            dz, deps = solver.solve(-rf), 0.0
            dz[fixed] = 0.0
        # backtracking on the scaled residual; reject inverted states
        alpha = 1.0
        for _ in range(options.max_backtracks + 1):
            et = eps + alpha * deps
            zt = enforce(z + alpha * dz, et, active) if exact_values else z + alpha * dz
            if model.min_det(zt) > options.min_det:
                rt, _, rt_n = measure(full_residual(zt), fixed, zt, et)
                if not exact_values:  # the sulcus merit of a trial omits the (pinned) depth term
                    rt_n = float(np.linalg.norm(rt / scale))
                if rt_n < merit or alpha < 2.0 ** -options.max_backtracks * 1.5:
                    break
            alpha *= 0.5
        else:
            if not exact_values:
                raise ConvergenceError("line search failed (inversion)", history)
        if model.min_det(zt) <= options.min_det:
            raise ConvergenceError("state inverts (det F too small)", history)
        if exact_values:
            du = np.abs(zt[: sp_.n_u] - z[: sp_.n_u])
            last_inc = float((du.reshape(-1, 2).max(axis=1) / sp_.node_h).max())
        z, eps = zt, et
        alpha_last = alpha
        if not exact_values:
            if bordered:  # exact far values at the new eps (the step used their linearisation)
                z[dirichlet] = values(eps)
            u_inc = np.abs(alpha * dz[: sp_.n_u]).reshape(-1, 2).max(axis=1) / sp_.node_h
            last_inc = float(u_inc.max())
    gap = gap_of(z, eps)
    energy = model.energy(z) - (float(np.dot(f, z)) if load is not None else 0.0)
    return z, float(eps), active, it, history, energy, float(max(0.0, -gap.min())) if gap.size else 0.0

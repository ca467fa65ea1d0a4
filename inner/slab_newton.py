"""Newton's method for the slab cell: two-sided unilateral contact with moving mirror planes
and strain-dependent Dirichlet values, optional damping and tip-depth control (bordered ``eps``).

Scaling: shear modulus 1, reference coordinates, lengths by the slab thickness.

Notes
-----
This generalises :func:`inner.solver.newton` (which it mirrors step by step) in the two ways
the slab needs and which that function does not offer: a contact node ``n`` may be bounded
from either side by a plane that moves with the strain,

    g_n = s_n (x1_n - o_n(eps)) >= 0,   o_n = o0_n + eps o1_n,   s_n = +-1,

(``x1 >= 0`` at the top crease, ``x1 <= lam L/2`` at a bottom crease of the both-faces
pattern) with multiplier ``s_n R_{u1,n} >= 0``; and Dirichlet values are an exact function
``g(eps)`` (not linearised), re-imposed after each update. In bordered mode the tip dof is
pinned at ``depth_value`` and ``eps`` is an unknown fixed by ``R[depth_dof] = 0``: with
``d`` the direction of the state per unit ``eps`` (the homogeneous one on free dofs, the
derivative of the imposed values on fixed dofs), block elimination gives
``dz = a + (b + d) deps`` with ``K_c a = -r_f``, ``K_c b = -(K d)_f`` (one factorisation)
and ``deps = -(r_t + k_t . a) / (k_t . (b + d))``. Convergence: active set unchanged, scaled
residual below ``tol_res`` and scaled increment below ``tol_inc``, as in :mod:`inner.solver`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable

import numpy as np

from outer.errors import ConvergenceError, ParameterError
from outer.fe.linear import LinearSolver

from .neohooke import NeoHookeMixed
from .solver import NewtonOptions

__all__ = ["ContactSet", "CellConstraints", "CellNewtonResult", "cell_newton"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ContactSet:
    """Nodes with a unilateral bound on ``x1``: ``sign * (x1 - (o0 + eps o1)) >= 0``."""

    nodes: np.ndarray
    sign: np.ndarray
    o0: np.ndarray
    o1: np.ndarray

    def offset(self, eps: float) -> np.ndarray:
        return self.o0 + eps * self.o1


@dataclass(frozen=True)
class CellConstraints:
    """Fixed dofs with exact values ``values(eps)``, their ``eps``-derivative, the homogeneous
    direction ``direction(eps)`` (full length), contact set and an optional dead load."""

    dirichlet: np.ndarray
    values: Callable[[float], np.ndarray]
    dvalues: Callable[[float], np.ndarray]
    direction: Callable[[float], np.ndarray]
    contact: ContactSet
    load: np.ndarray | None = None


@dataclass
class CellNewtonResult:
    """Converged state and diagnostics."""

    z: np.ndarray
    eps: float
    active: np.ndarray
    iterations: int
    history: list
    energy: float
    max_penetration: float


def cell_newton(model: NeoHookeMixed, cons: CellConstraints, z0: np.ndarray, eps: float,
                active0: np.ndarray | None = None, options: NewtonOptions = NewtonOptions(), *,
                depth_dof: int | None = None, depth_value: float = 0.0, eta: float = 0.0,
                z_prev: np.ndarray | None = None, laplacian=None,
                solver: LinearSolver | None = None) -> CellNewtonResult:
    """Solve the constrained cell equations; raises :class:`ConvergenceError` with the history."""
    s = model.space
    solver = solver or LinearSolver()
    scale = s.dof_scale()
    X1 = s.node_x[0]
    cs = cons.contact
    cn = np.asarray(cs.nodes, int)
    cd = 2 * cn
    active = np.zeros(cn.size, bool) if active0 is None else np.asarray(active0, bool).copy()
    z = np.array(z0, float)
    f = cons.load if cons.load is not None else 0.0
    bordered = depth_dof is not None
    if eta > 0 and (laplacian is None or z_prev is None):
        raise ParameterError("damping needs laplacian and z_prev")

    def enforce(z, eps, active):
        z[cons.dirichlet] = cons.values(eps)
        z[cd[active]] = cs.offset(eps)[active] - X1[cn[active]]
        if bordered:
            z[depth_dof] = depth_value
        return z

    def residual(z):
        r = model.residual(z) - f
        if eta > 0:
            r = r + eta * (laplacian @ (z - z_prev))
        return r

    def fixed_set(active):
        fx = [cons.dirichlet, cd[active]] + ([[depth_dof]] if bordered else [])
        return np.concatenate(fx).astype(int)

    def measure(r, fixed):
        rf = r.copy()
        rf[fixed] = 0.0
        extra = abs(r[depth_dof]) / scale[depth_dof] if bordered else 0.0
        return rf, max(float(np.max(np.abs(rf) / scale)), extra), float(np.linalg.norm(rf / scale)) + extra

    history, changes, last_inc, step = [], 0, np.inf, 0.0
    z = enforce(z, eps, active)
    for it in range(options.max_iter + 1):
        r = residual(z)
        gap = cs.sign * (X1[cn] + z[cd] - cs.offset(eps))
        mult = cs.sign * r[cd]
        new_active = np.where(active, mult > 0.0, gap < 0.0)
        if np.any(new_active != active):
            changes += 1
            if changes > options.max_active_changes:
                raise ConvergenceError("contact active set does not settle", history)
            active = new_active
            z = enforce(z, eps, active)
            r = residual(z)
            last_inc = np.inf
        fixed = fixed_set(active)
        rf, res, merit = measure(r, fixed)
        history.append({"iter": it, "res": res, "inc": last_inc, "eps": eps,
                        "n_active": int(active.sum()), "alpha": step})
        log.debug("cell newton %d: res %.3e inc %.3e eps %.6f active %d", it, res, last_inc, eps, active.sum())
        if not np.isfinite(res):
            raise ConvergenceError("non-finite residual", history)
        if res < options.tol_res and (last_inc < options.tol_inc or res < 1e-3 * options.tol_res):
            break
        if it == options.max_iter:
            raise ConvergenceError(f"Newton did not converge in {options.max_iter} iterations (res {res:.2e})", history)
        K = model.tangent(z)
        if eta > 0:
            K.data += eta * laplacian.data
        solver.factorize(model.pattern.constrain(K, fixed))
        if bordered:
            d = cons.direction(eps)
            d[cons.dirichlet] = cons.dvalues(eps)
            d[cd[active]] = cs.o1[active]
            d[depth_dof] = 0.0
            Kd = K @ d
            Kdf = Kd.copy()
            Kdf[fixed] = 0.0
            ab = solver.solve(np.column_stack([-rf, -Kdf]))
            a, b = ab[:, 0], ab[:, 1]
            a[fixed] = 0.0
            b[fixed] = 0.0
            kt = K[[depth_dof]].toarray().ravel()
            deps = -float(r[depth_dof] + kt @ a) / float(kt @ b + Kd[depth_dof])
            dz = a + (b + d) * deps
        else:
            dz, deps = solver.solve(-rf), 0.0
            dz[fixed] = 0.0
        step = 1.0
        for _ in range(options.max_backtracks + 1):
            et = eps + step * deps
            zt = enforce(z + step * dz, et, active)
            if model.min_det(zt) > options.min_det:
                _, _, mt = measure(residual(zt), fixed)
                if mt < merit or step < 2.0 ** -options.max_backtracks * 1.5:
                    break
            step *= 0.5
        if model.min_det(zt) <= options.min_det:
            raise ConvergenceError("state inverts (det F too small)", history)
        last_inc = float((np.abs(zt[: s.n_u] - z[: s.n_u]).reshape(-1, 2).max(axis=1) / s.node_h).max())
        z, eps = zt, et
    gap = cs.sign * (X1[cn] + z[cd] - cs.offset(eps))
    energy = model.energy(z) - (float(np.dot(f, z)) if cons.load is not None else 0.0)
    return CellNewtonResult(z=z, eps=float(eps), active=active, iterations=it, history=history,
                            energy=energy, max_penetration=float(max(0.0, -gap.min())) if gap.size else 0.0)

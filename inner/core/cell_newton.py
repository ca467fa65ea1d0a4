"""Newton's method for the slab cell: two-sided unilateral contact with moving mirror planes
and strain-dependent Dirichlet values, optional damping and tip-depth control (bordered ``eps``).

Scaling: shear modulus 1, reference coordinates, lengths by the slab thickness.

Notes
-----
This generalises :func:`inner.core.newton.newton` (both run the loop ``inner.core.newton._newton_core``)
in the two ways the slab needs and which that function does not offer: a contact node ``n`` may be bounded
from either side by a plane that moves with the strain,

    g_n = s_n (x1_n - o_n(eps)) >= 0,   o_n = o0_n + eps o1_n,   s_n = +-1,

(``x1 >= 0`` at the top crease, ``x1 <= lam L/2`` at a bottom crease of the both-faces
pattern) with multiplier ``s_n R_{u1,n} >= 0``; and Dirichlet values are an exact function
``g(eps)`` (not linearised), re-imposed after each update. In bordered mode the tip dof is
pinned at ``depth_value`` and ``eps`` is an unknown fixed by ``R[depth_dof] = 0``: with
``d`` the direction of the state per unit ``eps`` (the homogeneous one on free dofs, the
derivative of the imposed values on fixed dofs), block elimination gives
``dz = a + (b + d) deps`` with ``K_c a = -r_f``, ``K_c b = -(K d)_f`` (one factorisation)
and ``deps = -(r_t + k_t . a) / (k_t . (b + d))``. With ``arc = (t_h, t_eps, s)`` the depth is
free and ``t_h h + t_eps eps = s`` closes the system instead (pseudo-arclength in the
``(h, eps)`` plane; see :func:`inner.slab.branch.trace_arclength`). Convergence: active set unchanged, scaled
residual below ``tol_res`` and scaled increment below ``tol_inc``, as in :mod:`inner.core.newton`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from outer.fe.linear import LinearSolver

from .neohooke import NeoHookeMixed
from .newton import NewtonOptions, _newton_core

__all__ = ["ContactSet", "CellConstraints", "CellNewtonResult", "cell_newton"]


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
                solver: LinearSolver | None = None, arc: tuple | None = None) -> CellNewtonResult:
    """Solve the constrained cell equations; raises :class:`ConvergenceError` with the history."""
    cs = cons.contact
    cn = np.asarray(cs.nodes, int)
    cd = 2 * cn

    def direction(eps, active):
        d = cons.direction(eps)
        d[cons.dirichlet] = cons.dvalues(eps)
        d[cd[active]] = cs.o1[active]
        if arc is None:
            d[depth_dof] = 0.0
        return d

    return CellNewtonResult(*_newton_core(
        model, z0, eps, active0, options, dirichlet=cons.dirichlet, values=cons.values, load=cons.load,
        contact_nodes=cn, sign=cs.sign, offset=cs.offset, direction=direction, exact_values=True,
        depth_dof=depth_dof, depth_value=depth_value, eta=eta, z_prev=z_prev, laplacian=laplacian,
        solver=solver, label="cell newton", arc=arc))

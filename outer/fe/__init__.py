"""Finite-element plumbing shared by the linear (outer) and nonlinear (inner) solvers.

- :mod:`outer.fe.mesh` -- quad meshes of the quarter disc graded geometrically toward the origin.
- :mod:`outer.fe.space` -- the Q2/P1disc mixed space (quadrature-point data, dof maps).
- :mod:`outer.fe.assembly` -- vectorised assembly into a fixed CSR pattern.
- :mod:`outer.fe.linear` -- scaled, residual-checked PARDISO / SuperLU solves.
- :mod:`outer.fe.stability` -- unstable-mode count of saddle-point tangents.
"""

from .assembly import FixedPattern
from .mesh import QuarterDiscSpec, graded_quarter_disc
from .linear import LinearSolver, solve
from .space import MixedSpace
from .stability import count_unstable_modes, inertia

__all__ = [
    "FixedPattern",
    "LinearSolver",
    "MixedSpace",
    "QuarterDiscSpec",
    "count_unstable_modes",
    "graded_quarter_disc",
    "inertia",
    "solve",
]

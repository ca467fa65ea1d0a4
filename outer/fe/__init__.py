"""Finite-element plumbing shared by the linear (outer) and nonlinear (inner) solvers.

- :mod:`outer.fe.mesh` -- quad meshes of the quarter disc graded geometrically toward the origin.
- :mod:`outer.fe.space` -- the Q2/P1disc mixed space (quadrature-point data, dof maps).
- :mod:`outer.fe.assembly` -- vectorised assembly into a fixed CSR pattern.
- :mod:`outer.fe.linear` -- scaled, residual-checked PARDISO / SuperLU solves.
- :mod:`outer.fe.stability` -- unstable-mode count of saddle-point tangents.
"""

from importlib import import_module

# loaded on first use: `outer.fe.threads` (which every CLI command enters) must not pull in
# scipy.sparse and scikit-fem
_EXPORTS = {
    "FixedPattern": "assembly", "QuarterDiscSpec": "mesh", "graded_quarter_disc": "mesh",
    "LinearSolver": "linear", "solve": "linear", "MixedSpace": "space",
    "count_unstable_modes": "stability", "inertia": "stability",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))

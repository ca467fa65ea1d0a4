"""outer: linear incremental theory about the uniformly compressed slab (the base layer).

Half-space homogeneous solutions, the exact spectral layer solver for slabs loaded by surface
force dipoles, linear thresholds (Biot, slab buckling), and the finite-element plumbing
(:mod:`outer.fe`) shared with the nonlinear solver of :mod:`inner`.
Lengths are in units of the reference slab thickness, stresses in units of the shear modulus.
"""

from .biot import eps_biot
from .errors import ConvergenceError, ParameterError, SulcasymError
from .prestress import HomogeneousState, check_strain

__all__ = [
    "ConvergenceError",
    "HomogeneousState",
    "ParameterError",
    "SulcasymError",
    "check_strain",
    "eps_biot",
]

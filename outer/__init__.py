"""outer: linear incremental theory about the uniformly compressed slab (the base layer).

Half-space homogeneous solutions, the exact spectral layer solver for slabs loaded by surface
force dipoles, linear thresholds (Biot, slab buckling), the sulcus pattern (support, faces,
period), and the finite-element plumbing (:mod:`outer.fe`) shared with the nonlinear solver of
:mod:`inner`. Lengths are in units of the reference slab thickness, stresses in units of the
shear modulus.
"""

from .biot import eps_biot
from .errors import ConvergenceError, ParameterError, SulcasymError
from .modes import Layer, Slab
from .pattern import FACES, SUPPORTS, Pattern
from .prestress import HomogeneousState, check_period, check_strain
from .thresholds import buckling_strain

__all__ = [
    "ConvergenceError",
    "FACES",
    "HomogeneousState",
    "Layer",
    "ParameterError",
    "Pattern",
    "SUPPORTS",
    "Slab",
    "SulcasymError",
    "buckling_strain",
    "check_period",
    "check_strain",
    "eps_biot",
]

"""The nonlinear core shared by the inner problem (:mod:`inner.sulcus`) and the slab FE
(:mod:`inner.slab`): the material, one Newton, and the continuation both domains use.

Scaling: shear modulus 1, reference coordinates, lengths in the mesh's unit (the domain radius
for the sulcus, the slab thickness for the cell).

- :mod:`inner.core.neohooke` -- mixed u-p neo-Hookean energy, residual, tangent (vectorised).
- :mod:`inner.core.newton` -- the Newton solver: line search, unilateral contact, damping,
  bordered (tip-depth) control.
"""

from .neohooke import NeoHookeMixed
from .newton import Constraints, NewtonOptions, NewtonResult, newton

__all__ = ["Constraints", "NeoHookeMixed", "NewtonOptions", "NewtonResult", "newton"]

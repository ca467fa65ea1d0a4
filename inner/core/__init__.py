"""The nonlinear core shared by the inner problem (:mod:`inner.sulcus`) and the slab FE
(:mod:`inner.slab`): the material, one Newton, and what both domains do alike.

Scaling: shear modulus 1, reference coordinates, lengths in the mesh's unit (the domain radius
for the sulcus, the slab thickness for the cell).

- :mod:`inner.core.neohooke` -- mixed u-p neo-Hookean energy, residual, tangent (vectorised).
- :mod:`inner.core.newton` -- the one Newton solver: line search, unilateral contact given as
  data (a :class:`ContactSet` with sign and offset), damping, bordered (tip-depth or
  arclength) control.
- :mod:`inner.core.continuation` -- the :class:`Domain` protocol, states, the homogeneous
  state, nucleation, transfer between meshes, the energy's strain derivative.
"""

from .continuation import (BranchPoint, Domain, State, energy_strain_derivative, homogeneous_constraints,
                           homogeneous_direction, homogeneous_field, nucleate, transfer)
from .neohooke import NeoHookeMixed
from .newton import Constraints, ContactSet, NewtonOptions, NewtonResult, backtracking, newton

__all__ = [
    "BranchPoint", "Constraints", "ContactSet", "Domain", "NeoHookeMixed", "NewtonOptions", "NewtonResult", "State",
    "backtracking", "energy_strain_derivative", "homogeneous_constraints", "homogeneous_direction",
    "homogeneous_field", "newton", "nucleate", "transfer",
]

"""The inner problem of the asymptotics: the isolated sulcus in the compressed half-space and
the constants ``eps_c``, ``a``, ``b`` it gives the matching theory.

Scaling: shear modulus 1; computational unit the domain radius ``R = 1``, inner unit the tip
depth ``h`` (see each module).

- :mod:`inner.sulcus.domain` -- the quarter-disc domain (far field ``A(eps) X``, mirror contact).
- :mod:`inner.sulcus.branch` -- nucleation, mesh transfer, branch following, ``eps_c`` two ways.
- :mod:`inner.sulcus.multipole`, :mod:`inner.sulcus.quadrupole` -- dipole and quadrupole
  strengths (reciprocity, least squares), tip pressure.
- :mod:`inner.sulcus.domain_correction` -- the finite domain's image corrections.
- :mod:`inner.sulcus.tip_local` -- the analytic tip solution (pressure coefficient).
- :mod:`inner.sulcus.inner_constants` -- the whole computation over a mesh sequence
  (its cached result: :mod:`inner.cache`).
"""

from .branch import (BranchPoint, energy_strain_derivative, energy_zero_estimate, fit_eps_c,
                     follow_branch, nucleate, relax, surface_penetration, transfer)
from .domain import SulcusDomain, SulcusState
from .inner_constants import FULL, QUICK, ComputeSettings, compute_inner_constants

__all__ = [
    "BranchPoint", "ComputeSettings", "FULL", "QUICK", "SulcusDomain", "SulcusState", "compute_inner_constants",
    "energy_strain_derivative", "energy_zero_estimate", "fit_eps_c", "follow_branch",
    "nucleate", "relax", "surface_penetration", "transfer",
]

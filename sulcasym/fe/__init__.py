"""The nonlinear FE of the slab cell compared with the matching theory.

Scaling: lengths by the reference thickness of the top layer; ``h`` the top tip depth.

Modules: :mod:`~sulcasym.fe.spec` (the simulation of a problem), :mod:`~sulcasym.fe.comparison`
(a branch against the theory: ``alpha_fe``, the energy route, ``eps_c_fe``),
:mod:`~sulcasym.fe.fits` (the finite-depth fits: ``kappa_fe``, constrained ``alpha``, the tip
mesh's threshold) and :mod:`~sulcasym.fe.run_files` (``result.json``, ``branch.csv``, VTU).
"""

from .comparison import compare, run_comparison
from .spec import simulation_spec, spec_problem

__all__ = ["compare", "run_comparison", "simulation_spec", "spec_problem"]

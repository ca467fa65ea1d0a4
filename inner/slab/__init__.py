"""The full periodic slab cell: the nonlinear FE reference the matching theory is checked
against (sulcus branches, the buckled branch of a free slab).

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; energies per
cell (half a period).

- :mod:`inner.slab.mesh` -- the mirror cell's mesh, graded toward the creases.
- :mod:`inner.slab.bending` -- the surface bending energy that regularises the fold.
- :mod:`inner.slab.cell` -- the cell: supports, mirrors, crease contact, states.
- :mod:`inner.slab.branch` -- nucleation, transfer, tip-depth and arclength continuation, fits.
- :mod:`inner.slab.simulation` -- one full run (:class:`SimulationSpec` -> :func:`simulate`).
- :mod:`inner.slab.buckled` -- the smoothly buckled branch of an unsupported slab.
"""

from .bending import SurfaceBending
from .branch import (AlphaFit, SlabBranchPoint, branch_point, fit_alpha, fit_alpha_energy, nucleate,
                     trace_arclength, trace_depths, transfer)
from .buckled import BuckledResult, BuckledSpec, buckled_branch, trough_strain
from .cell import CellState, SlabCell
from .mesh import SlabMeshSpec, slab_cell_mesh
from .simulation import SimulationResult, SimulationSpec, simulate

__all__ = [
    "AlphaFit", "BuckledResult", "BuckledSpec", "CellState", "SimulationResult", "SimulationSpec", "SlabBranchPoint",
    "SlabCell", "SlabMeshSpec", "SurfaceBending", "branch_point", "buckled_branch", "fit_alpha", "fit_alpha_energy",
    "nucleate", "simulate", "slab_cell_mesh", "trace_arclength", "trace_depths", "transfer", "trough_strain",
]

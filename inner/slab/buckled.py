"""The smoothly buckled branch of an unsupported slab (no sulcus; the black curve of Fig. 2).

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; energies per
cell (half a period).

Notes
-----
The free slab of period ``L`` loses stability at the flexural strain ``eps_b`` of the linear
theory (:func:`outer.thresholds.buckling_strain`); the cell (mirror sides, ``u2`` pinned at its
centre, see :mod:`inner.slab.cell`) keeps the flexural mode of period ``L``. The branch is traced by
the same tip-depth control as the sulcus branches: ``h = -u2(0, 0)`` (the top surface at the
mirror ``X1 = 0``, which is a trough of the mode) is prescribed and ``eps`` solved for. At the
bifurcation the pinned tip removes the critical mode, so the bordered system is regular there
and the branch starts from the flat state at ``eps_b`` without any imperfection. No contact
becomes active (the surface does not fold). The trace ends when the surface strain at the
trough, ``1 - dx1/dX1`` at ``X1 = 0``, reaches Biot's strain (the flat surface there is then
unstable at all wavelengths: the paper's end of the branch), at ``h_max``, or when Newton fails
(reported, not raised).

Expected runtime on 2 cores: ~10-30 s (~1e4 dofs, no graded tip).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.modes import Slab
from outer.thresholds import buckling_strain

from .cell import SlabCell
from .branch import trace_depths
from .mesh import SlabMeshSpec

__all__ = ["BuckledSpec", "BuckledResult", "buckled_branch", "trough_strain"]


@dataclass(frozen=True)
class BuckledSpec:
    """The buckled branch of a free slab of period ``L``.

    Parameters
    ----------
    L
        Reference period (> 0).
    h_min, h_max, n_points
        Geometric grid of trough depths traced.
    n_seg, r_min
        Mesh (:class:`inner.slab.mesh.SlabMeshSpec`); no tip needs resolving. The defaults keep
        the tangent free of spurious surface modes along the branch (one unstable mode, the
        buckling mode; measured in ``docs/slab_simulations.md``).
    max_halvings
        Depth-step halvings before the trace stops (near the end of the branch the surface
        at the trough is at Biot's threshold and Newton stalls).
    """

    L: float = 2.4
    h_min: float = 2e-3
    h_max: float = 0.1
    n_points: int = 20
    n_seg: int = 8
    r_min: float = 3e-2
    max_halvings: int = 3

    def __post_init__(self):
        if not (np.isfinite(self.L) and self.L > 0):
            raise ParameterError(f"L = {self.L!r} must be a finite positive period")
        if not (0 < self.h_min < self.h_max) or self.n_points < 2:
            raise ParameterError("need 0 < h_min < h_max and n_points >= 2")


@dataclass
class BuckledResult:
    """The traced points (``SlabBranchPoint``), the linear threshold and what produced them."""

    spec: BuckledSpec
    eps_buckling: float
    points: list
    states: list = field(repr=False)
    cell: SlabCell = field(repr=False)
    seconds: float = 0.0
    stopped: str = ""


def trough_strain(cell: SlabCell, state) -> float:
    """Surface strain ``1 - dx1/dX1`` at the top of ``X1 = 0`` (one-sided Q2 difference along
    the top face: nodes 0, 1, 2 from the mirror)."""
    X = cell.space.node_x
    top = cell.nodes["top"]
    top = top[np.argsort(X[0, top])][:3]
    x1 = X[0, top] + state.z[2 * top]
    S = X[0, top]
    d = ((x1[1] - x1[0]) * (S[2] - S[0]) ** 2 - (x1[2] - x1[0]) * (S[1] - S[0]) ** 2) / (
        (S[1] - S[0]) * (S[2] - S[0]) * (S[2] - S[1]))
    return float(1.0 - d)


def buckled_branch(spec: BuckledSpec, progress=None) -> BuckledResult:
    """Trace the buckled branch from the linear threshold (see the module notes)."""
    t0 = time.perf_counter()
    thr = buckling_strain(Slab("free"), spec.L)
    if thr is None:
        raise ParameterError(f"a free slab of period L = {spec.L} does not buckle below Biot's strain")
    eps_b = float(thr.eps)
    cell = SlabCell("free", SlabMeshSpec(L=spec.L, r_min=spec.r_min, n_seg=spec.n_seg))
    depths = np.geomspace(spec.h_min, spec.h_max, spec.n_points)
    eps_max = eps_biot()
    start = cell.homogeneous(eps_b)
    pts, sts = trace_depths(cell, start, depths, progress=progress, strict=False,
                            max_halvings=spec.max_halvings,
                            stop=lambda p, st: trough_strain(cell, st) >= eps_max)
    if not pts:
        raise ParameterError(f"no buckled equilibrium found near eps_b = {eps_b:.5f} (L = {spec.L})")
    trough = trough_strain(cell, sts[-1])
    if trough >= eps_max:
        why = f"Biot's strain reached at the trough (surface strain {trough:.4f})"
    elif len(pts) < depths.size:
        why = f"no convergence beyond h = {pts[-1].h:.4f} (trough surface strain {trough:.4f})"
    else:
        why = "h_max reached"
    return BuckledResult(spec=spec, eps_buckling=eps_b, points=pts, states=sts, cell=cell,
                         seconds=time.perf_counter() - t0, stopped=why)

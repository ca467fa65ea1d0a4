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

import functools
import time
from dataclasses import dataclass, field

import numpy as np

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.modes import Slab
from outer.thresholds import buckling_strain
from outer.validate import (L_MIN, SIM_L_MAX, check_callable, check_instance, check_int, check_real,
                            check_segments, check_tip_depth, check_tip_element)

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
        Reference period, ``1e-3 <= L <= 16`` (:data:`outer.validate.L_MIN`, the slab cell's
        largest, :data:`outer.validate.SIM_L_MAX`); :func:`buckled_branch` refuses one too short
        to buckle below Biot's strain.
    h_min, h_max, n_points
        Geometric grid of trough depths traced: ``0 < h_min < h_max <= 1``, ``2 <= n_points
        <= 1000``.
    n_seg, r_min
        Mesh (:class:`inner.slab.mesh.SlabMeshSpec`; ``n_seg`` even, ``2 <= n_seg <= 256``,
        ``1e-8 <= r_min <= 0.1``); no tip needs resolving. The defaults keep
        the tangent free of spurious surface modes along the branch (one unstable mode, the
        buckling mode; measured in ``docs/slab_simulations.md``).
    max_halvings
        Depth-step halvings before the trace stops (near the end of the branch the surface
        at the trough is at Biot's threshold and Newton stalls), ``0 <= max_halvings <= 20``.
    """

    L: float = 2.4
    h_min: float = 2e-3
    h_max: float = 0.1
    n_points: int = 20
    n_seg: int = 8
    r_min: float = 3e-2
    max_halvings: int = 3

    def __post_init__(self):
        set_ = functools.partial(object.__setattr__, self)
        set_("L", check_real(self.L, "L", lo=L_MIN, hi=SIM_L_MAX,
                             reason="a period; the slab cell is exercised up to L = 16 (a short "
                                    "period that does not buckle is refused by buckled_branch)"))
        set_("h_min", check_tip_depth(self.h_min, "h_min"))
        set_("h_max", check_tip_depth(self.h_max, "h_max"))
        if not self.h_min < self.h_max:
            raise ParameterError(f"h_min = {self.h_min:g} must be below h_max = {self.h_max:g}",
                                 parameter="h_min")
        set_("n_points", check_int(self.n_points, "n_points", lo=2, hi=1000,
                                   reason="trough depths traced"))
        set_("n_seg", check_segments(self.n_seg, "n_seg"))
        set_("r_min", check_tip_element(self.r_min, "r_min"))
        set_("max_halvings", check_int(self.max_halvings, "max_halvings", lo=0, hi=20,
                                       reason="each halves the depth step"))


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
    """Trace the buckled branch from the linear threshold (see the module notes); the
    arguments are checked before any work."""
    check_instance(spec, "spec", BuckledSpec)
    check_callable(progress, "progress")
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

"""The fixed dofs of a mirror cell of a slab: its mirror sides and its bottom support.

Scaling: lengths by the reference slab thickness; the cell is ``0 <= X1 <= L/2``,
``-1 <= X2 <= 0`` with boundaries named ``mirror0`` (``X1 = 0``), ``mirror1`` (``X1 = L/2``),
``top`` and ``bottom`` (both the linear cell of :mod:`outer.cell_mesh` and the nonlinear one of
:mod:`inner.slab.mesh` are tagged so).

Notes
-----
Mirror sides: ``u1`` fixed (zero shear). Bottom: ``sliding`` fixes ``u2`` (no shear),
``bonded`` fixes ``u``, ``free`` fixes nothing there, and the vertical rigid translation of
the cell is removed by fixing ``u2`` of one node ``pin`` chosen by the caller (the linear cell
pins the corner ``(L/2, -1)``; the nonlinear one the cell centre, a node of the flexural mode).
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..modes import check_support
from .space import MixedSpace

__all__ = ["support_dofs"]


def support_dofs(space: MixedSpace, support: str, pin: int | None = None) -> np.ndarray:
    """Sorted global dofs fixed by the mirrors and the bottom ``support`` (see the notes).

    ``pin`` (a node index) is required for ``support='free'`` and ignored otherwise.
    """
    fixed = [2 * space.boundary_nodes("mirror0"), 2 * space.boundary_nodes("mirror1")]
    bottom = space.boundary_nodes("bottom")
    if support == "sliding":
        fixed.append(2 * bottom + 1)
    elif support == "bonded":
        fixed += [2 * bottom, 2 * bottom + 1]
    elif support == "free":
        if pin is None:
            raise ParameterError("a free bottom needs the node whose u2 is pinned")
        fixed.append(np.array([2 * int(pin) + 1]))
    else:
        check_support(support)
    return np.unique(np.concatenate(fixed))

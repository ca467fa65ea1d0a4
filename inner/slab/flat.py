"""The first instability of the flat cell: where its discrete tangent first has an unstable mode.

Scaling: lengths by the reference thickness of the top layer (the grown film's, for a grown
film); ``eps`` the applied (or the film's) nominal strain.

Notes
-----
The flat state ``x_r = A X`` is an equilibrium at every strain; it is stable while the
constrained tangent (Dirichlet dofs fixed, no contact) restricted to the divergence-free
displacements has no negative eigenvalue, which :meth:`inner.slab.cell.SlabCell.unstable_modes`
counts by the inertia of the saddle-point matrix. The count goes from 0 to 1 where the first
mode the cell admits loses stability: the mirror cell of period ``L`` admits the flat layer's
modes ``cos(2 pi n X1 / L)``, ``n >= 1`` (periods ``L/n``). Bisection on the count brackets
that strain to ``tol``; each step is one factorisation of the tangent.
"""

from __future__ import annotations

from dataclasses import dataclass

from outer.errors import ParameterError

from .cell import SlabCell

__all__ = ["FlatInstability", "flat_instability"]


@dataclass(frozen=True)
class FlatInstability:
    """The bracket ``[eps_stable, eps_unstable]`` of the flat cell's first instability (both
    None when the flat cell is stable up to ``eps_max``), and the modes counted at its upper end."""

    eps_stable: float | None
    eps_unstable: float | None
    modes: int
    eps_max: float
    steps: int

    @property
    def eps(self) -> float | None:
        """The midpoint of the bracket (None when stable up to ``eps_max``)."""
        return None if self.eps_unstable is None else 0.5 * (self.eps_stable + self.eps_unstable)


def flat_instability(cell: SlabCell, eps_max: float, eps_min: float = 0.0, tol: float = 1e-5,
                     max_steps: int = 60) -> FlatInstability:
    """The strain at which the flat ``cell`` first has an unstable mode, bracketed to ``tol``
    by bisection on ``[eps_min, eps_max]`` (the flat cell must be stable at ``eps_min``)."""
    if not 0.0 <= eps_min < eps_max < 1.0:
        raise ParameterError(f"need 0 <= eps_min < eps_max < 1, got {eps_min:g}, {eps_max:g}",
                             parameter="eps_max")
    count = lambda e: cell.unstable_modes(cell.homogeneous(e))  # noqa: E731
    if count(eps_min) > 0:
        raise ParameterError(f"the flat cell is already unstable at eps = {eps_min:g}", parameter="eps_min")
    top = count(eps_max)
    if top == 0:
        return FlatInstability(None, None, 0, eps_max, 2)
    lo, hi, steps = eps_min, eps_max, 2
    while hi - lo > tol:
        if steps >= max_steps:
            raise ParameterError(f"bisection did not bracket the instability to {tol:g} in {max_steps} steps",
                                 parameter="tol")
        mid = 0.5 * (lo + hi)
        n = count(mid)
        steps += 1
        if n > 0:
            hi, top = mid, n
        else:
            lo = mid
    return FlatInstability(lo, hi, top, eps_max, steps)

"""Sulcus patterns: which slab, which faces, which period.

Scaling: lengths by the reference slab thickness; ``L`` is the reference (Lagrangian) period.
"""

from __future__ import annotations

from dataclasses import dataclass

from outer.errors import ParameterError
from outer.prestress import check_period
from outer.layer import Source
from outer.modes import SUPPORTS, Slab

__all__ = ["Pattern", "FACES"]

FACES = ("one", "both")


@dataclass(frozen=True)
class Pattern:
    """A periodic pattern of equal sulci with mirror-symmetric cells.

    Parameters
    ----------
    support
        Bottom support: ``'sliding'``, ``'bonded'`` or ``'free'`` (unsupported).
    L
        Reference period, ``0 < L < inf``.
    faces
        ``'one'``: a sulcus at ``X1 = 0`` on the top face; ``'both'``: also one on the bottom face
        at ``X1 = L/2`` (only for ``support='free'``).
    """

    support: str
    L: float
    faces: str = "one"

    def __post_init__(self):
        if self.support not in SUPPORTS:
            raise ParameterError(
                f"support = {self.support!r} is not one of {', '.join(SUPPORTS)}")
        if self.faces not in FACES:
            raise ParameterError(f"faces = {self.faces!r} is not one of {', '.join(FACES)}")
        if self.faces == "both" and self.support != "free":
            raise ParameterError(
                f"faces = 'both' needs a traction-free bottom face (support = 'free'), got "
                f"support = {self.support!r}")
        object.__setattr__(self, "L", check_period(self.L))

    @property
    def slab(self) -> Slab:
        """The slab of unit thickness with this bottom support and a free top face."""
        return Slab(bottom=self.support)

    def sources(self) -> list[Source]:
        """Unit dipoles at the sulcus points of one period."""
        out = [Source(0.0, "top", "dipole", 1.0)]
        if self.faces == "both":
            out.append(Source(0.5 * self.L, "bottom", "dipole", 1.0))
        return out

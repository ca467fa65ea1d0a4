"""Sulcus patterns: a problem (:class:`outer.problem.Problem`) and a period, validated once.

Scaling: lengths by the reference thickness of the top layer; ``L`` is the reference
(Lagrangian) period.

The rules (each with one message) are the problem's: ``support`` one of :data:`SUPPORTS` or
a :class:`outer.substrate.Substrate`, ``faces`` one of :data:`FACES`, sulci on both faces only
on a traction-free bottom; and ``L_MIN <= L <= L_MAX`` (:func:`outer.validate.check_period`).
The theory (:mod:`sulcasym.theory`), the slab FE (:mod:`inner.slab`) and the command line take
their choices and messages from here.

Examples
--------
>>> Pattern("free", 2.4, "both").slab.bottom
'free'
>>> Pattern("sliding", 2.0, "both")
Traceback (most recent call last):
...
outer.errors.ParameterError: faces = 'both' needs a traction-free bottom face (support = 'free'), got support = 'sliding'
"""

from __future__ import annotations

from dataclasses import dataclass

from .layer import Source
from .modes import SUPPORTS, Slab, check_support
from .problem import FACES, Problem
from .substrate import Substrate
from .validate import check_period

__all__ = ["Pattern", "FACES", "SUPPORTS", "check_support"]


@dataclass(frozen=True)
class Pattern:
    """A periodic pattern of equal sulci with mirror-symmetric cells.

    Parameters
    ----------
    support
        Bottom support: ``'sliding'``, ``'bonded'`` or ``'free'`` (unsupported), or a
        :class:`~outer.substrate.Substrate` (a film on a substrate).
    L
        Reference period, ``L_MIN <= L <= L_MAX``.
    faces
        ``'one'``: a sulcus at ``X1 = 0`` on the top face; ``'both'``: also one on the bottom face
        at ``X1 = L/2`` (only for ``support='free'``).
    loading
        ``'compression'`` or ``'growth'`` (:class:`outer.problem.Problem`).
    """

    support: str | Substrate
    L: float
    faces: str = "one"
    loading: str = "compression"

    def __post_init__(self):
        problem = Problem(self.support, self.faces, self.loading)
        object.__setattr__(self, "support", problem.support)  # plain strings (np.str_ too)
        object.__setattr__(self, "faces", problem.faces)
        object.__setattr__(self, "loading", problem.loading)
        object.__setattr__(self, "L", check_period(self.L))

    @property
    def problem(self) -> Problem:
        """The problem description of the pattern."""
        return Problem(self.support, self.faces, self.loading)

    @property
    def slab(self) -> Slab:
        """The layered slab of the outer problem (free top face)."""
        return self.problem.slab

    def sources(self) -> list[Source]:
        """Unit dipoles at the sulcus points of one period."""
        return self.problem.sources(self.L)

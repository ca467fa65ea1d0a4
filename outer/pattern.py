"""Sulcus patterns: which support, which faces, which period, validated once.

Scaling: lengths by the reference slab thickness; ``L`` is the reference (Lagrangian) period.

The rules (each with one message): ``support`` is one of :data:`SUPPORTS`
(:func:`check_support`, defined with the slab in :mod:`outer.modes`), ``faces`` one of :data:`FACES` (:func:`check_faces`), sulci on both
faces need a traction-free bottom (:func:`check_faces_on_support`), and ``0 < L < inf``
(:func:`outer.prestress.check_period`). :class:`Pattern` applies them when it is built; the
theory (:mod:`sulcasym.theory`), the slab FE (:mod:`inner.slab`) and the command line take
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

from .errors import ParameterError
from .layer import Source
from .modes import SUPPORTS, Slab, check_support
from .prestress import check_period

__all__ = ["Pattern", "FACES", "SUPPORTS", "check_support", "check_faces", "check_faces_on_support"]

FACES = ("one", "both")


def check_faces(faces: str) -> str:
    """``'one'`` (sulci on the top face) or ``'both'``; raises :class:`ParameterError` otherwise."""
    if faces not in FACES:
        raise ParameterError(f"faces = {faces!r} is not one of {', '.join(FACES)}")
    return faces


def check_faces_on_support(faces: str, support: str) -> None:
    """Sulci on both faces need a traction-free bottom face."""
    if faces == "both" and support != "free":
        raise ParameterError(
            f"faces = 'both' needs a traction-free bottom face (support = 'free'), got support = {support!r}")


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
        check_support(self.support)
        check_faces(self.faces)
        check_faces_on_support(self.faces, self.support)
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

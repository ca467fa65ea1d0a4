"""The inner constants the matching theory needs, and where they came from.

Scaling: ``eps_c`` is a nominal strain; ``a`` and ``b`` are the dipole and quadrupole strengths
of the isolated sulcus normalised by its tip depth (``h = 1``), in units of the slab thickness.

The package's values are computed by the inner nonlinear FE (``sulcasym inner --recompute``) and
cached with provenance by :mod:`inner.cache` (the cache's one owner: its path, its schema, its
atomic write). The theory takes them as an explicit :class:`InnerConstants` object so it can
be evaluated with any other values; every value is checked by :mod:`outer.validate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from outer.validate import check_dipole, check_estimates, check_path, check_real, check_strain, check_text

__all__ = ["InnerConstants", "load_cached_constants"]


@dataclass(frozen=True)
class InnerConstants:
    """``eps_c`` (critical strain), ``a`` (dipole), ``b`` (quadrupole), ``kappa3``, ``lambda4``
    (the higher terms' crease constants) and their provenance.

    Parameters
    ----------
    eps_c
        Critical nominal strain, ``0 < eps_c < eps_B``.
    a
        Dipole strength of the scale-free sulcus, ``-10 <= a <= -0.1`` (negative: a sulcus
        relieves the compression; see :mod:`outer.validate`).
    b
        Quadrupole strength (the ``h**3`` term; NaN: unknown), ``|b| <= 100`` if given.
    kappa3, lambda4
        The crease's constants of the ``h**4`` and ``h**5`` terms
        (:meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term`, ``quintic_term``;
        :mod:`inner.sulcus.higher_order_constants`); NaN: unknown. ``|kappa3| <= 100``,
        ``|lambda4| <= 1000`` if given.
    source
        Where the numbers came from (a file path, or ``'user'``).
    uncertainty
        Error estimates, keyed like the values: reals ``>= 0``, NaN (or ``None``) when unknown.
    """

    eps_c: float
    a: float
    b: float = float("nan")
    source: str = "user"
    uncertainty: dict = field(default_factory=dict, compare=False)
    kappa3: float = float("nan")
    lambda4: float = float("nan")

    def __post_init__(self):
        object.__setattr__(self, "eps_c", check_strain(self.eps_c, "InnerConstants.eps_c"))
        object.__setattr__(self, "a", check_dipole(self.a, "InnerConstants.a"))
        object.__setattr__(self, "b", check_real(self.b, "InnerConstants.b", lo=-100.0, hi=100.0,
                                                 allow_nan=True, reason="of order one"))
        object.__setattr__(self, "kappa3", check_real(self.kappa3, "InnerConstants.kappa3", lo=-100.0, hi=100.0,
                                                      allow_nan=True, reason="of order one"))
        object.__setattr__(self, "lambda4", check_real(self.lambda4, "InnerConstants.lambda4", lo=-1000.0,
                                                       hi=1000.0, allow_nan=True, reason="of order ten"))
        object.__setattr__(self, "source", check_text(self.source, "InnerConstants.source"))
        object.__setattr__(self, "uncertainty",
                           check_estimates(self.uncertainty, "InnerConstants.uncertainty"))


def load_cached_constants(path=None) -> InnerConstants:
    """The inner constants of a cache file (default: the package's, written by ``sulcasym
    inner --recompute``), validated by :func:`inner.cache.load`.

    Raises :class:`SulcasymError` if the package's file does not exist (the package never falls
    back to literature values) and :class:`ParameterError` if ``path`` is not a path, names no
    file, or the file is invalid (naming the file and the field).
    """
    from inner import cache  # the cache's owner (light: the FE loads only to recompute)

    data = cache.load(None if path is None else check_path(path, "path"))
    p = cache.default_path() if path is None else path
    b = data.get("b", math.nan)
    return InnerConstants(eps_c=data["eps_c"], a=data["a"], b=b, source=str(p),
                          uncertainty=dict(data.get("uncertainty", {})),
                          kappa3=data.get("kappa3", math.nan), lambda4=data.get("lambda4", math.nan))

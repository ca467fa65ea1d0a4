"""``alpha(L)`` and ``Delta E~(L)`` of a periodic pattern of equal sulci, for every support.

Scaling: lengths by the reference thickness of the top layer (the slab, or the film on a
substrate); ``L`` is the reference period, ``(1 - eps_c) L`` the Eulerian one. ``h**2 = alpha (eps - eps_c)`` with ``h`` the crease-tip depth; at
next order ``eps - eps_c = h**2/alpha + kappa h**3`` (``PatternResult.kappa``,
:mod:`sulcasym.theory.next_order`), ``h`` the depth below ``x_r = (lam X1, X2/lam)`` (an unsupported
slab's rigid translation fixed as in the FE: ``u2`` pinned at the cell centre).

Examples
--------
>>> from sulcasym.constants import InnerConstants
>>> from sulcasym.theory import alpha
>>> r = alpha(2.0, support="sliding", constants=InnerConstants(eps_c=0.35, a=-1.0))
>>> r.alpha > 0
True
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError
from outer.pattern import Pattern
from outer.problem import L_RANGE, Problem
from outer.substrate import Substrate
from outer.thresholds import check_flat_stable_periods
from outer.thresholds import longest_stable_period as _longest_stable_period
from outer.validate import check_period, check_periods, check_strain

from ..constants import InnerConstants, load_cached_constants
from .bifurcation import bifurcation_system, one_sulcus_curve
from .energy import reduced_energy_of

__all__ = ["L_RANGE", "PatternResult", "alpha", "reduced_energy", "alpha_curve",
           "longest_stable_period", "constants_or_cache"]


@dataclass(frozen=True)
class PatternResult:
    """``alpha`` and ``Delta E~`` of one periodic pattern, with what produced them."""

    pattern: Pattern
    alpha: float
    alpha_per_sulcus: tuple
    reduced_energy: float
    constants: InnerConstants

    @functools.cached_property
    def next_order(self):
        """The ``O(h)`` corrections (:func:`sulcasym.theory.next_order.next_order`, computed on first
        use): ``eps - eps_c = h**2/alpha + kappa h**3``, ``h`` below ``x_r`` in the FE's gauge."""
        from .next_order import next_order

        p = self.pattern
        return next_order(p.L, p.support, p.faces, self.constants, alpha=self.alpha, loading=p.loading)

    @functools.cached_property
    def crease_law(self):
        """The law with every computed term (:class:`sulcasym.theory.depth.CreaseLaw`, computed on
        first use, a fraction of a second): slabs only; needs the cached ``kappa3``, ``lambda4``."""
        from .depth import crease_law

        if self.pattern.problem.substrate is not None:
            raise ParameterError("the law beyond the cubic is computed for the slabs (sliding, bonded, free), "
                                 "not for a film on a substrate", parameter="support")
        return crease_law(self.next_order, self.constants)

    def depth(self, eps: float):
        """The crease depth at the strain ``eps``, with its error estimate, and for a subcritical
        pattern its fold and jump (:meth:`sulcasym.theory.depth.CreaseLaw.depth`)."""
        return self.crease_law.depth(eps)

    def strain(self, h: float):
        """The strain at the crease depth ``h``, with its error estimate
        (:meth:`sulcasym.theory.depth.CreaseLaw.strain`)."""
        return self.crease_law.strain(h)

    @property
    def problem(self) -> Problem:
        """The problem description (support, faces, loading, material)."""
        return self.pattern.problem

    @property
    def kappa(self) -> float:
        """``kappa`` of ``eps - eps_c = h**2/alpha + kappa h**3`` (see :attr:`next_order`)."""
        return self.next_order.kappa

    @property
    def nature(self) -> str:
        """``'supercritical'`` (``alpha > 0``) or ``'subcritical'``."""
        return nature_of(self.alpha)


def nature_of(alpha: float) -> str:
    """``'supercritical'`` (``alpha > 0``: ``h**2`` grows continuously) or ``'subcritical'``."""
    return "supercritical" if alpha > 0 else "subcritical"


def constants_or_cache(constants: InnerConstants | None) -> InnerConstants:
    """``constants``, checked, or the package cache's when ``None``."""
    if constants is None:
        return load_cached_constants()
    if not isinstance(constants, InnerConstants):
        raise ParameterError(f"constants must be an InnerConstants (or None for the package's "
                             f"cache), got {type(constants).__name__}", parameter="constants")
    return constants


def alpha(L: float, support: str | Substrate = "sliding", faces: str = "one",
          constants: InnerConstants | None = None, loading: str = "compression") -> PatternResult:
    """``alpha(L)`` of a periodic pattern of equal sulci, and its reduced energy.

    Parameters
    ----------
    L
        Reference period, ``1e-3 <= L <= 1e3``.
    support
        ``'sliding'``, ``'bonded'``, ``'free'`` or a :class:`~outer.substrate.Substrate` (a
        film on a substrate; :class:`outer.problem.Problem`).
    faces
        ``'one'`` or ``'both'`` (``'free'`` only).
    constants
        The inner constants; default the package's computed cache.
    loading
        ``'compression'``, or ``'growth'`` for a film grown on an unstressed substrate
        (``eps_c`` is then the film's strain, ``g_c = 1 / (1 - eps_c)``).

    Returns
    -------
    PatternResult

    Raises
    ------
    ParameterError
        For an invalid pattern, or a flat layer already linearly unstable at ``eps_c`` for
        this period (the message names the stable periods of a film).
    """
    return alpha_curve([check_period(L)], support, faces, constants, loading)[0]


def _two_sulci(pattern: Pattern, c: InnerConstants) -> PatternResult:
    """:func:`alpha` of a pattern with a sulcus on each face: its bifurcation system."""
    pattern.problem.check_flat_stable(pattern.L, c.eps_c)
    system = bifurcation_system(pattern.sources(), pattern.slab, c, pattern.L)
    per = system.depths_squared_per_delta()
    if not np.allclose(per, per[0], rtol=1e-8, atol=0.0):
        raise ParameterError(f"pattern {pattern} has unequal sulci: alpha_i = {per}")
    return PatternResult(pattern, float(per[0]), tuple(float(v) for v in per),
                         reduced_energy_of(system, pattern.L), c)


def reduced_energy(L: float, support: str | Substrate = "sliding", faces: str = "one",
                   constants: InnerConstants | None = None, loading: str = "compression") -> float:
    """``Delta E~(L) = lim E / (L delta**2)`` of the pattern (see :mod:`sulcasym.theory.energy`)."""
    return alpha(L, support, faces, constants, loading).reduced_energy


def alpha_curve(Ls, support: str | Substrate = "sliding", faces: str = "one",
                constants: InnerConstants | None = None, loading: str = "compression") -> list[PatternResult]:
    """:func:`alpha` for each period in ``Ls`` (a sequence of numbers, not a string;
    constants loaded once)."""
    Ls = check_periods(Ls)
    c = constants_or_cache(constants)
    patterns = [Pattern(support=support, L=L, faces=faces, loading=loading) for L in Ls]
    problem = patterns[0].problem
    if problem.faces != "one":  # two sulci a period: the bifurcation system of each
        return [_two_sulci(p, c) for p in patterns]
    # one sulcus a period: alpha = 1 / (a M) for all periods in one batched modal solve (the
    # bifurcation system's value to the last bit for the slabs; tests/theory/test_theory.py)
    if problem.substrate is None:
        check_flat_stable_periods(problem.slab, c.eps_c, Ls)
    else:
        for L in Ls:
            problem.check_flat_stable(L, c.eps_c)
    a, E = one_sulcus_curve(problem, Ls, c)
    return [PatternResult(p, float(x), (float(x),), float(e), c) for p, x, e in zip(patterns, a, E)]


def longest_stable_period(support: str, eps: float) -> float:
    """Largest period ``L <= 1e3`` for which the flat slab is linearly stable at ``eps``
    (``inf`` if all are; :func:`outer.thresholds.longest_stable_period`).

    Supported slabs have no threshold below Biot's. An unsupported slab buckles flexurally at
    long wavelengths: this solves ``eps_buckle(k = 2 pi / L) = eps`` for ``L``. A film on a
    substrate is refused: its stable periods are windows, not a longest period
    (:meth:`outer.problem.Problem.stable_windows`).
    """
    if isinstance(support, Substrate):
        raise ParameterError("support must be a slab support (sliding, bonded or free): the stable "
                             "periods of a film on a substrate are windows, not a longest period "
                             "(Problem(Substrate(...)).stable_windows)", parameter="support")
    return _longest_stable_period(Problem(support).slab, check_strain(eps))

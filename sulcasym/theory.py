"""Public API of the matching theory: ``alpha(L)``, ``Delta E~(L)`` and the selected wavelength.

Scaling: lengths by the reference slab thickness; ``L`` is the reference period, ``(1 - eps_c)
L`` the Eulerian one. ``h**2 = alpha (eps - eps_c)`` with ``h`` the crease-tip depth; at
next order ``eps - eps_c = h**2/alpha + kappa h**3`` (``PatternResult.kappa``,
:mod:`sulcasym.next_order`), ``h`` the depth below ``x_r = (lam X1, X2/lam)`` (an unsupported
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
from outer.modes import SUPPORTS, Slab
from outer.thresholds import longest_stable_period as _longest_stable_period
from outer.validate import check_choice, check_int, check_period, check_periods, check_strain

from .bifurcation import bifurcation_system
from .constants import InnerConstants, load_cached_constants
from .energy import reduced_energy_of, refuse_sign_change
from outer.pattern import Pattern

L_RANGE = (0.25, 12.0)  # default wavelength search range, in thicknesses

__all__ = ["L_RANGE", "PatternResult", "WavelengthResult", "alpha", "reduced_energy", "alpha_curve",
           "longest_stable_period", "select_wavelength"]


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
        """The ``O(h)`` corrections (:func:`sulcasym.next_order.next_order`, computed on first
        use): ``eps - eps_c = h**2/alpha + kappa h**3``, ``h`` below ``x_r`` in the FE's gauge."""
        from .next_order import next_order

        p = self.pattern
        return next_order(p.L, p.support, p.faces, self.constants, alpha=self.alpha)

    @property
    def kappa(self) -> float:
        """``kappa`` of ``eps - eps_c = h**2/alpha + kappa h**3`` (see :attr:`next_order`)."""
        return self.next_order.kappa

    @property
    def nature(self) -> str:
        """``'supercritical'`` (``alpha > 0``) or ``'subcritical'``."""
        return "supercritical" if self.alpha > 0 else "subcritical"


def _constants(constants: InnerConstants | None) -> InnerConstants:
    if constants is None:
        return load_cached_constants()
    if not isinstance(constants, InnerConstants):
        raise ParameterError(f"constants must be an InnerConstants (or None for the package's "
                             f"cache), got {type(constants).__name__}", parameter="constants")
    return constants


def alpha(L: float, support: str = "sliding", faces: str = "one",
          constants: InnerConstants | None = None) -> PatternResult:
    """``alpha(L)`` of a periodic pattern of equal sulci, and its reduced energy.

    ``constants`` defaults to the package's computed cache. Raises :class:`ParameterError` for
    an invalid pattern or a flat slab already linearly unstable at ``eps_c``.
    """
    c = _constants(constants)
    pattern = Pattern(support=support, L=check_period(L), faces=faces)
    system = bifurcation_system(pattern.sources(), pattern.slab, c, pattern.L)
    per = system.depths_squared_per_delta()
    if not np.allclose(per, per[0], rtol=1e-8, atol=0.0):
        raise ParameterError(f"pattern {pattern} has unequal sulci: alpha_i = {per}")
    return PatternResult(pattern, float(per[0]), tuple(float(v) for v in per),
                         reduced_energy_of(system, pattern.L), c)


def reduced_energy(L: float, support: str = "sliding", faces: str = "one",
                   constants: InnerConstants | None = None) -> float:
    """``Delta E~(L) = lim E / (L delta**2)`` of the pattern (see :mod:`sulcasym.energy`)."""
    return alpha(L, support, faces, constants).reduced_energy


def alpha_curve(Ls, support: str = "sliding", faces: str = "one",
                constants: InnerConstants | None = None) -> list[PatternResult]:
    """:func:`alpha` for each period in ``Ls`` (a sequence of numbers, not a string;
    constants loaded once)."""
    Ls = check_periods(Ls)
    c = _constants(constants)
    return [alpha(L, support, faces, c) for L in Ls]


def longest_stable_period(support: str, eps: float) -> float:
    """Largest period ``L <= 1e3`` for which the flat slab is linearly stable at ``eps``
    (``inf`` if all are; :func:`outer.thresholds.longest_stable_period`).

    Supported slabs have no threshold below Biot's. An unsupported slab buckles flexurally at
    long wavelengths: this solves ``eps_buckle(k = 2 pi / L) = eps`` for ``L``.
    """
    check_choice(support, "support", SUPPORTS)
    return _longest_stable_period(Slab(bottom=support), check_strain(eps))


@dataclass(frozen=True)
class WavelengthResult:
    """The period minimising ``Delta E~``, with the search that found it."""

    L: float
    L_eulerian: float
    alpha: float
    reduced_energy: float
    support: str
    faces: str
    constants: InnerConstants
    search_range: tuple
    at_boundary: bool


def select_wavelength(support: str = "sliding", faces: str = "one",
                      constants: InnerConstants | None = None,
                      L_range: tuple[float, float] | None = None,
                      n_grid: int = 80) -> WavelengthResult:
    """Minimise ``Delta E~(L)`` over ``L``: a log grid, then bounded Brent refinement.

    The default range is ``L_RANGE = (0.25, 12)`` (in thicknesses), cut below the longest
    stable period of an unsupported slab; ``n_grid`` (``3 <= n_grid <= 1000``) grid points.
    ``at_boundary`` flags a minimum on the range's edge.
    """
    from scipy.optimize import minimize_scalar  # lazy import (CLI start-up time)

    check_choice(support, "support", SUPPORTS)
    n_grid = check_int(n_grid, "n_grid", lo=3, hi=1000,
                       reason="at least one interior point to refine; the cost is one alpha per point")
    c = _constants(constants)
    if L_range is None:
        L_range = L_RANGE
    if isinstance(L_range, (str, bytes)) or not hasattr(L_range, "__len__") or len(L_range) != 2:
        raise ParameterError(f"L_range = {L_range!r} must be a pair (L_min, L_max)", parameter="L_range")
    lo, hi0 = check_period(L_range[0], "L_min"), check_period(L_range[1], "L_max")
    L_stable = longest_stable_period(support, c.eps_c)
    hi = min(hi0, 0.999 * L_stable)
    if not lo < hi:
        cut = (f" (the flat {support} slab is unstable at eps_c = {c.eps_c:.6f} for L >= "
               f"{L_stable:.5g})" if hi < hi0 else "")
        raise ParameterError(f"empty wavelength search range {lo:g} <= L <= {hi:g}{cut}; valid: "
                             "L_min < L_max", parameter="L_min")
    grid = np.geomspace(lo, hi, n_grid)
    results = [alpha(L, support, faces, c) for L in grid]
    refuse_sign_change(grid, [r.alpha for r in results], f"support = {support!r}, faces = {faces!r}",
                       "restrict the search range to one side of it (L_range in the API, "
                       "--L-min/--L-max on the command line), or use `alpha`", parameter="L_range")
    values = np.array([r.reduced_energy for r in results])
    i = int(np.argmin(values))
    at_boundary = i in (0, n_grid - 1)
    if at_boundary:
        L_best = float(grid[i])
    else:
        res = minimize_scalar(lambda L: reduced_energy(L, support, faces, c),
                              bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                              options={"xatol": 1e-6, "maxiter": 200})
        if not res.success:
            raise ParameterError(f"wavelength refinement failed: {res.message}")
        L_best = float(res.x)
    best = alpha(L_best, support, faces, c)
    return WavelengthResult(L_best, (1 - c.eps_c) * L_best, best.alpha, best.reduced_energy,
                            support, faces, c, (float(lo), float(hi)), at_boundary)

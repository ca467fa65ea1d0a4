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
from outer.thresholds import mode_thresholds

from .bifurcation import bifurcation_system
from .constants import InnerConstants, load_cached_constants
from .energy import reduced_energy_of
from .patterns import Pattern

__all__ = ["PatternResult", "WavelengthResult", "alpha", "reduced_energy", "alpha_curve",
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
    return load_cached_constants() if constants is None else constants


def alpha(L: float, support: str = "sliding", faces: str = "one",
          constants: InnerConstants | None = None) -> PatternResult:
    """``alpha(L)`` of a periodic pattern of equal sulci, and its reduced energy.

    ``constants`` defaults to the package's computed cache. Raises :class:`ParameterError` for
    an invalid pattern or a flat slab already linearly unstable at ``eps_c``.
    """
    c = _constants(constants)
    pattern = Pattern(support=support, L=L, faces=faces)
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
    """:func:`alpha` for each period in ``Ls`` (constants loaded once)."""
    c = _constants(constants)
    return [alpha(L, support, faces, c) for L in Ls]


def longest_stable_period(support: str, eps: float) -> float:
    """Largest period for which the flat slab is linearly stable at ``eps`` (``inf`` if all).

    Supported slabs have no threshold below Biot's. An unsupported slab buckles flexurally at
    long wavelengths: this solves ``eps_buckle(k = 2 pi / L) = eps`` for ``L``.
    """
    if support != "free":
        return float("inf")
    from scipy.optimize import brentq  # lazy: keeps `sulcasym alpha` start-up short

    slab = Pattern("free", 1.0).slab

    def excess(k):
        t = mode_thresholds(k, slab)
        return (t[0].eps if t else 1.0) - eps

    k_hi = 2 * np.pi / 0.05
    k_lo = 1e-3
    while excess(k_lo) > 0:
        k_lo /= 10
    return float(2 * np.pi / brentq(excess, k_lo, k_hi, xtol=1e-12))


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

    The default range is ``0.25 <= L <= 12`` (in thicknesses), cut below the longest stable
    period of an unsupported slab. ``at_boundary`` flags a minimum on the range's edge.
    """
    from scipy.optimize import minimize_scalar  # lazy import (CLI start-up time)

    c = _constants(constants)
    lo, hi = L_range if L_range is not None else (0.25, 12.0)
    hi = min(hi, 0.999 * longest_stable_period(support, c.eps_c))
    if not (0 < lo < hi):
        raise ParameterError(f"empty wavelength search range {lo} < L < {hi}")
    grid = np.geomspace(lo, hi, n_grid)
    results = [alpha(L, support, faces, c) for L in grid]
    signs = np.sign([r.alpha for r in results])
    if np.any(signs != signs[0]):
        j = int(np.argmax(signs != signs[0]))
        raise ParameterError(
            f"alpha changes sign between L = {grid[j - 1]:.4g} and L = {grid[j]:.4g} for "
            f"support = {support!r}, faces = {faces!r}: the sulci there are neither super- nor "
            "subcritical at this order (h**2 / delta diverges) and Delta E~ is unbounded, so "
            "no wavelength is selected; pass L_range on one side of it, or use `alpha`")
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

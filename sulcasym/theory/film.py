"""Creases in a film bonded to a compliant substrate: the batched curve ``alpha(L)`` and its
poles.

Scaling: lengths by the reference film thickness, stresses by the film's shear modulus; ``R =
mu_substrate / mu_film``, ``D`` the substrate depth (``None``: a half-space); ``L`` the reference
period; ``h**2 = alpha (eps - eps_c)``.

Notes
-----
The film on a substrate is a support like the slab's (:class:`outer.problem.Problem`): its
``alpha``, reduced energy, next order and selected period come from :func:`sulcasym.theory.alpha`
and :func:`sulcasym.theory.select_wavelength`. The crease is small against the film and lies in
the film's material, so the inner problem and its constants ``(eps_c, a)`` are unchanged; only
the outer response changes. One sulcus per period on the film's top face: ``alpha = 1 / (a M)``
with ``M`` the regular surface strain of a periodic row of unit dipoles in the bilayer
(:func:`outer.layer.regular_surface_strains`), and ``Delta E~ = m a alpha / (2 L)``
(:mod:`sulcasym.theory.energy`; ``m`` the film's moment per unit amplitude). This module
evaluates both for many periods in one batched modal solve (the tests check it against
:func:`sulcasym.theory.alpha`), and finds the periods where ``alpha`` changes sign.

The expansion is about the flat bilayer at ``eps_c``: a period for which the flat bilayer has
already wrinkled at ``eps_c`` (some harmonic ``2 pi n / L`` in the unstable band of
:func:`outer.substrate.unstable_band`) is refused by :func:`sulcasym.theory.alpha`, naming the
stable windows. A search range over which ``alpha`` changes sign selects no period: the sign
change is a pole of ``alpha`` (``1/alpha`` crosses zero) where ``Delta E~`` is unbounded.
"""

from __future__ import annotations

import math

import numpy as np

from outer.problem import L_RANGE, Problem
from outer.substrate import Substrate

from ..constants import InnerConstants, load_cached_constants
from .bifurcation import one_sulcus_curve

__all__ = ["film_curve", "alpha_poles", "window_grid", "EDGE_MARGIN"]

#: Relative margin kept from the edge of a stability window (the response diverges there).
EDGE_MARGIN = 1e-6


def film_curve(Ls, substrate: Substrate, constants: InnerConstants | None = None,
               loading: str = "compression") -> tuple[np.ndarray, np.ndarray]:
    """``(alpha, Delta E~)`` at every period in ``Ls``, one batched modal solve (no checks).

    The caller makes sure the flat bilayer is stable at ``eps_c`` for these periods
    (:meth:`outer.problem.Problem.stable_windows`); :func:`sulcasym.theory.alpha` checks it.
    ``loading='growth'``: the film grown on an unstressed substrate (:mod:`outer.growth`).
    """
    c = load_cached_constants() if constants is None else constants
    return one_sulcus_curve(Problem(substrate, "one", loading), Ls, c)


def window_grid(a: float, b: float, lo: float, hi: float, n_grid: int) -> np.ndarray:
    """Log grid over the stable window ``(a, b)`` of the range ``(lo, hi)``: ``n_grid``
    points over the whole range (at least 8 in a window narrower than the range), kept off a
    window's edges inside the range by :data:`EDGE_MARGIN`."""
    if a == lo and b == hi:
        return np.geomspace(lo, hi, n_grid)
    a_in = a if a == lo else a * (1 + EDGE_MARGIN)
    b_in = b if b == hi else b * (1 - EDGE_MARGIN)
    n = max(8, int(math.ceil(n_grid * math.log(b_in / a_in) / math.log(hi / lo))))
    return np.geomspace(a_in, b_in, n)


def alpha_poles(substrate: Substrate, constants: InnerConstants | None = None,
                L_range: tuple[float, float] | None = None, n_grid: int = 80,
                windows: list | None = None, loading: str = "compression") -> list[float]:
    """Periods in the stable windows of ``L_range`` where ``alpha`` changes sign.

    There the regular surface strain ``M`` of the row of dipoles vanishes, ``1/alpha = a M``
    crosses zero and ``alpha`` has a pole: shorter periods (``M`` of the sign of the half-space,
    ``alpha > 0``) are supercritical, longer ones subcritical. Brackets from the log grid of
    :func:`window_grid`, roots by Brent's method to ``1e-12``. ``windows`` may pass the stable
    windows already computed by :func:`outer.substrate.stable_periods`.
    """
    from scipy.optimize import brentq  # lazy import

    c = load_cached_constants() if constants is None else constants
    lo, hi = L_RANGE if L_range is None else L_range
    problem = Problem(substrate, "one", loading)
    poles = []
    if windows is None:
        windows = problem.stable_windows(c.eps_c, lo, hi)
    for a, b in windows:
        grid = window_grid(a, b, lo, hi, n_grid)
        M = problem.regular_surface_strains(c.eps_c, grid)
        for j in np.nonzero(np.sign(M[1:]) != np.sign(M[:-1]))[0]:
            poles.append(brentq(lambda L: problem.regular_surface_strains(c.eps_c, [L])[0],
                                grid[j], grid[j + 1], xtol=1e-12, rtol=1e-12, maxiter=100))
    return poles

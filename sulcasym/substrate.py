"""Creases in a film bonded to a compliant substrate: ``alpha(L; R, D)``, the reduced energy and
the period selected at onset.

Scaling: lengths by the reference film thickness, stresses by the film's shear modulus; ``R =
mu_substrate / mu_film``, ``D`` the substrate depth (``None``: a half-space); ``L`` the reference
period, ``(1 - eps_c) L`` the Eulerian one; ``h**2 = alpha (eps - eps_c)``.

Notes
-----
The crease is small against the film and lies in the film's material, so the inner problem and
its constants ``(eps_c, a)`` are unchanged; only the outer response changes. One sulcus per
period on the film's top face: ``alpha = 1 / (a M)`` with ``M`` the regular surface strain of a
periodic row of unit dipoles in the bilayer (:func:`outer.layer.regular_surface_strains`), and
``Delta E~ = m a alpha / (2 L)`` (:mod:`sulcasym.energy`; ``m`` the film's moment per unit
amplitude, the loaded face being the film's). Both are evaluated for many periods in one
batched modal solve; :func:`crease_alpha` also goes through
:func:`sulcasym.bifurcation.bifurcation_system` and the tests check the two routes agree.

**Refusals.** The expansion is about the flat bilayer at ``eps_c``: a period for which the flat
bilayer has already wrinkled at ``eps_c`` (some harmonic ``2 pi n / L`` in the unstable band of
:func:`outer.substrate.unstable_band`) is refused, naming the stable windows. As for the
unsupported slab, a search range over which ``alpha`` changes sign selects no period: the sign
change is a pole of ``alpha`` (``1/alpha`` crosses zero) where ``Delta E~`` is unbounded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError
from outer.layer import Source, moment_per_amplitude, regular_surface_strains
from outer.prestress import check_period
from outer.substrate import Substrate, stable_periods, wrinkling_strain

from .bifurcation import bifurcation_system
from .constants import InnerConstants, load_cached_constants
from .energy import reduced_energy_of, refuse_sign_change

__all__ = ["CreaseResult", "CreaseSelection", "crease_alpha", "crease_alpha_curve",
           "alpha_poles", "select_crease_period", "DEFAULT_L_RANGE"]

#: Default period search range (film thicknesses), as :func:`sulcasym.theory.select_wavelength`.
DEFAULT_L_RANGE = (0.25, 12.0)
#: Relative margin kept from the edge of a stability window (the response diverges there).
_EDGE_MARGIN = 1e-6


@dataclass(frozen=True)
class CreaseResult:
    """``alpha`` and ``Delta E~`` of one periodic row of creases in the film's top face."""

    substrate: Substrate
    L: float
    alpha: float
    reduced_energy: float
    constants: InnerConstants

    @property
    def nature(self) -> str:
        """``'supercritical'`` (``alpha > 0``) or ``'subcritical'``."""
        return "supercritical" if self.alpha > 0 else "subcritical"


def _constants(constants):
    return load_cached_constants() if constants is None else constants


def _check_flat_stable(substrate: Substrate, L: float, eps_c: float) -> None:
    eps_w = wrinkling_strain(substrate, L)
    if np.isfinite(eps_w) and eps_w <= eps_c:
        windows = stable_periods(substrate, eps_c, *DEFAULT_L_RANGE)
        where = ", ".join(f"{a:.4g} < L < {b:.4g}" for a, b in windows) or "none"
        raise ParameterError(
            f"the flat bilayer ({substrate.describe()}) of period L = {L:g} wrinkles at eps = "
            f"{eps_w:.6f}, below eps_c = {eps_c:.6f}, so creases cannot set in from the flat "
            f"state; valid: periods for which it is still flat at eps_c (in "
            f"{DEFAULT_L_RANGE[0]:g} <= L <= {DEFAULT_L_RANGE[1]:g}: {where})")


@dataclass(frozen=True)
class FilmPattern:
    """Creases on the film's top face, period ``L``, on ``substrate`` (the ``pattern`` of a
    :class:`~sulcasym.next_order.NextOrderResult` for a film)."""

    substrate: Substrate
    L: float
    support: str = "substrate"
    faces: str = "one"


def crease_next_order(L: float, substrate: Substrate, constants: InnerConstants | None = None,
                      alpha: float | None = None):
    """The ``O(h)`` corrections (``kappa``, ``kappa_E``, ...) of creases on the film's top, as
    :func:`sulcasym.next_order.next_order` for the slabs: the same expansion on the bilayer's
    spectral fields. Depth gauge: below ``x_r`` with the rigid base (``D`` finite) or the deep
    substrate fixed, like the slab FE's bonded base. Refuses a period whose flat bilayer has
    wrinkled at ``eps_c``, like :func:`crease_alpha`; ``alpha`` may be passed if already known."""
    from .next_order import expand  # lazy: next_order is the heavier module

    c = _constants(constants)
    L = check_period(L)
    _check_flat_stable(substrate, L, c.eps_c)
    return expand(FilmPattern(substrate, L), substrate.slab, [Source(0.0, "top")], None, c, alpha)


def crease_alpha_curve(Ls, substrate: Substrate,
                       constants: InnerConstants | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(alpha, Delta E~)`` at every period in ``Ls``, one batched modal solve (no checks).

    The caller must make sure the flat bilayer is stable at ``eps_c`` for these periods
    (:func:`outer.substrate.stable_periods`); :func:`crease_alpha` checks it.
    """
    c = _constants(constants)
    Ls = np.atleast_1d(np.asarray(Ls, dtype=float))
    M = regular_surface_strains(substrate.slab, c.eps_c, Ls)
    alpha = 1.0 / (c.a * M)
    return alpha, moment_per_amplitude(c.eps_c) * c.a * alpha / (2.0 * Ls)


def crease_alpha(L: float, substrate: Substrate,
                 constants: InnerConstants | None = None) -> CreaseResult:
    """``alpha(L)`` and ``Delta E~(L)`` of creases on the film's top face, period ``L``.

    Raises :class:`ParameterError` if the flat bilayer has wrinkled at ``eps_c`` for period
    ``L``, or for an invalid ``L``.
    """
    c = _constants(constants)
    L = check_period(L)
    _check_flat_stable(substrate, L, c.eps_c)
    system = bifurcation_system([Source(0.0, "top")], substrate.slab, c, L)
    a = float(system.depths_squared_per_delta()[0])
    return CreaseResult(substrate, L, a, reduced_energy_of(system, L), c)


def _window_grid(a: float, b: float, lo: float, hi: float, n_grid: int) -> np.ndarray:
    """Log grid over the stable window ``(a, b)`` of the range ``(lo, hi)``, edges kept off."""
    a_in = a if a == lo else a * (1 + _EDGE_MARGIN)
    b_in = b if b == hi else b * (1 - _EDGE_MARGIN)
    n = max(8, int(math.ceil(n_grid * math.log(b_in / a_in) / math.log(hi / lo))))
    return np.geomspace(a_in, b_in, n)


def alpha_poles(substrate: Substrate, constants: InnerConstants | None = None,
                L_range: tuple[float, float] | None = None, n_grid: int = 80,
                windows: list | None = None) -> list[float]:
    """Periods in the stable windows of ``L_range`` where ``alpha`` changes sign.

    There the regular surface strain ``M`` of the row of dipoles vanishes, ``1/alpha = a M``
    crosses zero and ``alpha`` has a pole: shorter periods (``M`` of the sign of the half-space,
    ``alpha > 0``) are supercritical, longer ones subcritical. Brackets from the log grid of
    :func:`select_crease_period`, roots by Brent's method to ``1e-12``. ``windows`` may pass
    the stable windows already computed by :func:`outer.substrate.stable_periods`.
    """
    from scipy.optimize import brentq  # lazy import

    c = _constants(constants)
    lo, hi = DEFAULT_L_RANGE if L_range is None else L_range
    slab = substrate.slab
    poles = []
    if windows is None:
        windows = stable_periods(substrate, c.eps_c, lo, hi)
    for a, b in windows:
        grid = _window_grid(a, b, lo, hi, n_grid)
        M = regular_surface_strains(slab, c.eps_c, grid)
        for j in np.nonzero(np.sign(M[1:]) != np.sign(M[:-1]))[0]:
            poles.append(brentq(lambda L: regular_surface_strains(slab, c.eps_c, [L])[0],
                                grid[j], grid[j + 1], xtol=1e-12, rtol=1e-12, maxiter=100))
    return poles


@dataclass(frozen=True)
class CreaseSelection:
    """The period minimising ``Delta E~`` over the periods where the flat bilayer is stable.

    ``windows``: the stable period windows searched; ``at_boundary``: ``None`` for an
    interior minimum, ``'range'`` if it sits on the edge of the search range, ``'stability'``
    if on the edge of a stability window (the longest period still flat at ``eps_c``).
    """

    substrate: Substrate
    L: float
    L_eulerian: float
    alpha: float
    reduced_energy: float
    constants: InnerConstants
    search_range: tuple
    windows: tuple
    at_boundary: str | None

    @property
    def nature(self) -> str:
        """``'supercritical'`` (``alpha > 0``) or ``'subcritical'``."""
        return "supercritical" if self.alpha > 0 else "subcritical"


def select_crease_period(substrate: Substrate, constants: InnerConstants | None = None,
                         L_range: tuple[float, float] | None = None,
                         n_grid: int = 80, windows: list | None = None) -> CreaseSelection:
    """Minimise ``Delta E~(L)`` over the stable windows of ``L_range`` (default 0.25..12).

    A log grid of about ``n_grid`` periods (at least 8 per window), then bounded Brent
    refinement. Raises :class:`ParameterError` if no period in the range is flat at ``eps_c``,
    or if ``alpha`` changes sign inside a window (no period is selected at this order).
    ``windows``: the stable windows, if already computed.
    """
    from scipy.optimize import minimize_scalar  # lazy import (CLI start-up time)

    c = _constants(constants)
    lo, hi = DEFAULT_L_RANGE if L_range is None else L_range
    if windows is None:
        windows = stable_periods(substrate, c.eps_c, lo, hi)
    if not windows:
        raise ParameterError(
            f"the flat bilayer ({substrate.describe()}) has wrinkled at eps_c = {c.eps_c:.6f} "
            f"for every period in {lo:g} <= L <= {hi:g}: no crease period can be selected")
    best = None
    for a, b in windows:
        grid = _window_grid(a, b, lo, hi, n_grid)
        alpha, energy = crease_alpha_curve(grid, substrate, c)
        refuse_sign_change(grid, alpha, f"the {substrate.describe()}",
                           "alpha_poles locates the sign change; pass L_range on one side of it, "
                           "or use alpha at one period")
        i = int(np.argmin(energy))
        if best is None or energy[i] < best[0]:
            best = (energy[i], i, grid, (a, b))
    _, i, grid, (a, b) = best
    if i in (0, grid.size - 1):
        L_best = float(grid[i])
        edge = L_best == lo if i == 0 else L_best == hi
        at_boundary = "range" if edge else "stability"
    else:
        res = minimize_scalar(lambda L: crease_alpha_curve([L], substrate, c)[1][0],
                              bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                              options={"xatol": 1e-6, "maxiter": 200})
        if not res.success:
            raise ParameterError(f"crease period refinement failed: {res.message}")
        L_best, at_boundary = float(res.x), None
    alpha, energy = crease_alpha_curve([L_best], substrate, c)
    return CreaseSelection(substrate, L_best, (1 - c.eps_c) * L_best, float(alpha[0]),
                           float(energy[0]), c, (float(lo), float(hi)), tuple(windows),
                           at_boundary)

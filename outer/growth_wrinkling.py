"""Wrinkling of a film grown by ``g`` on an unstressed substrate: ``eps_w(k)``, its minimum over
the period, and the modulus ratio ``R*`` at which that minimum is a given strain.

Scaling: as :mod:`outer.growth` (lengths by the grown film thickness, ``k`` and ``L`` the grown
film's reference wavenumber and period, the current period ``lam L``; strains are the film's,
``eps = 1 - 1/g``, and every result also gives ``g = 1 / (1 - eps)``).

Notes
-----
``eps_w(k)`` is the lowest root of the scaled determinant of :func:`outer.growth.mode_determinant`
below ``eps_B`` (Biot's, the film surface's short-wave limit): bracketed on a strain grid and
polished by the Illinois method (:func:`lowest_threshold`). A period ``L`` wrinkles at ``min_n
eps_w(2 pi n / L)`` and ``g_w = 1 / (1 - eps_w)``. Unlike the bilayer compressed together (whose
half-space substrate returns to ``eps_B`` as ``k -> 0``), long waves of the grown film are
stable (as ``k -> 0`` at fixed ``R`` the unstressed substrate resists them like a foundation
and no root is below ``eps_B``), and
``eps_w(k)`` has an interior minimum (:func:`critical_wrinkling`). At small ``R`` it tends to the
plate on an incompressible half-space of :func:`outer.substrate.classical_wrinkling` (the
substrate's prestress is negligible at small strain); near ``R = 1`` the grown film wrinkles
well below the compressed bilayer (at ``R = 1``, ``eps_w = 0.374`` where the bilayer compressed
together is one half-space, stable to ``eps_B``), and from ``R ~ 1.9`` on no mode is below
``eps_B``. ``R*`` (:func:`critical_modulus_ratio`) is the ratio at which the minimum equals a
given strain (at ``eps_c``: below ``R*`` the grown film wrinkles before it creases).

Costs: :func:`critical_wrinkling` about 0.05 s, :func:`critical_modulus_ratio` about 0.5 s.

Examples
--------
>>> from outer.substrate import Substrate
>>> w = critical_wrinkling(Substrate(0.1))
>>> bool(0.0 < w.eps < 0.35), round(w.g * (1.0 - w.eps), 12)
(True, 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .biot import eps_biot
from .errors import ConvergenceError, ParameterError
from .growth import mode_determinant
from .minimize import minimize_bounded
from .substrate import Substrate, windows_from_band
from .validate import (check_instance, check_int, check_modulus_ratio, check_period, check_real,
                       check_sequence, check_strain, check_substrate_depth)

__all__ = ["lowest_threshold", "wrinkling_curve", "wrinkling_strain", "GrowthWrinkling",
           "critical_wrinkling", "critical_modulus_ratio", "unstable_band", "stable_periods",
           "K_MIN", "K_MAX"]

#: Wavenumbers scanned for the minimum of ``eps_w(k)`` (as :mod:`outer.substrate`).
K_MIN, K_MAX, N_K = 1e-3, 60.0, 22
#: Strain grid on which the lowest sign change of the determinant is bracketed.
_EPS_GRID = np.concatenate([np.geomspace(1e-6, 0.02, 30), np.linspace(0.02, 1.0, 393)[1:]])
_RESOLUTION = 1e-11  # roots this close to eps_max are not resolved (as outer.thresholds)
_MAX_ILLINOIS, _ROOT_TOL = 100, 1e-14
_CHUNK = 128  # wavenumbers per batched determinant (128 x 423 strains)


@lru_cache(maxsize=1)
def _eps_b() -> float:
    return eps_biot()


def lowest_threshold(determinant, k, eps_max: float | None = None) -> np.ndarray:
    """The lowest strain ``< eps_max`` (default ``eps_B``) at which ``determinant`` changes
    sign, per wavenumber; ``NaN`` where there is none.

    Parameters
    ----------
    determinant
        ``determinant(k, eps) -> array`` over equal-shaped 1-d arrays of pairs.
    k
        Wavenumbers, 1-d.
    eps_max
        Upper end of the search, ``0 < eps_max < 1`` (the bonded-slab limit has roots above
        ``eps_B``).

    Notes
    -----
    The sign change is bracketed on a grid (geometric from ``1e-6`` to ``0.02``, then steps
    of ``0.0025``) and polished by the Illinois method to ``1e-14``, ``_CHUNK`` wavenumbers at
    a time (memory stays bounded for the thousands of harmonics of ``L = 1e3``); raises
    :class:`ConvergenceError` after ``100`` steps. Two roots within one grid step are missed
    (the tests find no sign change below the roots on a grid ten times finer).
    """
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if not np.all(np.isfinite(k) & (k > 0)):
        raise ParameterError("wavenumbers k must be finite numbers > 0", parameter="k")
    top = _eps_b() - _RESOLUTION if eps_max is None else check_real(
        eps_max, "eps_max", lo=0.0, hi=1.0, lo_open=True, hi_open=True) - _RESOLUTION
    grid = np.append(_EPS_GRID[_EPS_GRID < top], top)
    out = np.full(k.shape, np.nan)
    for start in range(0, k.size, _CHUNK):
        part = k[start:start + _CHUNK]
        out[start:start + part.size] = _lowest_roots(determinant, part, grid)
    return out


def _lowest_roots(determinant, k: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """:func:`lowest_threshold` of one chunk of wavenumbers on the strain ``grid``."""
    d = determinant(np.repeat(k, grid.size), np.tile(grid, k.size)).reshape(k.size, grid.size)
    change = np.sign(d[:, 1:]) != np.sign(d[:, :-1])
    has = np.any(change, axis=1)
    j = np.argmax(change, axis=1)[has]
    rows = np.nonzero(has)[0]
    a, b, fa, fb = grid[j], grid[j + 1], d[rows, j], d[rows, j + 1]
    kk = k[has]
    history = []
    for _ in range(_MAX_ILLINOIS):
        history.append(float(np.max(np.abs(b - a), initial=0.0)))
        if history[-1] < _ROOT_TOL:
            break
        c = np.where(fb != fa, b - fb * (b - a) / np.where(fb != fa, fb - fa, 1.0), 0.5 * (a + b))
        c = np.where((c - a) * (c - b) < 0, c, 0.5 * (a + b))
        fc = determinant(kk, c)
        flip = np.sign(fc) != np.sign(fb)
        a, fa = np.where(flip, b, a), np.where(flip, fb, 0.5 * fa)
        b, fb = c, fc
        a = np.where(fc == 0, c, a)
    else:
        raise ConvergenceError(f"thresholds did not converge in {_MAX_ILLINOIS} Illinois steps "
                               "(bracket widths in history)", history)
    out = np.full(k.shape, np.nan)
    out[has] = 0.5 * (a + b)
    return out


def wrinkling_curve(substrate: Substrate, k, eps_max: float | None = None) -> np.ndarray:
    """``eps_w(k)``: the lowest film strain ``< eps_max`` (default ``eps_B``) with a mode ``k``
    (:func:`lowest_threshold` of :func:`mode_determinant`); ``NaN`` where there is none.
    ``g_w = 1 / (1 - eps_w)``."""
    s = check_instance(substrate, "substrate", Substrate)
    return lowest_threshold(lambda kk, e: mode_determinant(kk, e, s), k, eps_max)


def wrinkling_strain(substrate: Substrate, L: float, n_max: int | None = None) -> float:
    """Wrinkling strain of the reference period ``L``: ``min_n eps_w(2 pi n / L)`` over
    ``n <= n_max`` (default: every harmonic up to ``K_MAX``), ``NaN`` if none is below
    ``eps_B``."""
    L = check_period(L)
    n_max = (int(math.ceil(L * K_MAX / (2 * np.pi))) if n_max is None
             else check_int(n_max, "n_max", lo=1, hi=100_000, reason="harmonics searched"))
    e = wrinkling_curve(substrate, 2 * np.pi * np.arange(1, n_max + 1) / L)
    return float(np.nanmin(e)) if np.any(np.isfinite(e)) else float("nan")


def unstable_band(substrate: Substrate, eps: float, k_min: float = K_MIN) -> list:
    """Wavenumber intervals ``(k1, k2)`` in ``[k_min, K_MAX]`` where the flat grown film has
    a threshold at or below ``eps`` (``eps_w(k) <= eps``): ``eps_w`` on a log grid of 400
    wavenumbers, each edge a root of ``eps_w(k) = eps`` by Brent's method to ``1e-13`` in
    ``log k``. A band narrower than the grid spacing (near ``R*``) is found by refining the
    grid's minimum. An interval reaching ``k_min`` is cut there."""
    from scipy.optimize import brentq  # lazy import

    s = check_instance(substrate, "substrate", Substrate)
    eps = check_strain(eps)
    k_min = check_real(k_min, "k_min", lo=0.0, lo_open=True)

    def g(logk):  # > 0 where unstable
        v = wrinkling_curve(s, [math.exp(logk)])[0]
        return eps - (v if np.isfinite(v) else _eps_b())

    ks = np.geomspace(k_min, K_MAX, 400)
    e = wrinkling_curve(s, ks)
    gs = eps - np.where(np.isfinite(e), e, _eps_b())
    if not np.any(gs > 0):
        w = critical_wrinkling(s)
        if w.at_biot or w.eps > eps or not (k_min < w.k < K_MAX):
            return []
        x = math.log(w.k)
        lo, hi = math.log(k_min), math.log(K_MAX)
        return [(math.exp(brentq(g, lo, x, xtol=1e-13, maxiter=100)),
                 math.exp(brentq(g, x, hi, xtol=1e-13, maxiter=100)))]

    def edge(a, b):
        return math.exp(brentq(g, math.log(a), math.log(b), xtol=1e-13, maxiter=100))

    unstable = gs > 0
    bands, start = [], (k_min if unstable[0] else None)
    for i in range(1, ks.size):
        if unstable[i] and not unstable[i - 1]:
            start = edge(ks[i - 1], ks[i])
        elif unstable[i - 1] and not unstable[i]:
            bands.append((start, edge(ks[i - 1], ks[i])))
            start = None
    if start is not None:
        bands.append((start, K_MAX))
    return bands


def stable_periods(substrate: Substrate, eps: float, L_min: float, L_max: float) -> list:
    """Period windows ``(La, Lb)`` within ``[L_min, L_max]`` where the flat grown film is
    stable at ``eps`` (no harmonic in :func:`unstable_band`), as
    :func:`outer.substrate.stable_periods` for the bilayer compressed together."""
    L_min, L_max = check_period(L_min, name="L_min"), check_period(L_max, name="L_max")
    if not L_min < L_max:
        raise ParameterError(f"empty period range L_min = {L_min:g} >= L_max = {L_max:g}",
                             parameter="L_min")
    return windows_from_band(unstable_band(substrate, eps, k_min=2 * np.pi / L_max), L_min, L_max)


@dataclass(frozen=True)
class GrowthWrinkling:
    """The lowest linear instability of the flat grown film over all periods.

    ``eps`` the film strain, ``k`` the critical reference wavenumber and ``L = 2 pi / k`` the
    critical reference period (grown frame). ``at_biot``: no mode below Biot's threshold (the
    first instability is then Biot's on the film surface, ``k = inf``, ``L = 0``).
    ``history``: the minimisation's best values.
    """

    substrate: Substrate
    eps: float
    k: float
    L: float
    at_biot: bool
    history: tuple = ()

    @property
    def g(self) -> float:
        """Growth ratio ``1 / (1 - eps)``."""
        return 1.0 / (1.0 - self.eps)

    @property
    def L_current(self) -> float:
        """Current period ``lam L = L / g``."""
        return self.L * (1.0 - self.eps)


def critical_wrinkling(substrate: Substrate) -> GrowthWrinkling:
    """Minimum of ``eps_w(k)`` over ``K_MIN <= k <= K_MAX``.

    A log grid of 22 wavenumbers brackets it; Brent's bounded minimisation in ``log k``
    (``xatol = 1e-9``) refines it. Raises :class:`ConvergenceError` if the minimum lies on the
    edge of the range.
    """
    s = check_instance(substrate, "substrate", Substrate)
    ks = np.geomspace(K_MIN, K_MAX, N_K)
    e = wrinkling_curve(s, ks)
    if not np.any(np.isfinite(e)):
        return GrowthWrinkling(s, _eps_b(), math.inf, 0.0, True)
    i = int(np.nanargmin(e))
    if i in (0, N_K - 1):
        raise ConvergenceError(f"the growth wrinkling minimum of the {s.describe()} lies at the "
                               f"edge k = {ks[i]:.3g} of {K_MIN:g} <= k <= {K_MAX:g}", history=e)

    def f(x):
        v = wrinkling_curve(s, [math.exp(x)])[0]
        return v if np.isfinite(v) else _eps_b()

    x, fx, _ = minimize_bounded(f, math.log(ks[i - 1]), math.log(ks[i + 1]), xatol=1e-9, maxiter=200)
    k = math.exp(x)
    return GrowthWrinkling(s, float(fx), k, 2 * np.pi / k, False, (float(e[i]), float(fx)))


def critical_modulus_ratio(eps: float, depth: float | None = None,
                           bracket: tuple[float, float] = (1e-3, 10.0)) -> float:
    """``R*``: the modulus ratio at which the minimal growth wrinkling strain equals ``eps``.

    Below ``R*`` the grown film wrinkles before its strain reaches ``eps``. Brent's method in
    ``log R`` on ``bracket`` (to ``1e-12``), on ``critical_wrinkling(R).eps - eps`` (``eps_B``
    where no mode is below it).
    """
    from scipy.optimize import brentq  # lazy import

    eps = check_strain(eps)
    if depth is not None:
        depth = check_substrate_depth(depth)
    lo, hi = check_sequence(bracket, "bracket", check_modulus_ratio, length=2,
                            what="modulus ratios")
    if not lo < hi:
        raise ParameterError(f"bracket = {bracket!r} must be increasing", parameter="bracket")

    def excess(x):
        return critical_wrinkling(Substrate(math.exp(x), depth)).eps - eps

    a, b = math.log(lo), math.log(hi)
    if not excess(a) < 0 < excess(b):
        raise ParameterError(f"no modulus ratio in [{lo:g}, {hi:g}] has minimal growth "
                             f"wrinkling strain eps = {eps:g}", parameter="bracket")
    return math.exp(brentq(excess, a, b, xtol=1e-12, rtol=1e-12, maxiter=100))

"""A film bonded to a compliant substrate: geometry and the wrinkling thresholds of the bilayer.

Scaling: lengths by the reference film thickness, stresses by the film's shear modulus. The
film occupies ``-1 < X2 < 0`` (top face traction-free); the substrate below it has shear
modulus ``R = mu_substrate / mu_film`` and is either a half-space (``depth=None``) or a layer
of reference depth ``D`` bonded to a rigid base. ``L`` is the reference period.

Notes
-----
**Base state.** Both materials are incompressible neo-Hookean and compressed together by the
same nominal stretch ``lam = 1 - eps``. Each carries its own base pressure ``mu_i lam**-2``, so
``S22 = 0`` in both and the interface is in equilibrium; the incremental problem of each layer
is that of :mod:`outer.modes` with its own modulus (``dS = mu_i (...)``), and displacement and
traction are continuous across the bonded interface. The half-space substrate keeps only its
two decaying functions (``Slab(bottom='halfspace')``): it is exact, not a thick layer.

**Wrinkling.** The flat bilayer has a nontrivial mode of wavenumber ``k`` at the strain where
the boundary-value determinant vanishes (:func:`outer.thresholds.mode_determinant`);
``eps_w(k)`` is the smallest such strain (:func:`wrinkling_curve`), and the wrinkling strain of
a period ``L`` is its minimum over the harmonics ``k_n = 2 pi n / L``. Limits:

- ``k -> inf``: the mode lives in the film's skin, ``eps_w -> eps_B`` (Biot's threshold on the
  film surface); for a half-space substrate also ``k -> 0`` gives ``eps_B`` (Biot's strain is
  independent of the modulus), so for ``R = 1`` the bilayer *is* a half-space and
  ``eps_w = eps_B`` at every ``k``. A substrate at least as stiff as the film
  (``R >= 1``) has no mode below ``eps_B``: its first instability is Biot's, at vanishing
  wavelength (:attr:`WrinklingThreshold.at_biot`).
- ``R -> 0``: the free film (flexural buckling); ``R -> inf`` with finite ``D``: the film
  bonded to a rigid base (the ``bonded`` slab), which has no mode below ``eps_B``.
- Stiff film, ``R -> 0`` (small strain): a plate of bending stiffness ``Eb/12`` (plane-strain
  modulus ``Eb = 4 mu`` for an incompressible solid) on an incompressible half-space, whose
  normal stiffness at wavenumber ``k`` is ``Eb_s k / 2`` (for ``nu = 1/2`` the bonded and the
  shear-free interface give the same stiffness), buckles under the membrane force
  ``N = Eb k**2 / 12 + Eb_s / (2 k)``. Its minimum over ``k`` is at ``k**3 = 3 Eb_s / Eb =
  3 R``, i.e. ``eps_w = N / Eb = (3 R)**(2/3) / 4`` and ``L_w = 2 pi (3 R)**(-1/3)``
  (:func:`classical_wrinkling`; tested as the ``R -> 0`` limit of the exact thresholds).

Each function states its cost; :func:`critical_wrinkling` takes about 0.1 s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .biot import eps_biot
from .errors import ConvergenceError, ParameterError
from .modes import Layer, Slab, bc_matrix
from .prestress import check_period
from .thresholds import degeneracy_order
from .validate import check_modulus_ratio, check_real, check_substrate_depth

__all__ = ["Substrate", "WrinklingThreshold", "wrinkling_curve", "wrinkling_strain",
           "critical_wrinkling", "unstable_band", "stable_periods", "critical_modulus_ratio",
           "classical_wrinkling"]

#: Reference depth to which fields may be evaluated in a half-space substrate (the solution
#: itself is that of the semi-infinite substrate).
HALFSPACE_FIELD_DEPTH = 20.0
#: Wavenumbers scanned for the minimum and the unstable band: ``K_MIN .. K_MAX``. Above
#: ``K_MAX`` the film's skin is a half-space to ``exp(-2 K_MAX)``, so ``eps_w = eps_B``.
K_MIN, K_MAX, N_K = 1e-3, 60.0, 43
#: Strain grid on which the first sign change of the determinant is bracketed (spacing 0.005
#: above 0.02; ``tests/outer/test_substrate.py`` checks the first roots against the 4x finer grid of
#: :func:`outer.thresholds.mode_thresholds`).
_EPS_GRID = np.concatenate([np.geomspace(1e-6, 0.02, 30), np.linspace(0.02, 1.0, 197)[1:]])
_MAX_ILLINOIS, _ROOT_TOL = 100, 1e-14  # root polishing: bound and bracket width
#: Coarser wavenumber grid that brackets the minimum of ``eps_w(k)`` (ratio ~1.7 per step;
#: the minimum is broad), refined by batched rounds of ``_REFINE_POINTS`` samples.
N_K_MINIMUM = 22
_REFINE_ROUNDS, _REFINE_POINTS = 7, 9  # bracket of the minimum: 2.9x in k -> ~1e-4
_RESOLUTION = 1e-11  # as outer.thresholds: roots this close to eps_B are not resolved


@lru_cache(maxsize=1)
def _eps_b() -> float:
    return eps_biot()


@dataclass(frozen=True)
class Substrate:
    """A film (thickness 1, modulus 1) on a substrate of modulus ratio ``modulus``.

    Parameters
    ----------
    modulus
        ``R = mu_substrate / mu_film``, ``1e-6 <= R <= 1e4`` (:data:`outer.validate.R_MIN`, ``R_MAX``)
        (:func:`outer.validate.check_modulus_ratio`).
    depth
        Reference depth ``D`` of a substrate layer on a rigid base, ``1e-3 <= D <= 1e3``
        (:func:`outer.validate.check_substrate_depth`); ``None`` (default): a half-space
        substrate.
    """

    modulus: float
    depth: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "modulus", check_modulus_ratio(self.modulus))
        if self.depth is not None:
            object.__setattr__(self, "depth", check_substrate_depth(self.depth))

    @property
    def slab(self) -> Slab:
        """The bilayer as a :class:`outer.modes.Slab` (film on top, traction-free top face)."""
        if self.depth is None:
            return Slab(bottom="halfspace",
                        layers=(Layer(1.0, 1.0), Layer(HALFSPACE_FIELD_DEPTH, self.modulus)))
        return Slab(bottom="bonded", layers=(Layer(1.0, 1.0), Layer(self.depth, self.modulus)))

    def describe(self) -> str:
        """A short phrase: ``'film on a half-space of modulus ratio R = 0.5'``."""
        base = "a half-space" if self.depth is None else f"a layer of depth D = {self.depth:g}"
        return f"film on {base} of modulus ratio R = {self.modulus:g}"


def _determinants(k: np.ndarray, eps: np.ndarray, slab: Slab) -> np.ndarray:
    """Scaled mode determinants at the pairs ``(k, eps)`` (equal shapes), one batched call."""
    k, eps = np.broadcast_arrays(np.asarray(k, float), np.asarray(eps, float))
    lam = 1.0 - eps.ravel()
    M = bc_matrix(np.ascontiguousarray(k.ravel()), lam, slab)
    return (np.linalg.det(M) / (lam**-2 - 1.0) ** degeneracy_order(slab)).reshape(k.shape)


def wrinkling_curve(substrate: Substrate, k, eps_max: float | None = None) -> np.ndarray:
    """``eps_w(k)``: the smallest strain ``< eps_max`` (default ``eps_B``) with a mode ``k``.

    ``NaN`` where mode ``k`` has no threshold below ``eps_max``. Vectorised: the first sign
    change of the determinant is bracketed on ``_EPS_GRID`` and polished by the Illinois
    method, all wavenumbers at once (one batched determinant per step).
    """
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if not np.all(np.isfinite(k) & (k > 0)):
        raise ParameterError("wavenumbers k must be finite numbers > 0")
    top = _eps_b() if eps_max is None else float(eps_max)
    if not (0.0 < top < 1.0):
        raise ParameterError(f"eps_max = {eps_max!r} must satisfy 0 < eps_max < 1")
    top = min(top, _eps_b() - _RESOLUTION)
    grid = np.append(_EPS_GRID[_EPS_GRID < top], top)
    slab = substrate.slab
    d = _determinants(k[:, None], grid[None, :], slab)
    change = np.sign(d[:, 1:]) != np.sign(d[:, :-1])
    has = np.any(change, axis=1)
    j = np.argmax(change, axis=1)
    rows = np.arange(k.size)
    root = _illinois(k[has], grid[j][has], grid[j + 1][has], d[rows, j][has],
                     d[rows, j + 1][has], slab)
    out = np.full(k.shape, np.nan)
    out[has] = root
    return out


def _illinois(k, a, b, fa, fb, slab):
    """Roots in the brackets ``[a, b]`` (``fa fb <= 0``) by the Illinois method, all at once.

    Stops when every bracket is narrower than ``1e-14`` (typically ~10 iterations); raises
    :class:`ConvergenceError` after ``_MAX_ILLINOIS``.
    """
    history = []
    for _ in range(_MAX_ILLINOIS):
        width = np.abs(b - a)
        history.append(float(width.max(initial=0.0)))
        if history[-1] < _ROOT_TOL:
            return 0.5 * (a + b)
        c = np.where(fb != fa, b - fb * (b - a) / np.where(fb != fa, fb - fa, 1.0), 0.5 * (a + b))
        c = np.where((c - a) * (c - b) < 0, c, 0.5 * (a + b))  # stay inside the bracket
        fc = _determinants(k, c, slab)
        flip = np.sign(fc) != np.sign(fb)
        a, fa = np.where(flip, b, a), np.where(flip, fb, 0.5 * fa)
        b, fb = c, fc
        done = fc == 0
        a = np.where(done, c, a)
    raise ConvergenceError(f"wrinkling roots did not converge in {_MAX_ILLINOIS} Illinois "
                           "steps (bracket widths in history)", history)


@dataclass(frozen=True)
class WrinklingThreshold:
    """The lowest linear instability of the flat bilayer over all periods.

    ``eps`` the strain, ``k`` the critical wavenumber and ``L = 2 pi / k`` the critical
    reference period. ``at_biot``: no mode below Biot's threshold; the first instability is
    then Biot's on the film surface at vanishing wavelength (``eps = eps_B``, ``k = inf``,
    ``L = 0``).
    """

    substrate: Substrate
    eps: float
    k: float
    L: float
    at_biot: bool


def wrinkling_strain(substrate: Substrate, L: float, n_max: int | None = None) -> float:
    """Wrinkling strain of period ``L``: ``min_n eps_w(2 pi n / L)``, ``NaN`` if none < ``eps_B``.

    ``n_max`` defaults to ``ceil(L K_MAX / (2 pi))``: every harmonic up to ``K_MAX``.
    """
    L = check_period(L)
    n_max = int(math.ceil(L * K_MAX / (2 * np.pi))) if n_max is None else int(n_max)
    e = wrinkling_curve(substrate, 2 * np.pi * np.arange(1, n_max + 1) / L)
    return float(np.nanmin(e)) if np.any(np.isfinite(e)) else float("nan")


def critical_wrinkling(substrate: Substrate) -> WrinklingThreshold:
    """Minimum of ``eps_w(k)`` over ``k``: a log grid ``K_MIN..K_MAX``, batched refinement.

    Raises :class:`ConvergenceError` if the minimum sits on the edge of the scanned range
    (a substrate so soft that the critical period exceeds ``2 pi / K_MIN``).
    """
    ks = np.geomspace(K_MIN, K_MAX, N_K_MINIMUM)
    e = wrinkling_curve(substrate, ks)
    if not np.any(np.isfinite(e)):
        return WrinklingThreshold(substrate, _eps_b(), float("inf"), 0.0, True)
    i = int(np.nanargmin(e))
    if i in (0, N_K_MINIMUM - 1):
        raise ConvergenceError(
            f"the wrinkling minimum of the {substrate.describe()} lies at the edge k = "
            f"{ks[i]:.3g} of the scanned range {K_MIN:g} <= k <= {K_MAX:g}", history=e)

    slab = substrate.slab

    def local(k, e_lo, e_hi):  # eps_w near the minimum: one bracket instead of a scan
        n = k.size
        d = _determinants(np.concatenate([k, k, k]),
                          np.repeat([1e-6, e_lo, e_hi], n), slab).reshape(3, n)
        ok = (np.sign(d[1]) == np.sign(d[0])) & (np.sign(d[2]) != np.sign(d[0]))
        out = np.empty(n)
        out[ok] = _illinois(k[ok], np.full(ok.sum(), e_lo), np.full(ok.sum(), e_hi),
                            d[1, ok], d[2, ok], slab)
        if not np.all(ok):  # no single root in the bracket: full scan
            v = wrinkling_curve(substrate, k[~ok])
            out[~ok] = np.where(np.isfinite(v), v, _eps_b())
        return out

    # batched refinement: each round samples the bracket around the current minimum at
    # _REFINE_POINTS points (bracket shrinks ~4x per round); a parabola in log k through the
    # three best points gives the final minimum
    x = np.log(ks[i - 1:i + 2])
    fx = np.array([e[i - 1], e[i], e[i + 1]])
    fx = np.where(np.isfinite(fx), fx, _eps_b())  # a neighbour with no mode below eps_B (as local)
    history = [float(e[i])]
    for _ in range(_REFINE_ROUNDS):
        # unimodal on the bracket: eps_w there lies in [min fx - spread, max fx]
        spread = float(fx.max() - fx.min())
        e_lo = max(1e-6, float(fx.min()) - spread - 1e-9)
        e_hi = min(float(fx.max()) + 1e-9, _eps_b() - _RESOLUTION)
        xs = np.linspace(x[0], x[2], _REFINE_POINTS)
        fs = local(np.exp(xs), e_lo, e_hi)
        j = int(np.clip(np.argmin(fs), 1, _REFINE_POINTS - 2))
        x, fx = xs[j - 1:j + 2], fs[j - 1:j + 2]
        history.append(float(fx[1]))
    a, b, c0 = np.polyfit(x - x[1], fx, 2)
    # samples that differ by the roots' round-off only (<= 1e-9, the stated precision of the
    # minimum; at R = 1e-5 eps_w ~ 2e-4 varies by ~1e-13 over the last bracket and the roots
    # scatter by ~8e-12, numpy 2.4 / scipy 1.17) carry no curvature: the best sample is the
    # minimum, its period known to the bracket's width (~3e-5 in log k)
    flat = float(fx.max() - fx.min()) <= 1e-9
    if not (a > 0 or flat):
        raise ConvergenceError(f"wrinkling minimum of the {substrate.describe()}: no "
                               "curvature at the refined minimum", history=history)
    xv = x[1] - b / (2 * a) if a > 0 else float(x[1])
    ev = float(local(np.array([math.exp(xv)]), e_lo, e_hi)[0])
    if ev > fx[1]:  # the parabola did not improve on the best sample (round-off level)
        xv, ev = float(x[1]), float(fx[1])
    k = math.exp(xv)
    return WrinklingThreshold(substrate, ev, k, 2 * np.pi / k, False)


def unstable_band(substrate: Substrate, eps: float, k_min: float = K_MIN) -> list:
    """Wavenumber intervals ``(k1, k2)`` in ``[k_min, K_MAX]`` where mode ``k`` is unstable.

    Mode ``k`` is unstable at ``eps`` when its scaled determinant has changed sign since
    ``eps = 1e-6`` (an odd number of thresholds below ``eps``, the criterion of
    :func:`outer.thresholds.check_flat_stable`): ``g(k) = -sign(det(k, 1e-6)) det(k, eps) >
    0``. ``g`` is scanned on a log grid of ``N_K`` wavenumbers; with no unstable grid point
    its maximum is refined (a band narrower than the grid, near ``R*``). Edges are zeros of
    ``g``, solved by Brent's method to ``1e-13`` in ``log k``. An interval that reaches
    ``k_min`` is cut there (it may extend below).
    """
    from scipy.optimize import brentq, minimize_scalar  # lazy import

    k_min = check_real(k_min, "k_min", lo=0.0, lo_open=True)
    eps = float(eps)
    if not (0.0 < eps < _eps_b()):
        raise ParameterError(f"eps = {eps!r} must satisfy 0 < eps < eps_B = {_eps_b():.6f}")
    slab = substrate.slab

    def g(logk):
        k = np.full(2, math.exp(logk))
        d = _determinants(k, np.array([1e-6, eps]), slab)
        return float(-np.sign(d[0]) * d[1])

    ks = np.geomspace(k_min, K_MAX, N_K)
    d = _determinants(np.repeat(ks, 2), np.tile([1e-6, eps], N_K), slab).reshape(N_K, 2)
    gs = -np.sign(d[:, 0]) * d[:, 1]
    if not np.any(gs > 0):
        i = int(np.argmax(gs))
        lo, hi = math.log(ks[max(i - 1, 0)]), math.log(ks[min(i + 1, N_K - 1)])
        res = minimize_scalar(lambda x: -g(x), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10, "maxiter": 200})
        if -res.fun <= 0:
            return []
        x = float(res.x)
        return [(math.exp(brentq(g, lo, x, xtol=1e-13, rtol=1e-13, maxiter=100)),
                 math.exp(brentq(g, x, hi, xtol=1e-13, rtol=1e-13, maxiter=100)))]

    def edge(a, b):
        return math.exp(brentq(g, math.log(a), math.log(b), xtol=1e-13, rtol=1e-13,
                               maxiter=100))

    unstable = gs > 0
    bands, start = [], (k_min if unstable[0] else None)
    for i in range(1, N_K):
        if unstable[i] and not unstable[i - 1]:
            start = edge(ks[i - 1], ks[i])
        elif unstable[i - 1] and not unstable[i]:
            bands.append((start, edge(ks[i - 1], ks[i])))
            start = None
    if start is not None:  # unstable up to K_MAX, where the film's skin is a half-space
        raise ParameterError(
            f"eps = {eps!r} is at or beyond Biot's threshold of the film surface "
            f"eps_B = {_eps_b():.6f}: every short wavelength is unstable")
    return bands


def stable_periods(substrate: Substrate, eps: float, L_min: float, L_max: float) -> list:
    """Period windows ``(La, Lb)`` within ``[L_min, L_max]`` where the flat bilayer is stable.

    A period is unstable when a harmonic ``2 pi n / L`` lies in an :func:`unstable_band`,
    i.e. ``L`` in ``(2 pi n / k2, 2 pi n / k1)`` for some ``n >= 1``.
    """
    L_min, L_max = check_period(L_min, name="L_min"), check_period(L_max, name="L_max")
    if not L_min < L_max:
        raise ParameterError(f"empty period range L_min = {L_min:g} >= L_max = {L_max:g}")
    return windows_from_band(unstable_band(substrate, eps, k_min=2 * np.pi / L_max), L_min, L_max)


def windows_from_band(band, L_min: float, L_max: float) -> list:
    """The period windows in ``[L_min, L_max]`` none of whose harmonics ``2 pi n / L`` lies
    in an interval ``(k1, k2)`` of ``band`` (the unstable wavenumbers)."""
    bad = []
    for k1, k2 in band:
        for n in range(1, int(math.ceil(L_max * k2 / (2 * np.pi))) + 1):
            bad.append((2 * np.pi * n / k2, 2 * np.pi * n / k1))
    windows, lo = [], L_min
    for a, b in sorted(bad):
        if a > lo:
            windows.append((lo, min(a, L_max)))
        lo = max(lo, b)
        if lo >= L_max:
            break
    if lo < L_max:
        windows.append((lo, L_max))
    return [(a, b) for a, b in windows if b > a]


def critical_modulus_ratio(eps: float, depth: float | None = None,
                           bracket: tuple[float, float] | None = None) -> float:
    """``R*``: the modulus ratio at which the minimal wrinkling strain equals ``eps``.

    Below ``R*`` the flat bilayer wrinkles before ``eps``. Brent's method in ``log R`` on
    ``bracket`` (default ``[1e-3, 0.999]``: ``eps_w`` rises to ``eps_B`` as ``R -> 1``) on
    the margin ``max_k (-s0 det(k, eps))`` (:func:`_instability_margin`), to ``1e-11`` in
    ``log R``; the result is checked against :func:`critical_wrinkling` (to ``1e-7``).
    """
    from scipy.optimize import brentq  # lazy import

    if not (0.0 < eps < _eps_b()):
        raise ParameterError(f"eps = {eps!r} must satisfy 0 < eps < eps_B = {_eps_b():.6f}")
    R_lo, R_hi = (1e-3, 0.999) if bracket is None else bracket
    lo, hi = math.log(check_real(R_lo, "bracket", lo=0.0, lo_open=True)), math.log(check_real(R_hi, "bracket", lo=0.0, lo_open=True))
    g_lo, g_hi = _instability_margin(R_lo, depth, eps), _instability_margin(R_hi, depth, eps)
    if not (g_lo > 0 > g_hi):
        raise ParameterError(f"no modulus ratio in [{R_lo:g}, {R_hi:g}] has minimal wrinkling "
                             f"strain eps = {eps:g}")
    R_star = math.exp(brentq(lambda x: _instability_margin(math.exp(x), depth, eps), lo, hi,
                             xtol=1e-11, rtol=1e-12, maxiter=100))
    check = critical_wrinkling(Substrate(R_star, depth)).eps
    if abs(check - eps) > 1e-7:
        raise ConvergenceError(f"R* = {R_star:.10g}: the minimal wrinkling strain there is "
                               f"{check:.10f}, not eps = {eps:.10f}", history=[R_star, check])
    return R_star


def _instability_margin(R: float, depth: float | None, eps: float) -> float:
    """``max_k (-s0 det(k, eps))``: positive iff some mode ``k`` is unstable at ``eps``.

    ``s0`` is the sign of the scaled determinant of the stable modes (that of ``k = K_MAX``,
    whose threshold is Biot's). Its zero in ``R`` is where the unstable band at ``eps``
    closes, i.e. ``R*``: one determinant per evaluation instead of a threshold per mode.
    """
    from scipy.optimize import minimize_scalar  # lazy import

    slab = Substrate(R, depth).slab
    ks = np.geomspace(K_MIN, K_MAX, N_K)
    d = _determinants(ks, np.full(ks.shape, eps), slab)
    s0 = np.sign(d[-1])
    i = int(np.argmax(-s0 * d))
    if i in (0, N_K - 1):
        return float(-s0 * d[i])

    def f(logk):
        return float(s0 * _determinants(np.array([math.exp(logk)]), np.array([eps]), slab)[0])

    res = minimize_scalar(f, bounds=(math.log(ks[i - 1]), math.log(ks[i + 1])),
                          method="bounded", options={"xatol": 1e-9, "maxiter": 200})
    return float(-res.fun)


def classical_wrinkling(R: float) -> tuple[float, float]:
    """Small-strain stiff-film limit ``(eps_w, L_w) = ((3R)**(2/3) / 4, 2 pi (3R)**(-1/3))``.

    The plate-on-foundation formulas of the module notes (plane strain, incompressible,
    half-space substrate); the exact thresholds tend to them as ``R -> 0``.
    """
    R = check_modulus_ratio(R)
    return (3 * R) ** (2 / 3) / 4, 2 * np.pi * (3 * R) ** (-1 / 3)

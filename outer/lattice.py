"""Closed-form lattice sums of half-space surface sources.

Scaling: lengths in slab thicknesses; ``L`` is the reference period.

Notes
-----
A mode ``k`` of a half-space source contributes ``k**p exp(-mu k d) sin|cos(k x)`` to a field
component, where ``d >= 0`` is the depth below the loaded face, ``x = X1 - s`` the horizontal
offset, ``mu`` one of the two decay rates ``1``, ``lam**-2`` and ``p`` an integer power. The
periodic source (period ``L``, zero mean, i.e. mean strain held fixed) sums the modes
``k_n = 2 pi n / L``, ``n >= 1``, with weight ``2/L``; the isolated source integrates them with
weight ``1/pi``. With ``w = exp(2 pi i (x + i mu d) / L)`` and ``Li_{-p}(w) = sum n**p w**n``::

    periodic:  (2/L) (2 pi / L)**p  {Im, Re} Li_{-p}(w)
    isolated:  (1/pi) p!            {Im, Re} (i / (x + i mu d))**(p + 1)

(``Im`` for sine, ``Re`` for cosine components). Near ``w = 1``, ``Li_{-p}(e^t) = p! (-t)**-(p+1)
+ sum_j zeta(-p - j) t**j / j!``: the first term is exactly the isolated source, so the regular
part of the periodic sum at the source point is ``(2/L) (2 pi/L)**p zeta(-p)`` for cosine
components and zero for sine components. These closed forms are checked against real-space
image sums in the tests.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache

import numpy as np

__all__ = ["polylog_neg", "lattice_sum", "lattice_sum_regular", "regular_lattice_sum",
           "ZETA_NEG"]

#: ``zeta(-p)`` for ``p = 0, 1, 2, 3, 4``.
ZETA_NEG = (-0.5, -1.0 / 12.0, 0.0, 1.0 / 120.0, 0.0)


def polylog_neg(p: int, w: np.ndarray) -> np.ndarray:
    """``Li_{-p}(w) = sum_{n>=1} n**p w**n`` for ``|w| < 1``, ``p = 0..4``, in closed form."""
    w = np.asarray(w, dtype=complex)
    one = 1.0 - w
    if p == 0:
        return w / one
    if p == 1:
        return w / one**2
    if p == 2:
        return w * (1.0 + w) / one**3
    if p == 3:
        return w * (1.0 + 4.0 * w + w**2) / one**4
    if p == 4:
        return w * (1.0 + w) * (1.0 + 10.0 * w + w**2) / one**5
    raise ValueError(f"polylog_neg implemented for p = 0..4, got {p}")


def lattice_sum(p: int, trig: str, x, depth, L: float | None) -> np.ndarray:
    """Sum (``L`` finite) or integral (``L is None``) of ``k**p exp(-k depth) trig(k x)``.

    ``depth`` is ``mu d`` (already multiplied by the decay rate); ``trig`` is ``'sin'`` or
    ``'cos'``. Singular at ``x = depth = 0`` (and its images).
    """
    x = np.asarray(x, dtype=float)
    depth = np.asarray(depth, dtype=float)
    zeta = x + 1j * depth
    if L is None:
        value = math.factorial(p) / np.pi * (1j / zeta) ** (p + 1)
    else:
        w = np.exp(2j * np.pi * zeta / L)
        value = (2.0 / L) * (2.0 * np.pi / L) ** p * polylog_neg(p, w)
    return value.imag if trig == "sin" else value.real


def _bernoulli(n_max: int) -> list[Fraction]:
    """Exact Bernoulli numbers ``B_0..B_n_max`` (``B_1 = -1/2``), Akiyama-Tanigawa."""
    out, a = [], []
    for m in range(n_max + 1):
        a.append(Fraction(1, m + 1))
        for j in range(m, 0, -1):
            a[j - 1] = j * (a[j - 1] - a[j])
        out.append(a[0])
    if n_max >= 1:
        out[1] = -out[1]
    return out


@lru_cache(maxsize=8)
def _series_coefficients(p: int) -> np.ndarray:
    """``zeta(-p-j) / j!`` for ``j < _SERIES_TERMS``."""
    j = np.arange(_SERIES_TERMS)
    return _zeta_neg(p + j) / np.array([math.factorial(int(i)) for i in j], dtype=float)


def _zeta_neg(n: np.ndarray) -> np.ndarray:
    """``zeta(-n)`` for integers ``n >= 0``: ``-1/2`` at 0, ``-B_{n+1}/(n+1)`` otherwise."""
    n = np.asarray(n, dtype=int)
    B = _bernoulli(int(n.max()) + 1)
    return np.array([-0.5 if i == 0 else float(-B[i + 1] / (i + 1)) for i in n.ravel()])


#: Terms of the Taylor series of the regular part near the source (ratio ``<= 1/4`` per term).
_SERIES_TERMS = 48


def lattice_sum_regular(p: int, trig: str, x, depth, L: float | None) -> np.ndarray:
    """``lattice_sum(p, trig, x, depth, L)`` minus the isolated (central) source, stably.

    The plain difference loses ``~ log10(|zeta|**-(p+1))`` digits near the source point; for
    ``|x + i depth| < L/4`` the Taylor series ``(2/L) (2 pi/L)**p sum_j zeta(-p-j) t**j / j!``,
    ``t = 2 pi i (x + i depth) / L``, is summed instead (see the module notes). The isolated
    limit (``L is None``) is identically zero.
    """
    x = np.asarray(x, dtype=float)
    depth = np.asarray(depth, dtype=float)
    if L is None:
        return np.zeros(np.broadcast(x, depth).shape)
    zeta = x + 1j * depth
    near = np.abs(zeta) < 0.25 * L
    with np.errstate(divide="ignore", invalid="ignore"):  # at the source: replaced by the series
        out = np.asarray(lattice_sum(p, trig, x, depth, L) - lattice_sum(p, trig, x, depth, None),
                         dtype=float)
    if np.any(near):
        t = 2j * np.pi * np.broadcast_to(zeta, out.shape)[near] / L
        series = np.polynomial.polynomial.polyval(t, _series_coefficients(p))
        value = (2.0 / L) * (2.0 * np.pi / L) ** p * series
        out = np.array(out, copy=True)
        out[near] = value.imag if trig == "sin" else value.real
    return out


def regular_lattice_sum(p: int, trig: str, L: float | None) -> float:
    """The periodic sum minus the isolated source, at the source point (see module notes)."""
    if L is None or trig == "sin":
        return 0.0
    return (2.0 / L) * (2.0 * np.pi / L) ** p * ZETA_NEG[p]

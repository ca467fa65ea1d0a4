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

import numpy as np

__all__ = ["polylog_neg", "lattice_sum", "regular_lattice_sum", "ZETA_NEG"]

#: ``zeta(-p)`` for ``p = 0, 1, 2, 3``.
ZETA_NEG = (-0.5, -1.0 / 12.0, 0.0, 1.0 / 120.0)


def polylog_neg(p: int, w: np.ndarray) -> np.ndarray:
    """``Li_{-p}(w) = sum_{n>=1} n**p w**n`` for ``|w| < 1``, ``p = 0..3``, in closed form."""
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
    raise ValueError(f"polylog_neg implemented for p = 0..3, got {p}")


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


def regular_lattice_sum(p: int, trig: str, L: float | None) -> float:
    """The periodic sum minus the isolated source, at the source point (see module notes)."""
    if L is None or trig == "sin":
        return 0.0
    return (2.0 / L) * (2.0 * np.pi / L) ** p * ZETA_NEG[p]

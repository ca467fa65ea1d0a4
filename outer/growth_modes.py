"""The grown film on an unstressed substrate by mode matching: the substrate's stretch taken to 1.

Scaling: as :mod:`outer.growth` (lengths by the grown film thickness, stresses by the film's
modulus, ``k`` the grown film's reference wavenumber).

Notes
-----
The second route to the response of :mod:`outer.growth`, from the mode-matching machinery of
:mod:`outer.modes`: the film (stretch ``lam = 1/g``) and the substrate at a stretch ``lam_s``
are a stack of :mod:`outer.stack` (substrate wavenumber ``k lam_s / lam``, traction rows times
``lam / lam_s``). At ``lam_s = 1`` the substrate's two exponents coincide and its basis
degenerates (``exp(kappa Y2)`` and ``Y2 exp(kappa Y2)`` are the limit of a difference quotient),
but every physical quantity ``f`` -- a compliance, a threshold, a regular strain -- is analytic
in ``lam_s``: the response of a film on a slightly pre-compressed or pre-stretched substrate.
So ``f(1)`` is extrapolated from ``lam_s = 1 +- h_j``, ``h_j = h / 2**j``, ``j < 4``: the
symmetric means ``C(h_j) = (f(1 + h_j) + f(1 - h_j)) / 2 = f(1) + O(h_j**2)`` (even in
``h_j``), and Richardson's table in ``h_j**2`` removes the terms to ``O(h**8)``. The smallest
step must stay large: the nearly degenerate basis loses ``~1/h_j`` to round-off. With ``h =
0.05`` (``lam_s`` from 0.95 to 1.05) the truncation and the round-off are both ``~1e-13`` at
``kappa D >~ 1``; the mode basis of a thin layer (``kappa D << 1``: its four exponentials
nearly coincide whatever ``lam_s``) loses ``~1e-16 / (kappa D)**4``, e.g. ``1e-7`` at
``kappa D = 0.005`` (measured; the closed form of :mod:`outer.unstressed` has no such loss).
This module is the check, not the production path (eight solves per value).

Examples
--------
>>> import numpy as np
>>> from outer.unstressed import surface_stiffness
>>> K = unstressed_stiffness(np.array([1.5]), depth=2.0)
>>> bool(np.allclose(K, surface_stiffness(np.array([1.5]), 2.0), rtol=1e-10, atol=0))
True
"""

from __future__ import annotations

import numpy as np

from .growth import regular_strain_from_compliance
from .growth_wrinkling import lowest_threshold
from .modes import Layer, Slab
from .stack import stack_determinant, top_compliance
from .substrate import HALFSPACE_FIELD_DEPTH, Substrate
from .validate import check_instance, check_int, check_real, check_strain, check_substrate_depth

__all__ = ["unit_stretch_limit", "unstressed_stiffness", "compliance", "wrinkling_curve",
           "regular_surface_strains", "H_DEFAULT", "LEVELS"]

#: Largest step of the extrapolation in the substrate's stretch, and the number of halvings.
H_DEFAULT, LEVELS = 0.05, 4


def _step(h) -> float:
    return check_real(h, "h", lo=1e-4, hi=0.1, reason="the stretch step of the extrapolation")


def unit_stretch_limit(f, h: float = H_DEFAULT, levels: int = LEVELS):
    """``f(1)`` from ``f(1 +- h / 2**j)``, ``j < levels``, by Richardson's extrapolation in
    ``h**2`` (error ``O(h**(2 levels))``).

    ``f(lam_s)`` returns a number or an array (of a fixed shape).
    """
    h = _step(h)
    levels = check_int(levels, "levels", lo=1, hi=8, reason="Richardson levels")
    table = [0.5 * (np.asarray(f(1.0 + h / 2**j)) + np.asarray(f(1.0 - h / 2**j)))
             for j in range(levels)]
    for m in range(1, levels):
        table = [(4**m * table[j + 1] - table[j]) / (4**m - 1) for j in range(len(table) - 1)]
    return table[0]


def unstressed_stiffness(kappa, depth: float | None = None, h: float = H_DEFAULT) -> np.ndarray:
    """Top-face stiffness of an unstressed substrate (unit modulus) from a single prestretched
    layer of :mod:`outer.modes` whose stretch tends to 1: the inverse of its top compliance.

    The check of :func:`outer.unstressed.surface_stiffness` (same arguments and result).
    """
    kappa = np.atleast_1d(np.asarray(kappa, dtype=float))
    if depth is None:
        slab = Slab(bottom="halfspace", layers=(Layer(HALFSPACE_FIELD_DEPTH, 1.0),))
    else:
        slab = Slab(bottom="bonded", layers=(Layer(check_substrate_depth(depth, "depth"), 1.0),))
    return unit_stretch_limit(lambda ls: np.linalg.inv(top_compliance(kappa, [ls], slab)), h)


def _stack(substrate) -> Slab:
    return check_instance(substrate, "substrate", Substrate).slab


def compliance(k, eps: float, substrate: Substrate, h: float = H_DEFAULT) -> np.ndarray:
    """Top-face compliance of the grown film (the check of
    :func:`outer.growth.surface_compliance`), shape ``(k.size, 2, 2)``."""
    lam = 1.0 - check_strain(eps)
    slab = _stack(substrate)
    k = np.atleast_1d(np.asarray(k, dtype=float))
    return unit_stretch_limit(lambda ls: top_compliance(k, [lam, ls], slab), h)


def wrinkling_curve(substrate: Substrate, k, eps_max: float | None = None,
                    h: float = H_DEFAULT) -> np.ndarray:
    """``eps_w(k)`` extrapolated from the thresholds of the film on a substrate at stretch
    ``lam_s -> 1`` (the check of :func:`outer.growth_wrinkling.wrinkling_curve`; ``NaN`` where
    there is none)."""
    slab = _stack(substrate)

    def at(ls):
        return lowest_threshold(lambda kk, e: stack_determinant(kk, [1.0 - e, ls], slab), k,
                                eps_max)

    return unit_stretch_limit(at, h)


def regular_surface_strains(substrate: Substrate, eps: float, Ls,
                            h: float = H_DEFAULT) -> np.ndarray:
    """The regular surface strain of a row of unit dipoles from :func:`compliance` (the check of
    :func:`outer.growth.regular_surface_strains`)."""
    return regular_strain_from_compliance(
        lambda k: compliance(k, eps, substrate, h)[:, 0, 0], eps, Ls)

"""Linear thresholds: the strains at which a flat compressed slab has a nontrivial incremental mode.

Scaling: lengths by the reference slab thickness; ``L`` is the reference period, so the modes
of a periodic slab have ``k_n = 2 pi n / L``.

Notes
-----
A mode of wavenumber ``k`` exists where ``det bc_matrix(k, lam) = 0`` (:mod:`outer.modes`). At
``eps -> 0`` the two exponent families coincide (``k = k/lam**2``), so the determinant vanishes
there like ``(lam**-2 - 1)**(2 n_layers)``; dividing by that factor leaves a function that is
nonzero at small strain and changes sign at each threshold. Roots are bracketed on a grid in
``eps`` and polished by Brent's method. For a free slab the mid-plane symmetry splits the
modes into flexural (``u2`` the same on both faces) and extensional (opposite) families.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .biot import eps_biot
from .errors import ParameterError
from .modes import Slab, basis_exponents, bc_matrix, component_factors
from .validate import L_MAX, L_MIN, check_int, check_period, check_real, check_strain

__all__ = ["degeneracy_order", "mode_determinant", "family_determinants", "mode_thresholds", "Threshold",
           "buckling_strain", "check_flat_stable", "check_flat_stable_periods", "longest_stable_period"]

_GRID = 400
_EPS_REF = 1e-7  # reference strain at which every mode of period <= L_MAX = 1e3 is stable
_RESOLUTION = 1e-11  # roots closer than this to eps_max are not resolved
_N_HARMONICS_MAX = 10_000  # a bound on the harmonics searched (L_MAX = 1e3 needs 1000)


def _lowest_grid_strain(k: float) -> float:
    """The first strain of the threshold search at wavenumber ``k``: a tenth of the smallest
    threshold any slab of unit thickness can have there, the Euler strain of the free slab
    ``(k H)**2 / 12`` (``pi**2 / (3 L**2)`` for ``k = 2 pi / L``), or ``1e-6`` if that is
    lower, so that the search brackets the flexural root for every accepted period."""
    return min(1e-6, 0.1 * k * k / 12.0)


def degeneracy_order(slab: Slab) -> int:
    """Order of the zero of ``det bc_matrix`` at ``eps = 0``: one per coinciding pair.

    Each layer has two pairs of exponents that coincide at ``eps = 0``; a semi-infinite last
    layer (``bottom='halfspace'``) admits only one of its pairs.
    """
    return 2 * len(slab.layers) - (1 if slab.bottom == "halfspace" else 0)


def mode_determinant(k: float, eps, slab: Slab) -> np.ndarray:
    """Scaled determinant of the homogeneous boundary-value problem at wavenumber ``k``.

    Vectorised over ``eps`` (and ``k``, broadcast against it): one batched determinant of all
    the boundary-value matrices.
    """
    k, eps = np.broadcast_arrays(np.asarray(k, dtype=float), np.atleast_1d(np.asarray(eps, dtype=float)))
    lam = 1.0 - eps.ravel()
    M = bc_matrix(k.ravel().copy(), lam, slab)
    out = np.linalg.det(M) / (lam**-2 - 1.0) ** degeneracy_order(slab)
    return out.reshape(eps.shape)


@dataclass(frozen=True)
class Threshold:
    """A linear threshold: strain, wavenumber, and the mode's family (``'flexural'``,
    ``'extensional'`` or ``'surface'`` where no mid-plane symmetry applies)."""

    eps: float
    k: float
    family: str


def _family(k: float, eps: float, slab: Slab) -> str:
    if not (slab.top == slab.bottom and len(slab.layers) == 1):
        return "surface"
    lam = 1.0 - eps
    from scipy.linalg import null_space  # lazy: scipy.linalg/optimize cost ~0.5 s to import

    v = null_space(bc_matrix(np.array([k]), lam, slab)[0], rcond=1e-8)
    if v.shape[1] != 1:
        return "degenerate"
    c = v[:, 0]
    m = basis_exponents(np.array(k), lam)
    U2 = component_factors(k, m, lam)["u2"]
    H = slab.thickness
    top = np.sum(c * U2 * np.exp(m * (0.0 - np.array([0, 0, -H, -H]))))
    bot = np.sum(c * U2 * np.exp(m * (-H - np.array([0, 0, -H, -H]))))
    return "flexural" if top * bot > 0 else "extensional"


def _mirror_symmetric(slab: Slab) -> bool:
    return slab.top == slab.bottom and len(slab.layers) == 1


def family_determinants(k: float, eps, slab: Slab) -> dict[str, np.ndarray]:
    """Scaled determinant of each mode family at wavenumber ``k``, vectorised over ``eps``.

    A single layer with the same support on both faces is symmetric about its mid-plane; the
    mirror maps the amplitudes ``(a, b)`` (top- and bottom-referred pairs) to ``(-b, -a)``, so
    the modes split into flexural (``b = a``: ``u2`` equal on both faces) and extensional
    (``b = -a``) ones, with ``det M = -det(A + B) det(A - B)`` where ``A, B`` are the top
    face's rows against the two pairs. Each factor has simple roots even where the two
    families' thresholds nearly coincide (both tend to Biot's at large ``k``, ``exp(-k H)``
    apart), which a sign change of the full determinant would miss. Otherwise one family,
    ``'surface'``, with :func:`mode_determinant`. ``k`` is broadcast against ``eps``.
    """
    if not _mirror_symmetric(slab):
        return {"surface": mode_determinant(k, eps, slab)}
    k, eps = np.broadcast_arrays(np.asarray(k, dtype=float), np.atleast_1d(np.asarray(eps, dtype=float)))
    lam = 1.0 - eps.ravel()
    M = bc_matrix(k.ravel().copy(), lam, slab)
    A, B = M[:, :2, :2], M[:, :2, 2:4]
    scale = lam**-2 - 1.0
    return {"flexural": (np.linalg.det(A + B) / scale).reshape(eps.shape),
            "extensional": (np.linalg.det(A - B) / scale).reshape(eps.shape)}


def mode_thresholds(k: float, slab: Slab, eps_max: float | None = None) -> list[Threshold]:
    """All thresholds ``0 < eps < eps_max`` (default Biot's) of the mode ``k``, ascending.

    Each family's determinant (:func:`family_determinants`) is bracketed on a grid in ``eps``
    from a tenth of the Euler strain ``k**2 / 12`` (or ``1e-6``, if lower) to ``eps_max -
    1e-11``, and its roots polished by Brent's method. Roots
    within ``1e-11`` of ``eps_max`` are not resolved: at large ``k`` the slab modes tend to
    Biot's threshold exponentially (``~exp(-2 k H)``), so the default bound cannot tell a
    root there from round-off.
    """
    k = check_real(k, "k", lo=0.0, lo_open=True, reason="a wavenumber")
    top = eps_biot() if eps_max is None else check_strain(eps_max, "eps_max", allow_beyond_biot=True)
    start = _lowest_grid_strain(k)
    grid = np.concatenate([np.geomspace(start, 0.02, 60 + int(np.log10(1e-6 / start) * 10)),
                           np.linspace(0.02, top, _GRID)[1:]])
    grid = np.unique(np.append(grid[grid < top - _RESOLUTION], top - _RESOLUTION))
    from scipy.optimize import brentq  # lazy import (start-up time of the CLI)

    out = []
    for family, d in family_determinants(k, grid, slab).items():
        def f(e, family=family):
            return family_determinants(k, e, slab)[family][0]

        for lo, hi, dlo, dhi in zip(grid[:-1], grid[1:], d[:-1], d[1:]):
            if dlo == 0.0 or np.sign(dlo) != np.sign(dhi):
                root = brentq(f, lo, hi, xtol=1e-13, rtol=1e-13, maxiter=200)
                name = family if family != "surface" else _family(k, root, slab)
                out.append(Threshold(float(root), float(k), name))
    return sorted(out, key=lambda t: t.eps)


def buckling_strain(slab: Slab, L: float, n_max: int = 8,
                    eps_max: float | None = None) -> Threshold | None:
    """Smallest threshold over the modes ``k_n = 2 pi n / L``, ``n = 1..n_max``, or ``None``.

    ``None`` means: no nontrivial incremental solution of period ``L`` for ``0 < eps <
    eps_max`` (default Biot's threshold ``eps_B``) among the first ``n_max`` harmonics
    (``1 <= n_max <= 10000``).
    """
    L = check_period(L)
    n_max = check_int(n_max, "n_max", lo=1, hi=_N_HARMONICS_MAX, reason="harmonics searched")
    found = []
    for n in range(1, n_max + 1):
        found += mode_thresholds(2 * np.pi * n / L, slab, eps_max)[:1]
    return min(found, key=lambda t: t.eps) if found else None


def check_flat_stable(slab: Slab, eps: float, L: float | None) -> None:
    """Raise :class:`ParameterError` if the flat slab is already linearly unstable at ``eps``.

    Periodic slabs are checked mode by mode over the harmonics ``k_n = 2 pi n / L``, ``n <=
    max(8, L)`` (at ``k >= 2 pi`` every family's threshold exceeds 0.43): a mode is unstable at
    ``eps`` when a family determinant has changed sign between ``eps_ref = min(1e-7, Euler
    strain / 30)`` and ``eps`` (one batched evaluation over all harmonics; the root search of
    :func:`mode_thresholds` runs only for the longest unstable harmonic, to word the error,
    with the longest stable period). An isolated source in a slab with no support on either
    face is refused outright, because such a slab buckles at long wavelengths under any
    compression.
    """
    eps = check_strain(eps)
    if L is None or np.isinf(L):
        if slab.top == "free" and slab.bottom == "free":
            raise ParameterError(
                "an unsupported (free-free) slab of infinite period buckles under any "
                "compression; give a finite period L", parameter="L")
        return
    L = check_period(L)
    n_max = max(8, int(np.ceil(L)))
    ks = 2 * np.pi * np.arange(1, n_max + 1) / L
    eps_ref = min(_EPS_REF, _lowest_grid_strain(ks[0]) / 3.0)
    flipped = np.zeros(n_max, dtype=bool)
    for d_ref, d in zip(family_determinants(ks, eps_ref, slab).values(),
                        family_determinants(ks, eps, slab).values()):
        flipped |= np.sign(d_ref) != np.sign(d)
    if not flipped.any():
        return
    k = float(ks[int(np.argmax(flipped))])
    t = mode_thresholds(k, slab, eps_max=eps)[:1]
    where = "" if not t else f" ({t[0].family} mode k = {k:.4g} buckles at eps = {t[0].eps:.6g})"
    L_stable = longest_stable_period(slab, eps)
    raise ParameterError(
        f"the flat {slab.bottom}-bottom slab of period L = {L:g} is linearly unstable at "
        f"eps = {eps:.6f}{where}; valid at this strain: L < {L_stable:.5g}", parameter="L")


def check_flat_stable_periods(slab: Slab, eps: float, Ls) -> None:
    """:func:`check_flat_stable` for every period of ``Ls``, with one batched evaluation of the
    determinants of all their harmonics (the same harmonics, the same reference strain; the
    first unstable period is refused with :func:`check_flat_stable`'s message)."""
    eps = check_strain(eps)
    Ls = [check_period(L) for L in Ls]
    ks = [2 * np.pi * np.arange(1, max(8, int(np.ceil(L))) + 1) / L for L in Ls]
    refs = {min(_EPS_REF, _lowest_grid_strain(k[0]) / 3.0) for k in ks}
    if len(refs) != 1:  # periods beyond the common reference strain: one at a time
        for L in Ls:
            check_flat_stable(slab, eps, L)
        return
    (eps_ref,) = refs
    k_all = np.concatenate(ks)
    flipped = np.zeros(k_all.size, dtype=bool)
    for d_ref, d in zip(family_determinants(k_all, eps_ref, slab).values(),
                        family_determinants(k_all, eps, slab).values()):
        flipped |= np.sign(d_ref) != np.sign(d)
    ends = np.cumsum([k.size for k in ks])
    for L, part in zip(Ls, np.split(flipped, ends[:-1])):
        if part.any():
            check_flat_stable(slab, eps, L)  # raises, with the message of one period


def longest_stable_period(slab: Slab, eps: float) -> float:
    """Largest period ``L <= L_MAX`` for which the flat slab is linearly stable at ``eps``
    (``inf`` if every accepted period is).

    Only a slab with both faces free has thresholds below Biot's at long wavelengths: this
    solves ``eps_1(k = 2 pi / L) = eps`` for ``L`` by Brent's method, where ``eps_1(k)`` is the
    lowest threshold of the mode ``k`` (:func:`mode_thresholds`), bracketed between ``k =
    2 pi / L_MAX`` and ``k = 2 pi / L_MIN``.
    """
    eps = check_strain(eps)
    if not (slab.top == "free" and slab.bottom == "free"):
        return float("inf")
    from scipy.optimize import brentq  # lazy import (start-up time of the CLI)

    def excess(k):
        t = mode_thresholds(k, slab)
        return (t[0].eps if t else 1.0) - eps

    k_lo, k_hi = 2 * np.pi / L_MAX, 2 * np.pi / L_MIN
    if excess(k_lo) > 0:
        return float("inf")
    if excess(k_hi) <= 0:  # unreachable for eps < eps_B; kept as a loud guard
        raise ParameterError(f"eps = {eps!r}: the flat slab is unstable at every period", parameter="eps")
    return float(2 * np.pi / brentq(excess, k_lo, k_hi, xtol=1e-12, maxiter=200))

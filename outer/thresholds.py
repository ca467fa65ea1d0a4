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
from .prestress import check_period

__all__ = ["degeneracy_order", "mode_determinant", "family_determinants", "mode_thresholds", "Threshold", "buckling_strain",
           "check_flat_stable"]

_GRID = 400
_EPS_REF = 1e-7  # reference strain at which every mode of period <= 1e3 is stable
_RESOLUTION = 1e-11  # roots closer than this to eps_max are not resolved


def degeneracy_order(slab: Slab) -> int:
    """Order of the zero of ``det bc_matrix`` at ``eps = 0``: one per coinciding pair.

    Each layer has two pairs of exponents that coincide at ``eps = 0``; a semi-infinite last
    layer (``bottom='halfspace'``) admits only one of its pairs.
    """
    return 2 * len(slab.layers) - (1 if slab.bottom == "halfspace" else 0)


def mode_determinant(k: float, eps, slab: Slab) -> np.ndarray:
    """Scaled determinant of the homogeneous boundary-value problem at wavenumber ``k``.

    Vectorised over ``eps``: one batched determinant of all the boundary-value matrices.
    """
    eps = np.atleast_1d(np.asarray(eps, dtype=float))
    lam = 1.0 - eps.ravel()
    M = bc_matrix(np.full(lam.shape, float(k)), lam, slab)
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
    ``'surface'``, with :func:`mode_determinant`.
    """
    eps = np.atleast_1d(np.asarray(eps, dtype=float))
    if not _mirror_symmetric(slab):
        return {"surface": mode_determinant(k, eps, slab)}
    lam = 1.0 - eps.ravel()
    M = bc_matrix(np.full(lam.shape, float(k)), lam, slab)
    A, B = M[:, :2, :2], M[:, :2, 2:4]
    scale = lam**-2 - 1.0
    return {"flexural": (np.linalg.det(A + B) / scale).reshape(eps.shape),
            "extensional": (np.linalg.det(A - B) / scale).reshape(eps.shape)}


def mode_thresholds(k: float, slab: Slab, eps_max: float | None = None) -> list[Threshold]:
    """All thresholds ``0 < eps < eps_max`` (default Biot's) of the mode ``k``, ascending.

    Each family's determinant (:func:`family_determinants`) is bracketed on a grid in ``eps``
    whose last point is ``eps_max - 1e-11`` and its roots polished by Brent's method. Roots
    within ``1e-11`` of ``eps_max`` are not resolved: at large ``k`` the slab modes tend to
    Biot's threshold exponentially (``~exp(-2 k H)``), so the default bound cannot tell a
    root there from round-off.
    """
    if not (np.isfinite(k) and k > 0):
        raise ParameterError(f"wavenumber k = {k!r} must be > 0")
    top = eps_biot() if eps_max is None else float(eps_max)
    if not (0.0 < top < 1.0):
        raise ParameterError(f"eps_max = {eps_max!r} must satisfy 0 < eps_max < 1")
    grid = np.concatenate([np.geomspace(1e-6, 0.02, 60), np.linspace(0.02, top, _GRID)[1:]])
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
    eps_max`` (default Biot's threshold ``eps_B``) among the first ``n_max`` harmonics.
    """
    L = check_period(L)
    found = []
    for n in range(1, n_max + 1):
        found += mode_thresholds(2 * np.pi * n / L, slab, eps_max)[:1]
    return min(found, key=lambda t: t.eps) if found else None


def check_flat_stable(slab: Slab, eps: float, L: float | None) -> None:
    """Raise :class:`ParameterError` if the flat slab is already linearly unstable at ``eps``.

    Periodic slabs are checked mode by mode over the harmonics ``k_n = 2 pi n / L``, ``n <=
    max(8, L)`` (at ``k >= 2 pi`` every family's threshold exceeds 0.43): a mode is unstable at
    ``eps`` when a family determinant has changed sign between ``eps_ref = 1e-7`` and ``eps``
    (one batched evaluation; the full root search of :func:`buckling_strain` runs only to word
    the error). An isolated source in a slab with no support on either face is refused
    outright, because such a slab buckles at long wavelengths under any compression.
    """
    if L is None or np.isinf(L):
        if slab.top == "free" and slab.bottom == "free":
            raise ParameterError(
                "an unsupported (free-free) slab of infinite period buckles under any "
                "compression; give a finite period L")
        return
    n_max = max(8, int(np.ceil(L)))
    probe = np.array([_EPS_REF, float(eps)])
    flipped = False
    for n in range(1, n_max + 1):
        for d in family_determinants(2 * np.pi * n / L, probe, slab).values():
            flipped |= bool(np.sign(d[0]) != np.sign(d[1]))
    if not flipped:
        return
    t = buckling_strain(slab, L, n_max=n_max, eps_max=eps)
    where = "" if t is None else (f" ({t.family} mode k = {t.k:.4g} buckles at eps = "
                                  f"{t.eps:.6f})")
    raise ParameterError(
        f"the flat {slab.bottom}-bottom slab of period L = {L:g} is linearly unstable at "
        f"eps = {eps:.6f}{where}; valid: eps below that, or a shorter period")

"""Surface stiffness of an unstressed incompressible solid: a half-space, or a layer on a rigid
base.

Scaling: lengths by a reference length of the caller's choice (the grown film thickness in
:mod:`outer.growth`), stresses by the solid's own shear modulus; reference coordinates ``Y``,
which coincide with the current ones (no prestress), top face ``Y2 = 0``.

Notes
-----
**Field equations.** Linear incompressible elasticity (the neo-Hookean solid linearised about
``F = 1``, ``p0 = 1``): ``dS = grad u - cof(grad u) - q 1``, ``div u = 0``. A stream function
``psi`` with ``u1 = psi_,2``, ``u2 = -psi_,1`` (the ``lam = 1`` case of :mod:`outer.modes`)
satisfies the constraint; eliminating ``q`` leaves ``Lap Lap psi = 0``. In the even family
(``u1 ~ sin kappa Y1``, ``u2 ~ cos kappa Y1``) ``psi = Psi(Y2) sin(kappa Y1)`` with the
degenerate exponents ``+-kappa`` (each twice)::

    Psi = (a + b Y2) exp(kappa Y2) + (c + d Y2) exp(-kappa Y2),

    U1 = Psi',   U2 = -kappa Psi,   Q = -(Psi''' - kappa**2 Psi') / kappa,
    T1 = Psi'' + kappa**2 Psi,      T2 = -2 kappa Psi' - Q,

where ``(U1, U2)``, ``(T1, T2)`` are the coefficients of ``(sin, cos)`` of the displacement and
of the traction ``dS . e2`` on a face ``Y2 = const`` (``t1 = u1,2 + u2,1``, ``t2 = u2,2 - u1,1
- q``: the ``lam = 1`` case of :func:`outer.incremental.face_traction`).

**Stiffness.** The top face's traction is linear in its displacement, ``T = mu K U`` with a
symmetric 2x2 matrix ``K(kappa)`` (Betti reciprocity). For a half-space only ``c = d = 0`` stay
bounded, ``U1 = kappa a + b``, ``U2 = -kappa a``, ``T1 = 2 kappa U1``, ``T2 = 2 kappa U2``::

    K = 2 kappa 1                                               (half-space).

For a layer of depth ``D`` bonded to a rigid base (``U = 0`` at ``Y2 = -D``), solving the four
conditions for ``(a, b, c, d)`` (sympy; the tests check it against the prestressed layer of
:mod:`outer.modes` as its stretch tends to 1) gives, with ``t = kappa D``,
``f1 = sinh 2t - 2t``, ``f2 = sinh**2 t - t**2``::

    K11 = kappa f1 / f2,   K22 = kappa (f1 + 4 t) / f2,   K12 = K21 = 2 kappa t**2 / f2.

``t -> inf`` recovers the half-space; ``t -> 0`` the thin-layer (lubrication) limits ``K11 ->
4 / D`` (shear of a layer that carries no net flux) and ``K22 -> 12 / (kappa**2 D**3)``. Below
``t = 1`` the power series of ``f1``, ``f2`` are summed (the closed forms lose ``~1/t**4`` to
cancellation); above it the forms in ``E = exp(-2t)``, ``f1 = (1 - E**2 - 4 t E) / (2 E)``,
``f2 = ((1 - E)**2 - 4 t**2 E) / (4 E)``, whose common factor cancels and which do not overflow.

Examples
--------
>>> import numpy as np
>>> K = surface_stiffness(np.array([2.0]), depth=50.0)[0]   # a deep layer is a half-space
>>> bool(np.allclose(K, 4.0 * np.eye(2), rtol=0, atol=1e-12))
True
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError
from .validate import check_substrate_depth

__all__ = ["surface_stiffness"]

_SERIES_TERMS = 16  # (2t)**2n / (2n)! at t = 1, n = 16: 2e-17 of the leading term


def _series(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``f1 / t**3``, ``f2 / t**4`` by their power series (``t <= 1``)."""
    s = t * t
    f1 = np.zeros_like(t)
    f2 = np.zeros_like(t)
    for n in range(_SERIES_TERMS, 0, -1):  # f1 / t**3 = sum_{n>=1} 2**(2n+1) s**(n-1) / (2n+1)!
        f1 = f1 * s + 2.0 ** (2 * n + 1) / math.factorial(2 * n + 1)
    for n in range(_SERIES_TERMS + 1, 1, -1):  # f2 / t**4 = sum_{n>=2} 2**(2n) s**(n-2) / (2 (2n)!)
        f2 = f2 * s + 2.0 ** (2 * n) / (2.0 * math.factorial(2 * n))
    return f1, f2


def surface_stiffness(kappa, depth: float | None = None) -> np.ndarray:
    """Stiffness ``K`` of the top face of an unstressed incompressible solid (unit modulus).

    Parameters
    ----------
    kappa
        Wavenumbers in the solid's reference (= current) frame, finite and ``> 0``; any shape.
    depth
        Depth ``D`` of a layer bonded to a rigid base
        (:func:`outer.validate.check_substrate_depth`), or ``None`` for a half-space.

    Returns
    -------
    numpy.ndarray
        Shape ``kappa.shape + (2, 2)``: ``T = K U`` for the ``(sin, cos)`` coefficients of the
        traction ``dS . e2`` and displacement of the top face (see the module notes).
    """
    kappa = np.asarray(kappa, dtype=float)
    if not np.all(np.isfinite(kappa) & (kappa > 0)):
        raise ParameterError("wavenumbers kappa must be finite numbers > 0", parameter="kappa")
    K = np.zeros(kappa.shape + (2, 2))
    if depth is None:
        K[..., 0, 0] = K[..., 1, 1] = 2.0 * kappa
        return K
    D = check_substrate_depth(depth, "depth")
    t = kappa * D
    k11 = np.empty_like(t)
    k22 = np.empty_like(t)
    k12 = np.empty_like(t)
    small = t <= 1.0
    if np.any(small):
        ts = t[small]
        g1, g2 = _series(ts)  # f1 = t**3 g1, f2 = t**4 g2
        k11[small] = g1 / (ts * g2)
        k22[small] = (g1 + 4.0 / ts**2) / (ts * g2)
        k12[small] = 2.0 / (ts**2 * g2)
    if np.any(~small):
        tl = t[~small]
        E = np.exp(-2.0 * tl)
        delta = (1.0 - E) ** 2 - 4.0 * tl**2 * E  # 4 E f2
        k11[~small] = 2.0 * (1.0 - E**2 - 4.0 * tl * E) / delta
        k22[~small] = 2.0 * (1.0 - E**2 + 4.0 * tl * E) / delta
        k12[~small] = 8.0 * tl**2 * E / delta
    K[..., 0, 0] = kappa * k11
    K[..., 1, 1] = kappa * k22
    K[..., 0, 1] = K[..., 1, 0] = kappa * k12
    return K

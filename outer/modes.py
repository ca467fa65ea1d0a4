"""Fourier modes of the incremental problem in a stack of prestressed layers.

Scaling: lengths by the reference slab thickness (the total thickness of the default slab is 1),
stresses by the shear modulus of the top layer; reference coordinates, top face ``X2 = 0``.

Notes
-----
About ``x_r = A X`` with ``A = diag(lam, 1/lam)``, ``p = mu (p0 + q)``, ``p0 = lam**-2``, the
incremental nominal stress of a layer of modulus ``mu`` is ``dS = mu (grad u - p0 cof(grad u) -
q cof A)``. A stream function ``psi`` with ``u1 = lam psi_,2``, ``u2 = -psi_,1 / lam`` satisfies
the constraint ``cof A : grad u = u1,1/lam + lam u2,2 = 0``. Since ``div cof(grad u) = 0``,
equilibrium reads ``Lap u1 = q_,1 / lam``, ``Lap u2 = lam q_,2``, and eliminating ``q``::

    Lap (d11 + lam**4 d22) psi = 0.

For the *even* family (``u1 ~ sin k X1``, ``u2 ~ cos k X1``; mirror-symmetric about ``X1 = 0``)
``psi = Psi(X2) sin(k X1)`` with ``Psi = sum_j c_j exp(m_j (X2 - ref_j))`` and the four exponents
``m = +k, +k/lam**2`` (referred to the layer's top, decaying downward) and ``-k, -k/lam**2``
(referred to its bottom). Every basis function is bounded by 1 inside its layer, which keeps the
boundary-value system well conditioned at large ``k``. Per basis function (``phi = exp(...)``):

* ``U1 = lam m phi``            (coefficient of ``sin``),   ``U1' = lam m**2 phi``
* ``U2 = -(k / lam) phi``       (coefficient of ``cos``),   ``U2' = -(k / lam) m phi``
* ``Q = -lam**2 m (m**2 - k**2) / k phi``  (``q``, coefficient of ``cos``; from ``q_,1 = lam**2
  Lap psi_,2``)
* ``u1,1 = k U1 cos``, ``u1,2 = U1' sin``, ``u2,1 = -k U2 sin``, ``u2,2 = U2' cos``
* ``dS12 = mu (U1' - p0 k U2) sin``, ``dS22 = mu (U2' - p0 k U1 - lam Q) cos``.

The odd family is the even one translated by a quarter wave, so sources at arbitrary ``X1`` are
translates of sources at ``X1 = 0`` (see :mod:`outer.layer`).

**Half-space bottom.** With ``bottom='halfspace'`` the last layer extends to ``X2 -> -inf``:
only its two downward-decaying functions (``m = k, k/lam**2``, top-referred) are admitted, and
the two bottom rows of the system set the amplitudes of its growing (bottom-referred) functions
to zero. This is exact (no truncation depth); the last layer's ``thickness`` then only bounds
the points where :mod:`outer.layer` evaluates fields.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError

__all__ = ["Layer", "Slab", "SUPPORTS", "BOTTOM_SUPPORTS", "check_support", "basis_exponents",
           "component_factors", "bc_matrix"]

SUPPORTS = ("free", "sliding", "bonded")
#: Bottom conditions: a support of the bottom face, or a semi-infinite last layer.
BOTTOM_SUPPORTS = SUPPORTS + ("halfspace",)


def check_support(support: str, *, name: str = "support") -> str:
    """A face support: ``'free'`` (traction-free), ``'sliding'`` (``u2 = 0``, no shear) or
    ``'bonded'`` (``u = 0``); raises :class:`ParameterError` otherwise (the one message of
    this rule, see :mod:`outer.pattern`)."""
    if support not in SUPPORTS:
        raise ParameterError(f"{name} = {support!r} is not a support (one of {', '.join(SUPPORTS)})")
    return support



@dataclass(frozen=True)
class Layer:
    """One bonded layer: reference ``thickness`` and shear ``modulus`` (top layer's = 1)."""

    thickness: float = 1.0
    modulus: float = 1.0

    def __post_init__(self):
        for name in ("thickness", "modulus"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ParameterError(f"Layer.{name} = {value!r} must be a finite number > 0")


@dataclass(frozen=True)
class Slab:
    """A stack of layers with a boundary condition on each outer face.

    Parameters
    ----------
    bottom, top
        ``'free'`` (traction-free), ``'sliding'`` (``u2 = 0``, no shear traction) or
        ``'bonded'`` (``u = 0``). The paper's "supported, freely sliding" slab is
        ``Slab(bottom='sliding')``; its "unsupported" slab is ``Slab(bottom='free')``.
        ``bottom`` may also be ``'halfspace'``: the last layer is semi-infinite (decaying
        modes only; its ``thickness`` only bounds where fields are evaluated).
    layers
        Top to bottom. The default is one layer of thickness 1.
    """

    bottom: str = "sliding"
    top: str = "free"
    layers: tuple[Layer, ...] = (Layer(),)

    def __post_init__(self):
        if self.bottom != "halfspace":  # a semi-infinite last layer (BOTTOM_SUPPORTS)
            check_support(self.bottom, name="Slab.bottom")
        check_support(self.top, name="Slab.top")
        if not self.layers:
            raise ParameterError("Slab.layers must hold at least one Layer")
        object.__setattr__(self, "layers", tuple(self.layers))

    @property
    def thickness(self) -> float:
        """Total reference thickness."""
        return float(sum(layer.thickness for layer in self.layers))

    def interfaces(self) -> np.ndarray:
        """``X2`` of the faces and interfaces, top (0) to bottom (``-thickness``)."""
        return -np.concatenate([[0.0], np.cumsum([ly.thickness for ly in self.layers])])

    def face_X2(self, face: str) -> float:
        """``X2`` of face ``'top'`` or ``'bottom'``."""
        if face == "top":
            return 0.0
        if face == "bottom":
            return -self.thickness
        raise ParameterError(f"face = {face!r} is not 'top' or 'bottom'")

    def support(self, face: str) -> str:
        """Boundary condition on ``face``."""
        self.face_X2(face)
        return self.top if face == "top" else self.bottom


def basis_exponents(k: np.ndarray, lam) -> np.ndarray:
    """Exponents ``m`` of the four basis functions of a layer, shape ``k.shape + (4,)``.

    ``lam`` is a float or an array that broadcasts against ``k`` (then the shape is the
    broadcast shape ``+ (4,)``).
    """
    k, r = np.broadcast_arrays(np.asarray(k, dtype=float), np.asarray(lam, dtype=float) ** -2)
    return np.stack([k, k * r, -k, -k * r], axis=-1)


def _column(lam):
    """``lam`` shaped to broadcast against ``(..., 4)`` arrays of basis quantities."""
    return np.asarray(lam, dtype=float)[..., None] if np.ndim(lam) else float(lam)


def component_factors(k: np.ndarray, m: np.ndarray, lam: float) -> dict[str, np.ndarray]:
    """Mode coefficient of every field component per unit basis amplitude at ``phi = 1``.

    ``k`` broadcasts against ``m``. Keys: ``u1`` (sin), ``u2`` (cos), ``u11`` (cos), ``u12``
    (sin), ``u21`` (sin), ``u22`` (cos), ``q`` (cos), ``u111`` (= d u1,1 / d X1, sin), ``u1111`` (= d**2
    u1,1 / d X1**2, cos: with ``u1 = f X1**3`` of the degree-3 field it is ``6 f``), ``t1``
    (``dS12 / mu``, sin) and ``t2`` (``dS22 / mu``, cos).
    """
    p0 = lam**-2
    U1, dU1 = lam * m, lam * m**2
    U2, dU2 = -(k / lam) * np.ones_like(m), -(k / lam) * m
    Q = -(lam**2) * m * (m**2 - k**2) / k
    return {
        "u1": U1,
        "u2": U2,
        "u11": k * U1,
        "u12": dU1,
        "u21": -k * U2,
        "u22": dU2,
        "q": Q,
        "u111": -(k**2) * U1,
        "u1111": -(k**3) * U1,
        "t1": dU1 - p0 * k * U2,
        "t2": dU2 - p0 * k * U1 - lam * Q,
    }


def _face_rows(k, lam, support, sign, mu):
    """Two BC rows (per unit amplitude of the four basis functions at the face's ``phi``).

    Returned as the dict of component factors needed, scaled so rows are O(1) in ``k``:
    displacements by ``1/k``, tractions by ``1/k**2``.
    """
    comp = component_factors(k[..., None], basis_exponents(k, lam), _column(lam))
    kk = k[..., None]
    if support == "free":
        return [sign * mu * comp["t1"] / kk**2, sign * mu * comp["t2"] / kk**2], "traction"
    if support == "sliding":
        return [comp["u2"] / kk, sign * mu * comp["t1"] / kk**2], "sliding"
    return [comp["u1"] / kk, comp["u2"] / kk], "displacement"


def bc_matrix(k: np.ndarray, lam, slab: Slab) -> np.ndarray:
    """Boundary-value matrix of the even family, shape ``k.shape + (4n, 4n)`` for ``n`` layers.

    ``k`` is a 1-d array (or scalar); ``lam`` a float or an array of the same shape as ``k``
    (one stretch per wavenumber, used to evaluate many strains at once).

    Unknowns: the four basis amplitudes of each layer, top layer first. Rows: two for the top
    face, four per interface (continuity of ``U1, U2, dS12, dS22``), two for the bottom face.
    Traction rows on a face with outward normal ``-e2`` carry the sign of ``-dS . e2``; rows are
    scaled by ``1/k`` (displacements) and ``1/k**2`` (tractions). The right-hand side of a face
    loaded by tractions ``(t1 sin, t2 cos)`` is ``(t1, t2) / k**2`` in that face's two rows.
    """
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if np.ndim(lam):
        k, lam = np.broadcast_arrays(k, np.asarray(lam, dtype=float))
        k = np.ascontiguousarray(k)
    n = len(slab.layers)
    z = slab.interfaces()
    m = basis_exponents(k, lam)  # (K, 4)
    M = np.zeros(k.shape + (4 * n, 4 * n))

    def phi(layer: int, X2: float) -> np.ndarray:
        ref = np.array([z[layer], z[layer], z[layer + 1], z[layer + 1]])
        return np.exp(m * (X2 - ref))  # (K, 4), <= 1 inside the layer

    comp = component_factors(k[:, None], m, _column(lam))
    kk = k[:, None]
    for face, row, layer, sign in (("top", 0, 0, 1.0), ("bottom", 4 * n - 2, n - 1, -1.0)):
        X2 = z[0] if face == "top" else z[-1]
        if slab.support(face) == "halfspace":  # no growing functions in the last layer
            M[:, row, 4 * layer + 2] = 1.0
            M[:, row + 1, 4 * layer + 3] = 1.0
            continue
        rows, _ = _face_rows(k, lam, slab.support(face), sign, slab.layers[layer].modulus)
        cols = slice(4 * layer, 4 * layer + 4)
        M[:, row, cols] = rows[0] * phi(layer, X2)
        M[:, row + 1, cols] = rows[1] * phi(layer, X2)
    for i in range(n - 1):
        X2 = z[i + 1]
        for side, layer in ((1.0, i), (-1.0, i + 1)):
            mu = slab.layers[layer].modulus
            ph = phi(layer, X2)
            cols = slice(4 * layer, 4 * layer + 4)
            base = 2 + 4 * i
            M[:, base + 0, cols] = side * comp["u1"] / kk * ph
            M[:, base + 1, cols] = side * comp["u2"] / kk * ph
            M[:, base + 2, cols] = side * mu * comp["t1"] / kk**2 * ph
            M[:, base + 3, cols] = side * mu * comp["t2"] / kk**2 * ph
    return M

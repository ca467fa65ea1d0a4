"""Fourier modes of a stack of bonded layers, each prestretched by its own stretch.

Scaling: lengths by the reference thickness of the top layer's material, stresses by the top
layer's shear modulus; each layer is described in its own reference coordinates (its own
stress-free state), ``k`` is the wavenumber in the *top* layer's reference frame.

Notes
-----
:func:`outer.modes.bc_matrix` describes a stack whose layers share one stretch ``lam`` and one
reference frame (a bilayer compressed together). Here layer ``i`` (thickness ``H_i`` in its own
reference, modulus ``mu_i``) is in the homogeneous state ``x = A_i Y``, ``A_i = diag(lam_i,
1/lam_i)``, ``p0_i = lam_i**-2``: traction-free on ``Y2 = const``, so the base state is in
equilibrium whatever the stretches (each layer's ``S e2`` vanishes at every interface). The
layers are bonded in that state: the material points that meet at an interface have the same
current position ``x1 = lam_0 X1 = lam_i Y1`` (``X`` the top layer's reference, ``Y`` layer
``i``'s). Within a layer the incremental problem is that of :mod:`outer.modes` with
``lam = lam_i``. Two consequences at the interfaces:

* **Wavenumber.** ``sin(k X1) = sin(k_i Y1)`` with ``k_i = k lam_i / lam_0``: layer ``i``'s
  modes are those of :mod:`outer.modes` at its own wavenumber ``k_i``. The displacement
  increment is a vector of the current space, so ``(U1, U2)`` are continuous as they are.
* **Traction.** A nominal traction is a force per unit *reference* length of its own layer. A
  segment ``dX1`` of the interface is ``dY1 = rho_i dX1`` of layer ``i``'s reference,
  ``rho_i = lam_0 / lam_i``, so the force balance of the segment reads::

      rho_i mu_i dS^(i) e2 = rho_{i+1} mu_{i+1} dS^(i+1) e2,

  i.e. traction rows carry the factor ``rho_i mu_i`` (and, on the bottom face, the support's
  condition the factor ``rho_{n-1} mu_{n-1}``). There is no geometric term: both sides are
  nominal stresses about states whose own tractions on the interface vanish.

With every ``lam_i = lam`` (``rho_i = 1``, ``k_i = k``) the matrix is
:func:`outer.modes.bc_matrix` (tested entry by entry). A film grown in-plane by ``g`` on an
unstressed substrate is ``lam_0 = 1/g``, ``lam_1 = 1`` (:mod:`outer.growth_modes`; at
``lam_1 = 1`` the substrate's exponents coincide and this basis degenerates, which is why that
module takes the limit ``lam_1 -> 1``). Rows are scaled like those of ``bc_matrix``:
displacements by ``1/k``, tractions by ``1/k**2``, with the top layer's ``k``.
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError
from .modes import Slab, basis_exponents, component_factors
from .validate import check_instance

__all__ = ["stack_matrix", "stack_determinant", "top_compliance"]


def _stretches(stretches, slab: Slab, k: np.ndarray) -> list[np.ndarray]:
    """One stretch array of ``k``'s shape per layer (validated: finite, ``0 < lam``)."""
    check_instance(slab, "slab", Slab)
    if len(stretches) != len(slab.layers):
        raise ParameterError(f"stretches: {len(stretches)} given for {len(slab.layers)} layers",
                             parameter="stretches")
    out = [np.broadcast_to(np.asarray(s, dtype=float), k.shape) for s in stretches]
    if not all(np.all(np.isfinite(s) & (s > 0)) for s in out):
        raise ParameterError("stretches must be finite numbers > 0", parameter="stretches")
    return out


def stack_matrix(k, stretches, slab: Slab) -> np.ndarray:
    """Boundary-value matrix of the even family of a stack with per-layer stretches.

    Parameters
    ----------
    k
        Wavenumbers in the top layer's reference frame, 1-d (or scalar), ``> 0``.
    stretches
        One nominal stretch ``lam_i`` per layer of ``slab`` (top first), each a float or an
        array of ``k``'s shape.
    slab
        Layers (each thickness in its own reference), top and bottom conditions as in
        :class:`outer.modes.Slab`.

    Returns
    -------
    numpy.ndarray
        Shape ``k.shape + (4n, 4n)``, unknowns and rows ordered as in
        :func:`outer.modes.bc_matrix`; a top-face load ``(T1 sin, T2 cos)`` enters the first
        two rows as ``(T1, T2) / k**2``.
    """
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if not np.all(np.isfinite(k) & (k > 0)):
        raise ParameterError("wavenumbers k must be finite numbers > 0", parameter="k")
    lams = _stretches(stretches, slab, k)
    n = len(slab.layers)
    kk = k[:, None]
    M = np.zeros(k.shape + (4 * n, 4 * n))
    layer_data = []
    for i, (layer, lam) in enumerate(zip(slab.layers, lams)):
        ki = k * (lam / lams[0])  # exactly k when the stretches are equal
        m = basis_exponents(ki, lam)  # (K, 4)
        comp = component_factors(ki[:, None], m, lam[:, None])
        rho_mu = (lams[0] / lam)[:, None] * layer.modulus
        H = layer.thickness
        phi_top = np.exp(-np.abs(m) * np.array([0.0, 0.0, H, H]))  # exp(m (X2 - ref)), <= 1
        phi_bot = np.exp(-np.abs(m) * np.array([H, H, 0.0, 0.0]))
        rows = {"u1": comp["u1"] / kk, "u2": comp["u2"] / kk,
                "t1": rho_mu * comp["t1"] / kk**2, "t2": rho_mu * comp["t2"] / kk**2}
        layer_data.append((rows, phi_top, phi_bot))

    def face(row, layer, phi, sign, support):
        rows = layer_data[layer][0]
        names = {"free": ("t1", "t2"), "sliding": ("u2", "t1"), "bonded": ("u1", "u2")}[support]
        cols = slice(4 * layer, 4 * layer + 4)
        for r, name in enumerate(names):
            s = sign if name.startswith("t") else 1.0
            M[:, row + r, cols] = s * rows[name] * phi

    face(0, 0, layer_data[0][1], 1.0, slab.top)
    if slab.bottom == "halfspace":  # no growing functions in the last layer
        M[:, 4 * n - 2, 4 * n - 2] = 1.0
        M[:, 4 * n - 1, 4 * n - 1] = 1.0
    else:
        face(4 * n - 2, n - 1, layer_data[-1][2], -1.0, slab.bottom)
    for i in range(n - 1):
        for side, layer, phi in ((1.0, i, layer_data[i][2]), (-1.0, i + 1, layer_data[i + 1][1])):
            rows = layer_data[layer][0]
            cols = slice(4 * layer, 4 * layer + 4)
            for r, name in enumerate(("u1", "u2", "t1", "t2")):
                M[:, 2 + 4 * i + r, cols] = side * rows[name] * phi
    return M


def stack_determinant(k, stretches, slab: Slab) -> np.ndarray:
    """``det stack_matrix`` divided by ``prod_i (lam_i**-2 - 1)**o_i`` (``o_i = 2``, one less
    for a semi-infinite last layer): the zero of each layer's degenerate basis at
    ``lam_i = 1`` removed, as in :func:`outer.thresholds.mode_determinant`."""
    k = np.atleast_1d(np.asarray(k, dtype=float))
    M = stack_matrix(k, stretches, slab)
    scale = np.ones(k.shape)
    n = len(slab.layers)
    for i, lam in enumerate(_stretches(stretches, slab, k)):
        order = 1 if (i == n - 1 and slab.bottom == "halfspace") else 2
        scale = scale * (lam**-2 - 1.0) ** order
    return np.linalg.det(M) / scale


def top_compliance(k, stretches, slab: Slab) -> np.ndarray:
    """Displacement of the top face per unit top traction, ``U = C T``, shape ``k.shape + (2, 2)``.

    ``(U1, U2)``, ``(T1, T2)``: the ``(sin, cos)`` coefficients of the displacement and of the
    traction ``dS . e2`` (per unit reference length of the top layer) on the top face, which
    must be traction-free (``slab.top = 'free'``).
    """
    if slab.top != "free":
        raise ParameterError(f"top_compliance needs a traction-free top face, got {slab.top!r}",
                             parameter="slab")
    k = np.atleast_1d(np.asarray(k, dtype=float))
    M = stack_matrix(k, stretches, slab)
    rhs = np.zeros(M.shape[:-1] + (2,))
    rhs[:, 0, 0] = rhs[:, 1, 1] = 1.0 / k**2
    c = np.linalg.solve(M, rhs)[:, :4, :]  # top layer's amplitudes, (K, 4, 2)
    lam0 = _stretches(stretches, slab, k)[0]
    m = basis_exponents(k, lam0)
    comp = component_factors(k[:, None], m, lam0[:, None])
    phi = np.exp(-np.abs(m) * np.array([0.0, 0.0, 1.0, 1.0]) * slab.layers[0].thickness)
    U = np.stack([np.einsum("kj,kjl->kl", comp[name] * phi, c) for name in ("u1", "u2")], axis=1)
    return U

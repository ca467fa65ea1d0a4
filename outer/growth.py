"""A film grown in-plane by ``g`` on an unstressed substrate: its linear response and the
regular surface strain of a row of surface dipoles (thresholds: :mod:`outer.growth_wrinkling`).

Scaling: lengths by the grown (stress-free) film thickness, stresses by the film's shear
modulus; ``R = mu_substrate / mu_film``; the substrate is a half-space or a layer of depth ``D``
on a rigid base (:class:`outer.substrate.Substrate`, which here carries only the geometry and
the modulus ratio). The film's reference coordinates ``X`` are those of the grown film, top
face ``X2 = 0``, bottom ``X2 = -1``; ``k`` and ``L = 2 pi / k`` are reference (grown-frame)
wavenumber and period, the current period is ``lam L``.

Notes
-----
**Base state.** The film grows by ``G = diag(g, 1)`` and is held at the substrate's length: its
deformation from the original film is ``F = F_e G = diag(1, g)``, so relative to the grown
film (thickness 1, like the original) ``F_e = F G**-1 = diag(lam, 1/lam)``, ``lam = 1/g``: the
homogeneous compression of :mod:`outer.prestress` at the film strain ``eps = 1 - 1/g`` (``g =
1/(1 - eps)``), traction-free on ``X2 = const`` with ``p0 = lam**-2``. The substrate is
unstressed; its reference coordinates ``Y`` coincide with the current ones. Base tractions
vanish on both sides of the interface, so the base state is in equilibrium.

**Frames at the interface.** A film point ``(X1, -1)`` sits at ``x1 = lam X1 = Y1``. A mode
``sin(k X1)`` of the film is ``sin(kappa Y1)`` in the substrate with ``kappa = k / lam``; the
substrate's depth ``D`` is the same in its reference and in the current configuration. The
displacement increment is a current-space vector: ``U^f = U^s`` at the interface. Nominal
tractions are per unit reference length of their own material, and ``dY1 = lam dX1``, so the
balance of forces on an interface segment reads::

    dS^f e2 = lam R dS^s e2                      (film and substrate stresses per own modulus).

**Route 1 (this module): impedance.** The unstressed substrate answers its top displacement
with the traction ``dS^s e2 = K(kappa) U`` of :func:`outer.unstressed.surface_stiffness`
(``K = 2 kappa 1`` for a half-space). The film is one layer of :mod:`outer.modes` at ``lam``
whose bottom face carries the impedance condition ``dS^f e2 = lam R K(k / lam) U``: a 4x4
system per mode (for a half-space ``lam R K = 2 R k``: the length ratio and the wavenumber ratio
cancel). Its rows are the free slab's top rows and ``-dS e2 / k**2 + (lam R K / k) U / k`` at the
bottom, i.e. the rows of :func:`outer.modes.bc_matrix` of the free and of the bonded slab,
with that matrix's scaling and right-hand-side convention. The determinant divided by
``(lam**-2 - 1)**2`` (the film's degenerate basis at ``eps = 0``, :func:`mode_determinant`)
changes sign at each threshold (:mod:`outer.growth_wrinkling`). **Route 2**
(:mod:`outer.growth_modes`, the check): the bilayer by mode matching, :mod:`outer.stack` with
the substrate at stretch ``lam_s -> 1``; the tests compare the two to ``1e-9`` and better, and
the thresholds with a third derivation in the current configuration (a Stroh system
integrated by matrix exponentials, in which ``v`` and the push-forward traction are simply
continuous) to ``1e-10``.

**Dipole row.** The crease lies in the film's material and sees the film's elastic strain:
raising ``g`` adds the uniform increment ``-delta`` (``delta = eps - eps_c``) to the surface
strain as compression does (the grown reference moves only in-plane, which changes the period
at ``O(delta)``), so ``h**2 = alpha delta`` with ``alpha = 1 / (a M)`` as in
:mod:`sulcasym.theory.bifurcation`. A row of surface dipoles of period ``L`` on the film's top
face (each of amplitude 1 in the sense of :mod:`outer.layer`: moment ``m(eps)``,
:func:`outer.layer.moment_per_amplitude`) is the load ``T1(k_n) = m (2/L) k_n``. The surface
strain ``u1,1`` at a source is ``sum_n (2/L) m k_n**2 C11(k_n)`` with ``C11`` the top face's
tangential compliance; the film's half-space compliance ``c11 / k`` is subtracted mode by mode
and its periodic sum added back in closed form (:func:`outer.lattice.regular_lattice_sum`)::

    M(L) = m [ sum_n (2/L) k_n**2 (C11(k_n) - c11 / k_n) + c11 (2/L) (2 pi/L) zeta(-1) ],

the regular surface strain of :func:`outer.layer.regular_surface_strain` (same split, same
amplitude convention: the tests check the formula against it for the compressed bilayer),
evaluated at ``eps = eps_c``. The remainder ``C11 - c11 / k`` decays like
``exp(-2 k)`` (reflection from the film's bottom), so modes up to ``k = 48`` suffice.

Cost: :func:`regular_surface_strains` about 1 ms per period.

Examples
--------
>>> from outer.substrate import Substrate
>>> C = surface_compliance([2.0], 0.2, Substrate(1e4, 3.0))   # a stiff substrate: a bonded film
>>> M = regular_surface_strains(Substrate(0.5), 0.35, [1.0, 2.0])
>>> C.shape, M.shape
((1, 2, 2), (2,))
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .biot import eps_biot
from .errors import ParameterError
from .lattice import regular_lattice_sum
from .layer import halfspace_coefficients, moment_per_amplitude
from .modes import basis_exponents, component_factors
from .substrate import Substrate
from .unstressed import surface_stiffness
from .validate import check_instance, check_periods, check_real, check_strain

__all__ = ["growth_strain", "growth_ratio", "growth_matrix", "mode_determinant",
           "surface_compliance", "regular_strain_from_compliance", "regular_surface_strains",
           "regular_surface_strain"]

_K_MODES = 48.0  # modal remainder of the dipole row ~ exp(-2 k): exp(-96)


@lru_cache(maxsize=1)
def _eps_b() -> float:
    return eps_biot()


def growth_strain(g) -> float:
    """Film strain ``eps = 1 - 1/g`` of the growth ratio ``1 < g < 1 / (1 - eps_B)``."""
    g = check_real(g, "g", lo=1.0, hi=1.0 / (1.0 - _eps_b()), lo_open=True, hi_open=True,
                   reason="a growth whose film strain is below Biot's threshold")
    return 1.0 - 1.0 / g


def growth_ratio(eps) -> float:
    """Growth ratio ``g = 1 / (1 - eps)`` of the film strain ``0 < eps < 1``."""
    return 1.0 / (1.0 - check_strain(eps, allow_beyond_biot=True))


def _substrate(substrate) -> Substrate:
    return check_instance(substrate, "substrate", Substrate)


def _wavenumbers(k) -> np.ndarray:
    k = np.atleast_1d(np.asarray(k, dtype=float))
    if not np.all(np.isfinite(k) & (k > 0)):
        raise ParameterError("wavenumbers k must be finite numbers > 0", parameter="k")
    return k


def _pairs(k, eps) -> tuple[np.ndarray, np.ndarray]:
    """``(k, lam)`` as flat arrays of equal length (broadcast), ``0 < eps < 1`` checked."""
    k, eps = np.broadcast_arrays(_wavenumbers(k), np.asarray(eps, dtype=float))
    if not np.all(np.isfinite(eps) & (eps > 0) & (eps < 1)):
        raise ParameterError("strains eps must satisfy 0 < eps < 1", parameter="eps")
    return np.ascontiguousarray(k.ravel()), 1.0 - eps.ravel()


def _matrix(k: np.ndarray, lam: np.ndarray, substrate: Substrate) -> np.ndarray:
    """The 4x4 impedance systems (see the module notes), ``k``, ``lam`` flat and equal-sized.

    The rows are those of :func:`outer.modes.bc_matrix` (free top face; bottom: the free
    slab's traction rows plus ``lam R K / k`` times the bonded slab's displacement rows),
    assembled from one evaluation of the component factors.
    """
    m = basis_exponents(k, lam)  # (N, 4)
    comp = component_factors(k[:, None], m, lam[:, None])
    kk = k[:, None]
    top = np.exp(-np.abs(m) * np.array([0.0, 0.0, 1.0, 1.0]))  # phi at X2 = 0
    bot = np.exp(-np.abs(m) * np.array([1.0, 1.0, 0.0, 0.0]))  # phi at X2 = -1
    M = np.empty(k.shape + (4, 4))
    M[:, 0] = comp["t1"] / kk**2 * top
    M[:, 1] = comp["t2"] / kk**2 * top
    Z = surface_stiffness(k / lam, substrate.depth)  # substrate frame: kappa = k / lam
    Z *= (lam * substrate.modulus / k)[:, None, None]  # lam R K / k
    u = np.stack([comp["u1"] / kk * bot, comp["u2"] / kk * bot], axis=1)  # (U1, U2) / k
    M[:, 2] = -comp["t1"] / kk**2 * bot
    M[:, 3] = -comp["t2"] / kk**2 * bot
    M[:, 2:4] += Z @ u  # (-dS e2 + lam R K U) / k**2
    return M


def growth_matrix(k, eps, substrate: Substrate) -> np.ndarray:
    """Boundary-value matrix of the grown film on the unstressed substrate, even family.

    Parameters
    ----------
    k
        Reference wavenumbers of the grown film (any shape, ``> 0``).
    eps
        Film strains ``1 - 1/g``, broadcast against ``k``, ``0 < eps < 1``.
    substrate
        Modulus ratio and depth (:class:`outer.substrate.Substrate`).

    Returns
    -------
    numpy.ndarray
        Shape ``(N, 4, 4)`` over the broadcast pairs (flattened): unknowns the film's four
        basis amplitudes (:mod:`outer.modes`), rows the top face's tractions and the bottom
        face's impedance condition; a top load ``(T1, T2)`` enters rows 0, 1 as ``T / k**2``.
    """
    k, lam = _pairs(k, eps)
    return _matrix(k, lam, _substrate(substrate))


def _determinant(k: np.ndarray, lam: np.ndarray, substrate: Substrate) -> np.ndarray:
    return np.linalg.det(_matrix(k, lam, substrate)) / (lam**-2 - 1.0) ** 2


def mode_determinant(k, eps, substrate: Substrate) -> np.ndarray:
    """Scaled determinant of :func:`growth_matrix`, zero where mode ``k`` is at a threshold.

    Divided by ``(lam**-2 - 1)**2``, so it has a finite nonzero limit at ``eps -> 0`` and
    changes sign at each simple threshold. Shape: the broadcast shape of ``k`` and ``eps``.
    """
    kb, eb = np.broadcast_arrays(_wavenumbers(k), np.asarray(eps, dtype=float))
    kf, lam = _pairs(kb, eb)
    return _determinant(kf, lam, _substrate(substrate)).reshape(kb.shape)


def surface_compliance(k, eps, substrate: Substrate) -> np.ndarray:
    """Top-face compliance ``U = C T`` of the grown film on its substrate, ``k.shape + (2, 2)``.

    ``(U1, U2)``, ``(T1, T2)``: the ``(sin, cos)`` coefficients of the displacement and of the
    nominal traction ``dS . e2`` (per unit grown-film length) of the top face; ``eps`` a
    single strain ``0 < eps < eps_B``.
    """
    eps = check_strain(eps)
    kb = _wavenumbers(k)
    kf, lam = _pairs(kb, eps)
    M = _matrix(kf, lam, _substrate(substrate))
    rhs = np.zeros((kf.size, 4, 2))
    rhs[:, 0, 0] = rhs[:, 1, 1] = 1.0 / kf**2
    c = np.linalg.solve(M, rhs)
    m = basis_exponents(kf, lam)
    comp = component_factors(kf[:, None], m, lam[:, None])
    phi = np.exp(-np.abs(m) * np.array([0.0, 0.0, 1.0, 1.0]))  # at X2 = 0
    U = np.stack([np.einsum("kj,kjl->kl", comp[n] * phi, c) for n in ("u1", "u2")], axis=1)
    return U.reshape(kb.shape + (2, 2))


def regular_strain_from_compliance(c11, eps: float, Ls) -> np.ndarray:
    """Regular surface strain ``M(L)`` of a row of unit dipoles from the top face's
    tangential compliance (the formula of the module notes), for every period in ``Ls``.

    Parameters
    ----------
    c11
        ``c11(k) -> C11(k)``: the top face's ``U1`` per unit ``T1`` at the reference
        wavenumbers ``k`` (1-d array), for a top layer of unit thickness and modulus in the
        compressed state ``eps`` (so that its half-space part is the film's).
    eps
        The film strain, ``0 < eps < eps_B``.
    Ls
        A sequence of reference periods, each ``1e-3 <= L <= 1e3`` (finite: isolated sources
        are not offered here).

    Returns
    -------
    numpy.ndarray
        ``M(L)`` per period.
    """
    eps = check_strain(eps)
    Ls = check_periods(Ls)
    lam = 1.0 - eps
    ks = [2 * np.pi * np.arange(1, int(math.ceil(_K_MODES * L / (2 * np.pi))) + 1) / L for L in Ls]
    k = np.concatenate(ks)
    weight = np.concatenate([np.full(kk.size, 2.0 / L) for kk, L in zip(ks, Ls)])
    owner = np.repeat(np.arange(len(Ls)), [kk.size for kk in ks])
    m = basis_exponents(np.array(1.0), lam)[:2]
    c_hs = float(np.sum(halfspace_coefficients(lam, "dipole")
                        * component_factors(1.0, m, lam)["u1"]))  # half-space C11 = c_hs / k
    modal = np.bincount(owner, weights=weight * k**2 * (np.asarray(c11(k)) - c_hs / k),
                        minlength=len(Ls))
    lattice = np.array([regular_lattice_sum(1, "cos", L) for L in Ls])
    return moment_per_amplitude(eps) * (modal + c_hs * lattice)


def regular_surface_strains(substrate: Substrate, eps: float, Ls) -> np.ndarray:
    """Regular surface strain ``u1,1`` at a periodic row of unit dipoles on the grown film's
    top face, for every reference period in ``Ls`` (one batched modal solve).

    The growth counterpart of :func:`outer.layer.regular_surface_strains`: ``alpha(L) = 1 / (a
    M(L))`` at ``eps = eps_c``. No stability check (the caller refuses periods that have
    wrinkled: :func:`outer.growth_wrinkling.wrinkling_strain`).
    """
    s = _substrate(substrate)
    return regular_strain_from_compliance(lambda k: surface_compliance(k, eps, s)[:, 0, 0],
                                          eps, Ls)


def regular_surface_strain(substrate: Substrate, eps: float, L: float) -> float:
    """:func:`regular_surface_strains` of one period ``L``."""
    return float(regular_surface_strains(substrate, eps, [L])[0])

"""The outer region's cubic energy: the finite part of ``-int q det grad U`` per sulcus.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; ``U`` is the
field of unit dipoles (amplitudes as in :mod:`outer.layer`), so a pattern of dipoles ``a h**2``
has the cubic energy ``(a h**2)**3 J`` per sulcus, in units of ``mu H**2``.

Notes
-----
**Why this integral.** In 2D the incompressible neo-Hookean Lagrangian ``|F|**2/2 - (p0 +
q)(det F - 1)`` about ``A(eps)`` has one cubic term, ``-q det grad u`` (``det(A + grad u) = 1 +
cof A : grad u + det grad u``). The energy is stationary in the fields, so the first-order
(linear) fields give it to third order in their amplitude: for a pattern of dipoles ``a h**2``
the outer energy per sulcus gains ``(a h**2)**3 J`` beyond the dipoles' quadratic interaction,
an ``h**6`` energy, i.e. an ``h**4`` term in the threshold strain (:mod:`sulcasym.theory.next_order`,
"Beyond kappa").

**The finite part.** Near its sulcus ``U = F + R``, ``F`` the half-space dipole
(:func:`outer.halfspace.homogeneous_solution` of degree -1) and ``R`` regular with Taylor parts
``T_n = c_n F_n`` (one symmetric traction-free solution per degree). With the symmetric
trilinear form ``T(a, b, c)`` of the cubic (:func:`trilinear`), the pieces of ``T(U, U, U)``
that are not integrable at the sulcus (integrand ``~ r**p``, ``dA = r dr dtheta``; ``p <= -2``)
are ``T(F, F, F)`` (``p = -6``), ``3 T(F, F, T_n)`` (``p = n - 5``, ``n = 1, 2, 3``) and ``3 T(F,
T_1, T_1)`` (``p = -2``). They belong to the inner problem, which resolves the sulcus' core; the
outer energy is their Hadamard finite part, ``FP int_0^rho0 r**(p + 1) dr = rho0**(p + 2)/(p +
2)`` and, for ``p = -2``, ``ln rho0`` (the logarithm referred to unit length: the inner side
carries ``ln(1/h)``). Two of the angular integrals vanish: ``T(F, F, F)``'s and ``T(F, T_1,
T_1)``'s (the latter is linear in ``F`` with the divergence-free stress of a uniform strain
twice, a boundary term; both are tested). The one logarithm left is the degree-3 field's,
``-c_3 I`` (:func:`inner.sulcus.far_field_response.degree3_angular_integral`).

**Quadrature.** The sulcus sits at a corner of the region (the cell is mirror-symmetric about
it, so the half ``X1 >= 0`` is integrated and doubled): polar Gauss-Legendre rules about the
corner, split at the ray through the far corner, with the radial panels broken at ``rho0``.
Inside ``rho0`` the integrand is evaluated from the Taylor series of ``R`` (fitted on the
circle ``r = rho0``, degree <= 14), with the singular pieces removed term by term, so that no
``r**-6`` cancellation happens in floating point; outside it the spectral field is used. The
result does not depend on ``rho0`` (a test: 1e-6 relative).
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError
from .halfspace import homogeneous_solution
from .layer import field, source_field
from .pattern import Pattern

__all__ = ["trilinear", "singular_pieces", "taylor_coefficients", "finite_part_energy",
           "pattern_taylor_coefficients", "pattern_cubic_energy"]

#: Degree of the Taylor series of the regular field inside ``rho0``.
TAYLOR_DEGREE = 14


def _mixed(A, B):
    """The mixed part of ``det(A + B)``: ``M(A, B) = A11 B22 + A22 B11 - A12 B21 - A21 B12``."""
    return A[0, 0] * B[1, 1] + A[1, 1] * B[0, 0] - A[0, 1] * B[1, 0] - A[1, 0] * B[0, 1]


def trilinear(a, b, c) -> np.ndarray:
    """``T(a, b, c)`` with ``T(u, u, u) = -q det grad u``; each argument is ``(grad, q)``."""
    return -(a[1] * _mixed(b[0], c[0]) + b[1] * _mixed(a[0], c[0]) + c[1] * _mixed(a[0], b[0])) / 6.0


def _hs(degree: int, X, eps: float, coef: float = 1.0):
    f = homogeneous_solution(degree, X, eps)
    return coef * f.grad, coef * f.q


def singular_pieces(X, c, eps: float) -> dict[int, np.ndarray]:
    """The non-integrable pieces of ``T(U, U, U)`` at the points ``X`` (module notes), keyed by
    the power ``p`` of ``r``; ``c[n]`` is the Taylor coefficient of degree ``n`` of ``R``."""
    F = _hs(-1, X, eps)
    T = {n: _hs(n, X, eps, c[n]) for n in (1, 2, 3)}
    out = {-6: trilinear(F, F, F)}
    for n in (1, 2, 3):
        out[n - 5] = 3.0 * trilinear(F, F, T[n])
    out[-2] = out[-2] + 3.0 * trilinear(F, T[1], T[1])
    return out


def _remainder(X, c, eps: float) -> np.ndarray:
    """``T(F + R, F + R, F + R)`` minus :func:`singular_pieces`, with ``R`` its Taylor series."""
    F = _hs(-1, X, eps)
    Tn = [_hs(n, X, eps, c[n]) for n in range(1, len(c))]
    R = (sum(t[0] for t in Tn), sum(t[1] for t in Tn))
    high = (sum(t[0] for t in Tn[3:]), sum(t[1] for t in Tn[3:]))  # degrees >= 4
    return 3.0 * trilinear(F, F, high) + 3.0 * trilinear(F, R, R) - 3.0 * trilinear(F, Tn[0], Tn[0]) + trilinear(R, R, R)


def taylor_coefficients(regular_u, eps: float, radius: float, degree: int = TAYLOR_DEGREE,
                        n_points: int = 120) -> np.ndarray:
    """``c_0 .. c_degree`` of the regular field ``R = sum c_n F_n`` at the origin, by least
    squares on the half circle ``r = radius``; ``regular_u(X)`` returns ``R``'s displacement."""
    th = np.linspace(-np.pi + 1e-3, -1e-3, n_points)
    X = radius * np.stack([np.cos(th), np.sin(th)])
    A = np.stack([homogeneous_solution(n, X, eps).u.ravel() for n in range(degree + 1)], axis=1)
    c, *_ = np.linalg.lstsq(A, np.asarray(regular_u(X)).ravel(), rcond=None)
    return c


def _gauss(n: int, a: float, b: float):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def finite_part_energy(total, c, eps: float, width: float, depth: float, rho0: float,
                       n_theta: int = 24, n_r: int = 16) -> float:
    """``FP int -q det grad U dA`` over ``[-width, width] x [-depth, 0]`` with the sulcus at the
    origin (module notes). ``total(X)`` returns ``(grad U, q)``; ``c`` the Taylor coefficients of
    ``R`` at the origin (:func:`taylor_coefficients`), valid for ``r <= rho0 < min(width,
    depth)``. ``U`` must be mirror-symmetric about ``X1 = 0``."""
    if not 0.0 < rho0 < min(width, depth):
        raise ParameterError(f"rho0 = {rho0} must lie in (0, min(width, depth) = {min(width, depth)})")
    corner = -np.arctan2(depth, width)
    inner_x, inner_w, outer_x, outer_w = [], [], [], []  # points and weights (r dr dtheta)
    for t0, t1 in ((-0.5 * np.pi, corner), (corner, 0.0)):
        th, wth = _gauss(n_theta, t0, t1)
        for ti, wi in zip(th, wth):
            rmax = width / np.cos(ti) if ti > corner else depth / abs(np.sin(ti))
            edges = [0.0, rho0, *np.geomspace(rho0, rmax, 4)[1:]]
            for k, (ra, rb) in enumerate(zip(edges[:-1], edges[1:])):
                r, wr = _gauss(n_r, ra, rb)
                (inner_x if k == 0 else outer_x).append(np.stack([r * np.cos(ti), r * np.sin(ti)]))
                (inner_w if k == 0 else outer_w).append(wi * wr * r)
    # one evaluation each: the spectral field's modes are solved once for all outer points
    total_int = float(np.sum(np.concatenate(inner_w) * _remainder(np.concatenate(inner_x, axis=1), c, eps)))
    G, q = total(np.concatenate(outer_x, axis=1))
    total_int += float(np.sum(np.concatenate(outer_w) * -q * (G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0])))
    th, wth = _gauss(4 * n_theta, -0.5 * np.pi, 0.0)
    pieces = singular_pieces(np.stack([np.cos(th), np.sin(th)]), c, eps)
    fp = 0.0
    for p, vals in pieces.items():
        Ip = float(np.sum(wth * vals))
        fp += Ip * (np.log(rho0) if p == -2 else rho0 ** (p + 2) / (p + 2))
    return 2.0 * (total_int + fp)


def _cell_region(pattern: Pattern) -> tuple[float, float]:
    """``(width, depth)`` of one sulcus' region: half its cell, and the thickness or, when the
    bottom face carries the other sulci, half of it."""
    return 0.5 * pattern.L, (0.5 if pattern.faces == "both" else 1.0)


def _regular_u(pattern: Pattern, eps: float):
    slab, sources, L = pattern.slab, pattern.sources(), pattern.L

    def regular_u(X):
        return sum(source_field(X, s, slab, eps, L, singular=(i != 0)).u for i, s in enumerate(sources))

    return regular_u


def pattern_taylor_coefficients(pattern: Pattern, eps: float, rho0_fraction: float = 0.25,
                                degree: int = TAYLOR_DEGREE) -> np.ndarray:
    """``c_0 .. c_degree`` of the regular field of ``pattern``'s unit dipoles at sulcus 0
    (:func:`taylor_coefficients` on the circle ``rho0 = rho0_fraction * min(L/2, depth)``, as
    :func:`pattern_cubic_energy` uses them). ``a c_3`` and ``a c_4`` are the degree-3 and
    degree-4 amplitudes of :mod:`sulcasym.theory.next_order` (``S_3``, ``S_4``)."""
    width, depth = _cell_region(pattern)
    return taylor_coefficients(_regular_u(pattern, eps), eps, rho0_fraction * min(width, depth), degree)


def pattern_cubic_energy(pattern: Pattern, eps: float, n_theta: int = 24, n_r: int = 16,
                         rho0_fraction: float = 0.25, coefficients=None) -> float:
    """``J``: the outer cubic energy per sulcus of ``pattern``'s unit dipoles (module notes).

    The region of one sulcus is its cell ``[-L/2, L/2] x [-H, 0]``, or its top half when the
    bottom face carries the other sulci (``faces = 'both'``: the glide ``X1 -> X1 + L/2``, ``X2
    -> -H - X2`` maps the two halves and the integrand onto each other). ``rho0 =
    rho0_fraction * min(L/2, depth)``. ``coefficients``: the Taylor coefficients of
    :func:`pattern_taylor_coefficients` at the same ``rho0_fraction``, if the caller has them."""
    width, depth = _cell_region(pattern)
    rho0 = rho0_fraction * min(width, depth)
    sources = pattern.sources()

    def total(X):
        f = field(X, sources, pattern.slab, eps, pattern.L)
        return f.grad, f["q"]

    c = pattern_taylor_coefficients(pattern, eps, rho0_fraction) if coefficients is None else coefficients
    return finite_part_energy(total, c, eps, width, depth, rho0, n_theta, n_r)

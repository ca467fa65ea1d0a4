"""Homogeneous traction-free solutions of the incremental half-space problem about ``A(eps)``.

Scaling: reference coordinates ``X`` of the uniformly compressed state, lengths arbitrary (the
fields are homogeneous), stresses by the shear modulus. The material is ``X2 < 0`` with the
traction-free face ``X2 = 0``; ``lam = 1 - eps``, ``p0 = lam**-2``, ``0 < eps < eps_B``.
Points are arrays ``X`` of shape ``(2, ...)``; fields are returned with shapes ``u (2, ...)``,
``grad (2, 2, ...)`` (``grad[i, j] = du_i/dX_j``), ``q (...)``.

Notes
-----
**Stream function.** ``u1 = lam psi_,2``, ``u2 = -psi_,1 / lam`` satisfies the constraint
``u1,1/lam + lam u2,2 = 0`` identically (and every admissible field in the half-plane has such a
``psi``). Equilibrium reads ``Lap u1 = q,1/lam``, ``Lap u2 = lam q,2`` (see
:mod:`outer.incremental`); eliminating ``q`` gives (:func:`derive_stream_function_operator`)

    Lap (d11 + lam**4 d22) psi = 0,

so ``psi = psi_a + psi_b`` with ``psi_a`` harmonic in ``(X1, X2)`` (then ``q`` is constant) and
``psi_b`` harmonic in ``(X1, X2/lam**2)``, for which ``q = lam**2 (1 - lam**-4) psi_b,12``.
Write ``w = i z = -X2 + i X1`` and ``w_b = -X2/lam**2 + i X1`` (``Re w > 0`` in the material).
``psi = Im f(w)`` with ``f`` real on the real axis is odd in ``X1``, i.e. gives the
**mirror-symmetric** fields (``u1`` odd, ``u2`` even in ``X1``); ``Re f`` gives the antisymmetric
ones. Derivatives are ``d1^a d2^b Im f(w_c) = Im(i**a (-c)**b f^(a+b)(w_c))``, ``c = 1`` or
``lam**-2``.

**Surface tractions.** On ``X2 = 0`` both ``w`` and ``w_b`` equal ``i X1``. For
``psi = alpha Im f(w) + beta Im f(w_b)`` (``t = dS . e2``):

    t1 = Im f''(i X1) [alpha (lam + lam**-3) + 2 beta lam**-3],
    t2 = Re f''(i X1) [2 alpha / lam + beta (lam + lam**-3)].

**Degree ``m`` (``u(sX) = s**m u(X)``), ``n = m + 1``.** For integer ``n`` take
``f = w**n`` (``n != 0``) or ``f = Log w`` (``n = 0``; its imaginary part ``arg(iz)`` has its cut
on the positive ``X2`` axis, outside the material). ``f''(i X1)`` is real for even ``n`` and
imaginary for odd ``n``, so exactly one of ``t1, t2`` vanishes by parity and the other gives one
condition on ``(alpha, beta)``:

- ``n`` even (``m`` odd, incl. the dipole ``m = -1``): ``(alpha, beta) ~ (1 + lam**4, -2 lam**2)``;
- ``n`` odd (``m`` even, incl. the quadrupole ``m = -2``): ``(alpha, beta) ~ (2, -(1 + lam**4))``;
- ``m = 0``: ``psi = X1``, the translation ``u = e2``;
- ``m = 1``: ``psi = X1 X2`` is harmonic in both variables (``q`` is then a free constant):
  the uniform-compression increment ``u = (lam**2 X1, -X2)``, ``q = -2/lam``.

Every degree is normalised by ``u(0, -1) = e2`` (``u2(0, -1)`` never vanishes for
``0 < lam < 1``; the scale factor is ``O(1/(1 - lam**2))``, so near ``eps = 0`` expect a relative
round-off of ``~1e-16/eps``; the normalised fields have a finite isotropic limit).

**Uniqueness.** For an integer degree, the general (not necessarily symmetric) solution has
``psi`` in the 4-dimensional span of ``Im/Re f(w)``, ``Im/Re f(w_b)`` (for ``n = 0`` these are
``arg`` and ``log|.|`` in both variables: ``psi`` may grow like ``log r``; a constant ``q`` is
homogeneous only for ``m = 1``). The two half-lines ``X1 > 0`` and ``X1 < 0`` give the same two
conditions, so 2 traction-free solutions remain: one symmetric, one antisymmetric (for
``m = -1``: the tangential force dipole and the surface couple). Degrees 0 and 1 are degenerate
(``f(w)`` and ``f(w_b)`` coincide up to scale) but the count is again 1 + 1: the two translations;
the compression increment and the rigid rotation of the prestressed state.
:func:`traction_free_dimension` counts all this numerically (tests: degrees -3 to 5). For
non-integer ``n`` the traces on the two half-lines differ by the phase ``exp(i pi n)`` and the
conditions force (complex) ``alpha = beta = 0`` unless the map
``(alpha, beta) -> (t1, t2)`` above is singular, which happens exactly at ``lam**3 + lam**2 + lam
= 1``, Biot's threshold.

**Fourier view.** Decaying modes ``psi = exp(i k X1 + mu X2)`` with ``mu = |k|`` and
``mu = |k|/lam**2`` (:func:`surface_mode_matrix`, :func:`surface_compliance`). With
``z = lam**2`` and Biot's cubic ``c(z) = z**3 + z**2 + 3 z - 1``, the surface compliance
``u_hat(k, 0) = H(k) t_hat(k)`` is::

    H = [[z**2 (1+z), i s z (z-1)], [i s z (1-z), z (1+z)]] / (|k| c(z)),    s = sign k.

**Closed forms** (``r**2 = X1**2 + X2**2``, ``rb**2 = X1**2 + X2**2/lam**4``)::

    f1/r:  u = g (lam**2 X1, X2),   g = 1/r**2 - 2 X2**2/(lam**4 r**2 rb**2)
           (isotropic limit: u = cos(2 theta) e_r / r),
           q  = 2 (X1**2 - X2**2/lam**4) / (lam rb**4);
    on the surface u1 = lam**2/X1 and u2 = pi (1 - z)/(1 + z) delta(X1);

    f2/r**2, with D = (1 - lam**4)(2 + lam**4):
           u1 = (2 lam**2 X1 X2 / D) (2/r**4 - (1 + lam**4)/(lam**4 rb**4)),
           u2 = (2 (X2**2 - X1**2)/r**4 - (1 + lam**4)(X2**2/lam**4 - X1**2)/rb**4) / D,
           q  = -2 (1 + lam**4) X2 (3 X1**2 - X2**2/lam**4) / (lam**5 (2 + lam**4) rb**6).

``f1/r`` is the response to the tangential surface force dipole ``t1 = -P delta'(X1)``
(forces ``+F`` at ``X1 = d/2`` and ``-F`` at ``-d/2``, ``P = F d > 0``: the surface is pulled
apart) with ``P = pi c(z) / (z (1 + z))`` (:func:`dipole_moment_per_amplitude`; ``2 pi`` in the
isotropic limit, zero at Biot). ``f2/r**2`` (``alpha, beta ~ 2, -(1 + lam**4)``, ``f = 1/w``) is
the response to the normal load ``t2 = -Q delta''(X1)`` with ``Q = P / (2 + z**2)``
(:func:`quadrupole_moment_per_amplitude`); its surface trace is ``u2 = -1/((2 + z**2) X1**2)``.
Both moments agree with :func:`outer.layer.moment_per_amplitude` (same sign conventions).

**Reading a moment off a field.** Betti reciprocity (the moduli have the major symmetry) on the
half-disc ``|X| < R`` with a regular traction-free solution ``v`` gives, for the field ``u`` of a
surface load ``t``, ``int t . v dX1 = -int_{|X| = R} (t[u] . v - t[v] . u) ds`` (radial normal).
With ``v`` the degree-1 field (``v1 = lam**2 X1`` on the face) this is ``lam**2 P``; with the
degree-2 field it is ``-Q v2,11(0)``. The naive first moment ``-int X1 t1[u] ds`` is *not* ``P``
(it is ``P/4`` in the isotropic limit, and differs in sign at ``eps = 0.354``): the test field
``X1 e1`` is not incompressible and the degree -2 stress carries a concentrated part at the
origin that it does not see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .incremental import face_traction
from .prestress import HomogeneousState

__all__ = [
    "HalfSpaceField",
    "degree3_coupling",
    "derive_stream_function_operator",
    "dipole_field",
    "dipole_moment_per_amplitude",
    "homogeneous_basis",
    "homogeneous_solution",
    "quadrupole_field",
    "quadrupole_moment_per_amplitude",
    "regular_basis",
    "regular_solutions",
    "surface_compliance",
    "surface_mode_matrix",
    "traction_free_dimension",
]


@dataclass(frozen=True)
class HalfSpaceField:
    """A solution of the incremental half-space equations evaluated at points.

    Attributes
    ----------
    degree
        Homogeneity degree ``m``: ``u(sX) = s**m u(X)``.
    eps
        Nominal compressive strain of the base state.
    u
        Displacement increment, shape ``(2, ...)``.
    grad
        ``grad[i, j] = du_i/dX_j``, shape ``(2, 2, ...)``.
    q
        Pressure increment, shape ``(...)``.
    """

    degree: int
    eps: float
    u: np.ndarray
    grad: np.ndarray
    q: np.ndarray


def _analytic_derivative(n: int, order: int, w: np.ndarray) -> np.ndarray:
    """``f^(order)(w)`` for ``f = w**n`` (``n != 0``) or ``f = Log w`` (``n = 0``), order >= 1."""
    if n == 0:
        return (-1) ** (order - 1) * math.factorial(order - 1) * w ** (-order)
    coeff = math.prod(n - j for j in range(order))
    return coeff * w ** (n - order) if coeff != 0 else np.zeros_like(w)


def _psi_derivative(n: int, c: float, X: np.ndarray, a: int, b: int, real: bool) -> np.ndarray:
    """``d1^a d2^b`` of ``Im f(w_c)`` (or ``Re f(w_c)`` if ``real``), ``w_c = -c X2 + i X1``."""
    w = -c * X[1] + 1j * X[0]
    value = (1j) ** a * (-c) ** b * _analytic_derivative(n, a + b, w)
    return value.real if real else value.imag


def _stream_field(
    degree: int, X: np.ndarray, lam: float, alpha: float, beta: float, real: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``u, grad, q`` of ``psi = alpha Im f(w) + beta Im f(w_b)`` (``Re`` if ``real``)."""
    n = degree + 1
    cb = lam**-2

    def d(a: int, b: int) -> np.ndarray:
        return alpha * _psi_derivative(n, 1.0, X, a, b, real) + beta * _psi_derivative(
            n, cb, X, a, b, real
        )

    u = np.stack([lam * d(0, 1), -d(1, 0) / lam])
    grad = np.stack(
        [np.stack([lam * d(1, 1), lam * d(0, 2)]), np.stack([-d(2, 0) / lam, -d(1, 1) / lam])]
    )
    q = lam**2 * (1 - lam**-4) * beta * _psi_derivative(n, cb, X, 1, 1, real)
    return u, grad, q


def _symmetric_coefficients(degree: int, lam: float) -> tuple[float, float]:
    """Traction-free ``(alpha, beta)`` of the symmetric degree, normalised ``u(0, -1) = e2``."""
    if (degree + 1) % 2 == 0:
        alpha, beta = 1 + lam**4, -2 * lam**2
    else:
        alpha, beta = 2.0, -(1 + lam**4)
    u, _, _ = _stream_field(degree, np.array([0.0, -1.0]), lam, alpha, beta)
    return alpha / u[1], beta / u[1]


def _points(X: np.ndarray) -> np.ndarray:
    X = np.asarray(X, dtype=float)
    if X.ndim == 0 or X.shape[0] != 2:
        raise ParameterError(f"X must have shape (2, ...), got {X.shape}")
    return X


def _check_degree(degree: int) -> int:
    if isinstance(degree, bool) or int(degree) != degree:
        raise ParameterError(f"degree must be an integer, got {degree!r}")
    return int(degree)


def homogeneous_solution(degree: int, X: np.ndarray, eps: float) -> HalfSpaceField:
    """The mirror-symmetric traction-free homogeneous solution of a given degree.

    Parameters
    ----------
    degree
        Any integer ``m``: ``-1`` is the dipole ``f1/r``, ``-2`` the quadrupole ``f2/r**2``,
        ``m >= 0`` the regular (polynomial) families. Each degree has exactly one such solution
        up to scale (see the module notes).
    X
        Reference points, shape ``(2, ...)``, ``X2 <= 0``, not the origin when ``degree < 0``.
    eps
        Nominal compressive strain, ``0 < eps < eps_B``.

    Returns
    -------
    HalfSpaceField
        Normalised so that ``u(0, -1) = e2``.

    Examples
    --------
    >>> import numpy as np
    >>> f = homogeneous_solution(-1, np.array([0.0, -1.0]), 0.3)
    >>> [round(float(v), 12) for v in f.u]
    [0.0, 1.0]
    """
    degree = _check_degree(degree)
    lam = HomogeneousState(eps).lam
    X = _points(X)
    if degree == 0:
        u = np.stack([np.zeros(X.shape[1:]), np.ones(X.shape[1:])])
        return HalfSpaceField(0, eps, u, np.zeros((2,) + X.shape), np.zeros(X.shape[1:]))
    if degree == 1:
        u = np.stack([lam**2 * X[0], -X[1]])
        grad = np.zeros((2,) + X.shape)
        grad[0, 0], grad[1, 1] = lam**2, -1.0
        return HalfSpaceField(1, eps, u, grad, np.full(X.shape[1:], -2.0 / lam))
    alpha, beta = _symmetric_coefficients(degree, lam)
    u, grad, q = _stream_field(degree, X, lam, alpha, beta)
    return HalfSpaceField(degree, eps, u, grad, q)


def dipole_field(X: np.ndarray, eps: float) -> HalfSpaceField:
    """The dipole ``f1(theta)/r``: :func:`homogeneous_solution` of degree -1, ``u(0, -1) = e2``."""
    return homogeneous_solution(-1, X, eps)


def quadrupole_field(X: np.ndarray, eps: float) -> HalfSpaceField:
    """The quadrupole ``f2(theta)/r**2`` (degree -2), ``u(0, -1) = e2``."""
    return homogeneous_solution(-2, X, eps)


def regular_solutions(degree: int, X: np.ndarray, eps: float) -> list[HalfSpaceField]:
    """All symmetric traction-free polynomial solutions of one degree ``>= 0`` (always one)."""
    degree = _check_degree(degree)
    if degree < 0:
        raise ParameterError(f"regular solutions have degree >= 0, got degree = {degree}")
    return [homogeneous_solution(degree, X, eps)]


def regular_basis(max_degree: int, X: np.ndarray, eps: float) -> list[HalfSpaceField]:
    """The regular symmetric traction-free fields of degrees ``0, 1, ..., max_degree``."""
    return [homogeneous_solution(m, X, eps) for m in range(_check_degree(max_degree) + 1)]


def homogeneous_basis(
    degree: int, X: np.ndarray, eps: float, symmetric: bool = True
) -> list[HalfSpaceField]:
    """A basis of all homogeneous solutions of the field equations of one degree.

    Not necessarily traction-free: this is the space in which the traction-free conditions are
    imposed. ``symmetric=False`` adds the antisymmetric (``u1`` even) fields. A constant pressure
    is included for ``degree = 1`` only (the only degree where it is homogeneous).
    """
    degree = _check_degree(degree)
    lam = HomogeneousState(eps).lam
    X = _points(X)
    parts = [False] if symmetric else [False, True]
    zero_u = (np.zeros((2,) + X.shape[1:]), np.zeros((2, 2) + X.shape[1:]))
    basis = []
    for real in parts:
        families = [(1.0, 0.0), (0.0, 1.0)]
        if degree in (0, 1):  # f(w) and f(w_b) coincide up to scale (X1, X2, X1 X2)
            families = [(1.0, 0.0)] if (degree == 0 or not real) else families
        for alpha, beta in families:
            u, grad, q = _stream_field(degree, X, lam, alpha, beta, real)
            basis.append(HalfSpaceField(degree, eps, u, grad, q))
    if degree == 1:
        basis.append(HalfSpaceField(1, eps, *zero_u, np.ones(X.shape[1:])))
    return basis


def traction_free_dimension(degree: int, eps: float, symmetric: bool = True) -> int:
    """Numerical dimension of the traction-free subspace of :func:`homogeneous_basis`.

    The traction ``dS . e2`` of every basis field is sampled on ``X2 = 0`` at
    ``X1 = +-1, +-2, +-3``; the null space of that matrix (relative singular-value threshold
    ``1e-9``, columns scaled to unit norm) is counted. The basis itself is checked to be
    linearly independent at interior points, so the count is the dimension of the solution space.
    """
    surface = np.array([[-3.0, -2.0, -1.0, 1.0, 2.0, 3.0], np.zeros(6)])
    angles = np.linspace(-0.95 * np.pi, -0.05 * np.pi, 9)
    interior = np.stack([np.cos(angles), np.sin(angles)])
    fields = homogeneous_basis(degree, interior, eps, symmetric)
    values = np.array([np.concatenate([f.u.ravel(), f.q.ravel()]) for f in fields]).T
    if np.linalg.matrix_rank(values / np.linalg.norm(values, axis=0), tol=1e-9) < len(fields):
        raise ParameterError(f"homogeneous basis of degree {degree} is degenerate at eps = {eps}")
    rows = [
        face_traction(f.grad, f.q, eps, [0.0, 1.0]).ravel()
        for f in homogeneous_basis(degree, surface, eps, symmetric)
    ]
    T = np.array(rows).T
    scale = np.linalg.norm(T, axis=0)
    T = T / np.where(scale > 0, scale, 1.0)
    sv = np.linalg.svd(T, compute_uv=False)
    return len(fields) - int(np.sum(sv > 1e-9 * max(1.0, sv.max(initial=0.0))))


def degree3_coupling(eps: float) -> float:
    """``u1,111`` of the degree-3 solution ``F_3`` at the origin, ``6 f`` with ``u1 = f X1**3``
    on the face (``F_3`` is a homogeneous cubic, so ``f = u1(1, 0)``); a regular field's
    degree-3 amplitude, in units of ``F_3``, is its ``u1,111`` at the sulcus over this."""
    return 6.0 * float(homogeneous_solution(3, np.array([1.0, 0.0]), eps).u[0])


def dipole_moment_per_amplitude(eps: float) -> float:
    """Moment ``P`` of the tangential surface force dipole whose field is exactly ``f1/r``.

    Sign convention: the load is the applied traction ``t1 = dS12 = -P delta'(X1)`` on
    ``X2 = 0`` (forces ``+F e1`` at ``X1 = d/2`` and ``-F e1`` at ``-d/2``, ``P = F d``;
    ``P > 0`` pulls the surface apart). ``P = pi c(z) / (z (1 + z))``, ``z = lam**2``,
    ``c(z) = z**3 + z**2 + 3 z - 1``, from ``u1(X1, 0) = lam**2 / X1`` and the compliance
    ``H11`` (module notes). A field ``a f1/r`` therefore has moment ``a P``.
    """
    z = HomogeneousState(eps).lam ** 2
    return math.pi * (z**3 + z**2 + 3 * z - 1) / (z * (1 + z))


def quadrupole_moment_per_amplitude(eps: float) -> float:
    """Strength ``Q`` of the normal load ``t2 = -Q delta''(X1)`` whose field is ``f2/r**2``.

    ``Q = P / (2 + lam**4)`` with ``P`` from :func:`dipole_moment_per_amplitude`. ``Q = F d**2``
    for the forces ``+2F e2`` at ``X1 = 0`` and ``-F e2`` at ``X1 = +-d`` (``Q > 0``: the centre
    is pulled out of the surface, the flanks pushed in).
    """
    lam = HomogeneousState(eps).lam
    return dipole_moment_per_amplitude(eps) / (2 + lam**4)


def surface_mode_matrix(k: float, eps: float) -> np.ndarray:
    """Tractions ``(t1, t2)`` on ``X2 = 0`` of the two decaying modes, per unit amplitude.

    Columns: ``psi = exp(i k X1 + |k| X2)`` and ``psi = exp(i k X1 + |k| X2 / lam**2)``; the
    common factor ``exp(i k X1)`` is dropped. ``det = -i k**3 |k| (z - 1) c(z) / z**3``
    (``z = lam**2``) vanishes at Biot's threshold for every ``k``; pure algebra, so any
    ``0 < eps < 1`` is accepted.
    """
    lam = HomogeneousState(eps, allow_beyond_biot=True).lam
    cols = []
    for mu, b_family in ((abs(k), 0.0), (abs(k) / lam**2, 1.0)):
        t1 = lam * mu**2 + k**2 / lam**3
        t2 = -1j * k * mu * (2 / lam + b_family * (lam**3 - 1 / lam))
        cols.append([t1, t2])
    return np.array(cols, dtype=complex).T


def surface_compliance(k: float, eps: float) -> np.ndarray:
    """``H(k)`` with ``u_hat(k, X2=0) = H t_hat(k)`` for the half-space, ``k != 0``.

    Fourier convention ``f_hat(k) = int f(X1) exp(-i k X1) dX1``; closed form in the module notes.
    """
    if k == 0:
        raise ParameterError("k must be nonzero (the half-space has no k = 0 compliance)")
    lam = HomogeneousState(eps).lam
    mus = (abs(k), abs(k) / lam**2)
    U = np.array([[lam * mu for mu in mus], [-1j * k / lam] * 2], dtype=complex)
    return U @ np.linalg.inv(surface_mode_matrix(k, eps))


def derive_stream_function_operator() -> "sympy.Expr":
    """Eliminate ``q`` symbolically: returns ``lam**2 (d2 eq1 lam - d1 eq2 / lam)`` for ``psi``.

    ``eq1 = Lap u1 - q,1/lam``, ``eq2 = Lap u2 - lam q,2`` with ``u`` from the stream function
    ``psi(X1, X2)``; the result equals ``Lap (d11 + lam**4 d22) psi``.
    """
    import sympy as sp  # here only: sympy costs 0.35 s of import for every command

    X1, X2 = sp.symbols("X1 X2", real=True)
    lam = sp.symbols("lam", positive=True)
    psi = sp.Function("psi")(X1, X2)
    q = sp.Function("q")(X1, X2)
    u1, u2 = lam * psi.diff(X2), -psi.diff(X1) / lam

    def lap(f: sp.Expr) -> sp.Expr:
        return f.diff(X1, 2) + f.diff(X2, 2)

    eq1 = lap(u1) - q.diff(X1) / lam
    eq2 = lap(u2) - lam * q.diff(X2)
    return sp.expand(lam**2 * (lam * eq1.diff(X2) - eq2.diff(X1) / lam))

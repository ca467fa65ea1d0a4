"""The isolated sulcus in a prescribed regular far field of degree ``n``: its threshold shift.

Scaling: computational unit = domain radius ``R = 1`` (tip depths ``h`` are fractions of it);
shear modulus 1; the far field ``S F_n(X)`` with ``F_n`` the mirror-symmetric traction-free
regular solution of degree ``n`` (:func:`outer.halfspace.homogeneous_solution`, ``F_n(0, -1) =
e2``), evaluated at a fixed reference strain ``eps_ref`` so that it does not move with ``eps``.

Notes
-----
The arc holds ``x = A(eps) X + S F_n(X)``. In inner units (``Y = X/h``) the added field is
``S h**(n-1) F_n(Y)``: a degree-2 field of outer amplitude ``S`` is a perturbation ``S h`` of
the scale-free sulcus. By the reciprocal theorem the sulcus couples to it through its
degree ``-2`` multipole only: seen from outside it is a surface quadrupole of moment ``Q = m_q b
h**3`` whose energy in the field is ``Q S c_2``, ``c_2 = u2,11`` of ``F_2`` at the origin, while
the uniform increment couples to its dipole ``P = m a h**2`` with energy ``P (eps - eps_c)``. So
``E(h) = h**2 [m a (eps - eps_c) + m_q b c_2 S h] + ...`` and the branch ``dE/dh = 0`` moves by::

    eps(h; S) - eps(h; 0) = -(3/2) (m_q b c_2 / (m a)) S h + O(S h**2, S**2).

:func:`degree2_threshold_slope` is that prediction; :func:`response_branches` measures the
left-hand side (odd part in ``S``, which removes the ``O(S**2)`` nonlinear response of the flat
domain) on the package's inner FE. The slope measured this way is a value of ``b`` that does
not use the annulus integrals of :mod:`inner.quadrupole`.

**The degree-3 field.** In inner units ``S F_3`` is ``S h**2 F_3(Y)``, a perturbation ``S
h**2``. Its response is not only through the crease's degree ``-3`` multipole: the outer region
adds a logarithm. For the incompressible neo-Hookean solid in 2D, ``W = |F|**2/2`` is
quadratic and ``det(A + grad u) = 1 + cof A : grad u + det grad u``. So the only cubic term of
the Lagrangian ``W - (p0 + q)(det F - 1)`` is ``-q det grad u``. With the crease's far field
``u_d = a h**2 F_-1`` and the imposed ``S F_3`` (the energy is stationary in the fields, so
first-order fields give it correctly to third order), the part linear in ``S`` is::

    W_3 = -S a**2 h**4 int [q_3 det grad F_-1 + q_-1 M(grad F_-1, grad F_3)] dA
        = -S a**2 h**4 I ln(R/h) + (terms without the logarithm),

because the integrand is homogeneous of degree ``-2`` (``dA = r dr dtheta``: ``int dr/r``
between the inner region, ``r ~ h``, and the disc, ``r ~ R``). The crease's energy is ``E = m a
h**2 (eps - eps_c) + W_3``, and its branch ``dE/dh = 0`` is

    eps - eps_c = S h**2 (c0 + c1 ln(R/h)),   c1 = 2 a I / m

(:func:`degree3_log_slope`: -1.89 at ``eps_c``). ``c0`` needs the inner solution and is
measured (``validation/inner_degree3_response.py``, which also measures ``c1``: -1.80, and
-1.70 .. -2.0 over its variants). A degree-2 field gives ``dr/r**2`` instead, which the inner
region dominates (the clean ``b`` term above); degree 3 is the first with a logarithm.

**The disc's own terms.** The disc is not the half-space: with the arc clamped to ``A X + S
F_3`` the crease's dipole field has an image, ``a h**2 (F - G)`` with ``G`` regular and equal to
``F`` on the arc, and the cubic energy's ``S``-linear part over the disc gains ``S a**2 h**4
(X2 - 2 X1)`` (``X1 = int 3 T(F, G, F_3)``, ``X2 = int 3 T(G, G, F_3)``, both halves,
:func:`disc_image_integrals`; no logarithm: the integrands are bounded). Written as the crease's
own ``-S a**2 h**4 (I ln(1/h) + w)`` (the log referred to unit length, as in
:mod:`outer.cubic`) plus these terms, the branch gives ``c0 = kappa_3 - c1/4 + (2a/m)(2 X1 -
X2)`` at ``R = 1`` with ``kappa_3 = (2a/m) w``. With the arc transparent to the dipole (it also
holds ``a h**2 F``, so there is no image: ``arc_dipole``), the energy has no such term, but the
arc data move with ``h`` and the branch is the derivative at fixed arc data: ``c0 = kappa_3 -
c1/4 + (2a/m) X1``. In general, with ``theta a h**2 F`` on the arc, ``c0 = kappa_3 - c1/4 +
(2a/m) [(2 - theta) X1 - (1 - theta) X2]``. :func:`kappa3_from_disc` inverts it. The image also
translates the crease's neighbourhood (degree 0, as in :mod:`inner.sulcus.domain_correction`),
so the crease sits at the depth ``h_in = h (1 + (1 - theta) a d0 h/R)`` below its local surface
and responds as the scale-free crease of that depth: :func:`disc_c0` refers the measured odd
part to ``h_in``. Without that the fitted ``c0`` carries an ``O(h)`` bias that moves with
``theta``: a scan in ``theta`` (``validation/inner_degree3_response.py --theta``) rose by 0.19
per unit ``theta`` against the disc terms' 0.093, and with ``h_in`` it is flat (the
implied ``kappa_3`` within +-0.06 over ``theta = 0 .. 4``).

**The degree-4 field.** ``S F_4`` is ``S h**3 F_4(Y)`` in inner units. The cubic term with
the dipole twice, ``3 T(F, F, F_4)``, has the integrand ``~ r**-1`` (``dA = r dr``): it is
integrable at the crease and grows with the region, so in a slab it is part of the outer cubic
energy ``J`` (:mod:`outer.cubic`), and in a disc of radius ``R`` it adds ``S a**2 h**4 R Y_4``
(``Y_4`` its integral over the unit disc). The logarithm moves to the crease's quadrupole: ``6
T(F_-1, F_-2, F_4)`` with ``b h**3 F_-2`` is homogeneous of degree ``-2``, so the crease's
energy in the field is ``-m a S h**5 (lambda4 - l4 ln(1/h))`` with ``l4 = b J_q/m``
(:func:`degree4_log_coefficient`, the logarithm referred to unit length) and ``lambda4`` the
crease's own constant. In a slab whose dipoles' regular field has the degree-4 amplitude
``S_4`` this adds ``(lambda4 - l4 ln(1/h)) S_4 h**5`` to ``eps_0``
(:meth:`sulcasym.theory.next_order.NextOrderResult.quintic_term`). ``lambda4`` is read from the FE's
branch pairs (docs/next_order.md, "The degree-4 field"); in a disc its branch is
``odd/(S h**2) = P R + (5/2) lambda4 h - (l4/2) h (5 ln(R/h) - 1) + Q_d h`` with ``P`` and
``Q_d`` the disc's own terms (dipole and quadrupole images, docs/next_order.md), which is
how the inner solver's check there is read.

A degree-0 field (``n = 0``, a rigid
translation) must leave the branch unchanged when ``h`` is measured from the translated surface:
:func:`response_branches` with ``degree=0`` checks the depth renormalisation's premise.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from outer.cubic import trilinear
from outer.halfspace import degree3_coupling, homogeneous_solution
from outer.layer import moment_per_amplitude

from ..core.newton import Constraints
from .branch import follow_branch, nucleate, relax, transfer
from .domain import SulcusDomain
from .domain_correction import dirichlet_image, dirichlet_image_coefficients

__all__ = ["DrivenSulcusDomain", "degree2_coupling", "degree3_coupling", "degree3_angular_integral",
           "degree3_log_slope", "degree4_quadrupole_angular_integral", "degree4_log_coefficient",
           "degree2_threshold_slope", "disc_image_integrals", "degree4_disc_terms", "degree4_response_fit", "disc_c0", "kappa3_from_disc",
           "response_branches", "ResponseBranches"]


class DrivenSulcusDomain(SulcusDomain):
    """:class:`SulcusDomain` whose arc (and initial guess) carries ``S F_degree(X; e)``, with
    ``e = eps_ref`` fixed, or (``eps_ref=None``) ``e = eps`` the current strain, so that the
    added field is an exact solution of the problem linearised about ``A(eps)`` at every point
    of the branch (a fixed ``eps_ref`` leaves a mismatch ``S (eps - eps_ref) dF/d eps`` on the
    arc, whose degree-1 part shifts the strain seen by the crease by ``O(S (eps - eps_ref))``,
    which mimics the ``S h`` signal because ``eps - eps_c ~ h**2``)."""

    #: Amplitude ``D`` of a dipole field ``D F_-1(X; eps)`` added to the arc data only (not to
    #: the initial guess); :func:`response_branches` sets it to ``a h**2`` at each depth when the
    #: arc is to be transparent to the crease's own dipole.
    arc_dipole: float = 0.0

    def __init__(self, spec, amplitude: float, degree: int = 2, eps_ref: float | None = 0.3525):
        self.amplitude, self.degree = float(amplitude), int(degree)
        self.eps_ref = None if eps_ref is None else float(eps_ref)
        super().__init__(spec)

    def _extra(self, eps: float) -> np.ndarray:
        e = eps if self.eps_ref is None else self.eps_ref
        return (self.amplitude * homogeneous_solution(self.degree, self.space.node_x, e).u).T.ravel()

    def reference_field(self, eps: float) -> np.ndarray:
        """``A(eps) X + S F_degree(X)``, ``p = p0`` (exact data on the arc, a guess inside)."""
        z = super().reference_field(eps)
        z[: self.space.n_u] += self._extra(eps)
        return z

    def _dextra(self, eps: float) -> np.ndarray:
        """``d/d eps`` of the added field (zero when it is held at ``eps_ref``)."""
        if self.eps_ref is not None:
            return np.zeros(self.space.n_u)
        de = 1e-6
        return (self._extra(eps + de) - self._extra(eps - de)) / (2 * de)

    def direction(self, eps: float) -> np.ndarray:
        """``d state / d eps`` including the added field's own ``eps``-dependence."""
        d = super().direction(eps)
        d[: self.space.n_u] += self._dextra(eps)
        return d

    def _arc_dipole(self, eps: float, dd: np.ndarray) -> np.ndarray:
        """``arc_dipole F_-1(X; eps)`` at the prescribed dofs ``dd`` (every prescribed node but
        the tip, where it is singular and the depth is prescribed; on the mirror axis its ``u1``
        vanishes)."""
        out = np.zeros(dd.size)
        if self.arc_dipole == 0.0:
            return out
        X = self.space.node_x[:, dd // 2]
        away = np.hypot(X[0], X[1]) > 1e-12
        u = homogeneous_solution(-1, X[:, away], eps).u
        out[away] = self.arc_dipole * u[(dd % 2)[away], np.arange(away.sum())]
        return out

    def constraints(self, load=None) -> Constraints:
        """The isolated sulcus' constraints with ``S F_degree(X; e)`` (and ``arc_dipole
        F_-1(X; e)``) added to the prescribed arc values (and their ``eps``-derivative and the
        predictor direction)."""
        c = super().constraints(load)
        dd = c.dirichlet
        de = 1e-6
        return replace(c, values=lambda e: c.values(e) + self._extra(e)[dd] + self._arc_dipole(e, dd),
                       dvalues=lambda e: (c.dvalues(e) + self._dextra(e)[dd]
                                          + (self._arc_dipole(e + de, dd) - self._arc_dipole(e - de, dd)) / (2 * de)),
                       direction=self.direction)

    def surface_shift(self) -> float:
        """``u2`` of the added field at the origin (the translation the tip depth is measured
        from: ``S`` for ``degree = 0``, zero for ``degree >= 1``)."""
        return float(self._extra(0.35 if self.eps_ref is None else self.eps_ref)[1])


def degree2_coupling(eps: float, d: float = 1e-3) -> float:
    """``c_2 = u2,11`` of ``F_2`` at the origin (centred difference; ``F_2`` is quadratic)."""
    u2 = [homogeneous_solution(2, np.array([x, 0.0]), eps).u[1] for x in (-d, 0.0, d)]
    return float((u2[0] - 2 * u2[1] + u2[2]) / d**2)


def degree3_angular_integral(eps: float, n: int = 2001) -> float:
    """``I = int_{-pi}^{0} r**2 [q_3 det grad F_-1 + q_-1 M(grad F_-1, grad F_3)] dtheta`` at any
    ``r`` (the integrand is homogeneous of degree ``-2``): the angular part of the cubic
    Lagrangian's (dipole, dipole, degree-3) term (module notes; ``M(A, B) = A11 B22 + A22 B11 -
    A12 B21 - A21 B12``, the mixed part of ``det(A + B)``). The integrand is smooth and
    ``pi``-periodic in the mirror-extended angle, so the trapezoid rule converges
    geometrically. The bracket is ``-3 T(F_-1, F_-1, F_3)`` with the cubic's trilinear form
    :func:`outer.cubic.trilinear`."""
    th = np.linspace(-np.pi, 0.0, n)
    X = np.stack([np.cos(th), np.sin(th)])
    d, t = homogeneous_solution(-1, X, eps), homogeneous_solution(3, X, eps)
    F, F3 = (d.grad, d.q), (t.grad, t.q)
    return float(np.trapezoid(-3.0 * trilinear(F, F, F3), th))


def degree3_log_slope(a: float, eps_c: float) -> float:
    """Predicted ``c1`` of the branch shift in a degree-3 far field, ``(eps(h; S) - eps(h; -S))
    / (2 S h**2) = c0 + c1 ln(R/h)``: ``c1 = 2 a I / m`` (module notes, "The degree-3 field")
    with ``I`` = :func:`degree3_angular_integral` and ``m`` the dipole's moment per unit
    amplitude."""
    return 2.0 * a * degree3_angular_integral(eps_c) / moment_per_amplitude(eps_c)


def degree4_quadrupole_angular_integral(eps: float, n: int = 2001) -> float:
    """``J_q = int_{-pi}^{0} r**2 6 T(F_-1, F_-2, F_4) dtheta`` at any ``r`` (the integrand is
    homogeneous of degree ``-2``): the angular part of the cubic Lagrangian's (dipole,
    quadrupole, degree-4) term, whose radial integral is the logarithm of the crease's
    degree-4 response (module notes, "The degree-4 field"). Trapezoid rule, as
    :func:`degree3_angular_integral`."""
    th = np.linspace(-np.pi, 0.0, n)
    X = np.stack([np.cos(th), np.sin(th)])
    f = [homogeneous_solution(k, X, eps) for k in (-1, -2, 4)]
    return float(np.trapezoid(6.0 * trilinear(*[(x.grad, x.q) for x in f]), th))


def degree4_log_coefficient(b: float, eps_c: float) -> float:
    """``l4 = b J_q / m``: the energy route's degree-4 term is ``(lambda4 - l4 ln(1/h)) S_4
    h**5`` (:meth:`sulcasym.theory.next_order.NextOrderResult.quintic_term`), ``J_q`` =
    :func:`degree4_quadrupole_angular_integral`, ``m`` the dipole's moment per unit amplitude
    (module notes, "The degree-4 field"). +1.30 at ``b = -0.382``."""
    return b * degree4_quadrupole_angular_integral(eps_c) / moment_per_amplitude(eps_c)


def _regular_image(dom: SulcusDomain, eps: float, degree: int) -> tuple:
    """``(grad, q)`` at ``dom``'s quadrature points of the regular field equal to ``F_degree`` on
    the arc (:func:`inner.sulcus.domain_correction.dirichlet_image`, negated)."""
    s = dom.space
    z = dirichlet_image(dom, eps, degree)
    return -s.grad_u(z), -s.pressure(z)


def _disc_integral(dom: SulcusDomain, coef: float, x, y, z) -> float:
    """``int coef T(x, y, z)`` over the half disc of ``dom``, both halves (``2 *``), by its mesh's
    quadrature."""
    return 2.0 * float(np.sum(coef * trilinear(x, y, z) * dom.space.dx))


def _fields_at_quadrature(dom: SulcusDomain, eps: float, degrees) -> list:
    """``(grad, q)`` of ``F_n`` for each ``n`` of ``degrees`` at ``dom``'s quadrature points."""
    return [(f.grad, f.q) for f in (homogeneous_solution(n, dom.space.xq, eps) for n in degrees)]


def disc_image_integrals(dom: SulcusDomain, eps: float) -> tuple[float, float]:
    """``X1 = int 3 T(F, G, F_3)`` and ``X2 = int 3 T(G, G, F_3)`` over the half disc of
    ``dom`` (both halves), ``F = F_-1``, ``G`` the regular field equal to ``F`` on the arc
    (:func:`inner.sulcus.domain_correction.dirichlet_image`, negated) and ``T`` the cubic's
    trilinear form (:func:`outer.cubic.trilinear`): the disc's own terms in the degree-3
    response (:func:`kappa3_from_disc`). Quadrature on ``dom``'s mesh, whose grading resolves
    ``F`` at the tip (the integrands are bounded there)."""
    G = _regular_image(dom, eps, -1)
    F, T3 = _fields_at_quadrature(dom, eps, (-1, 3))
    return _disc_integral(dom, 3.0, F, G, T3), _disc_integral(dom, 3.0, G, G, T3)


def degree4_disc_terms(dom: SulcusDomain, eps: float, a: float, b: float, theta: float = 1.0) -> dict:
    """The disc's own terms in the degree-4 response of a crease whose arc carries ``theta a
    h**2 F_-1`` (1: transparent to its dipole, 0: clamped; module notes, "The degree-4 field"),
    on ``dom``'s mesh (unit radius; ``P`` scales with ``R``). In the crease's depth ``h_in = h (1
    + (1 - theta) a d0 h/R)`` (the dipole's image translates it, as for degree 3) the branch is
    ``odd/(S h_in**2) = P R + (5/2) lambda4 h_in - (l4/2) h_in (5 ln(R/h_in) - 1) + Q_d h_in``
    with

    - ``P = (2a/m) [(2 - theta) X1 - (1 - theta) X2 - Y4]``: ``Y4 = int 3 T(F, F, F_4)`` (the
      dipole's cubic term, integrable at the crease), ``X1 = int 3 T(F, G, F_4)`` and ``X2 = int
      3 T(G, G, F_4)`` (the image and the arc data held while ``h`` moves, as for degree 3),
      ``G`` the regular field equal to ``F = F_-1`` on the arc;
    - ``Q_d = (b/2m) [5 Xq + (5 - 3 theta) (Xqd - Xgg)]``: the quadrupole's image ``G_q`` (the
      arc is clamped for it), ``Xq = int 6 T(F, G_q, F_4)``, ``Xqd = int 6 T(F_-2, G, F_4)``,
      ``Xgg = int 6 T(G, G_q, F_4)``;
    - ``d0`` the image's translation (:func:`inner.sulcus.domain_correction.dirichlet_image_coefficients`).

    All integrals over both halves, by quadrature on the mesh (the integrands are integrable at
    the tip)."""
    m = moment_per_amplitude(eps)
    G, Gq = _regular_image(dom, eps, -1), _regular_image(dom, eps, -2)
    F, Fq, T4 = _fields_at_quadrature(dom, eps, (-1, -2, 4))

    def integral(c, x, y, z):
        return _disc_integral(dom, c, x, y, z)

    Y4, X1, X2 = integral(3.0, F, F, T4), integral(3.0, F, G, T4), integral(3.0, G, G, T4)
    Xq, Xqd, Xgg = integral(6.0, F, Gq, T4), integral(6.0, Fq, G, T4), integral(6.0, G, Gq, T4)
    return {"Y4": Y4, "X1": X1, "X2": X2, "Xq": Xq, "Xqd": Xqd, "Xgg": Xgg, "theta": float(theta),
            "P": 2.0 * a / m * ((2.0 - theta) * X1 - (1.0 - theta) * X2 - Y4),
            "Q_d": b / (2.0 * m) * (5.0 * Xq + (5.0 - 3.0 * theta) * (Xqd - Xgg)),
            "d0": dirichlet_image_coefficients(dom, eps).d0}


def degree4_response_fit(h, y, l4: float, P: float, Q_d: float, h_min: float) -> dict:
    """``lambda4`` of a unit disc's degree-4 response ``y = odd/(S h**2)`` at the depths ``h``,
    over ``h >= h_min``, from ``y = P + (5/2) lambda4 h - (l4/2) h (5 ln(1/h) - 1) + Q_d h``
    (module notes, "The degree-4 field"; ``P, Q_d`` from :func:`degree4_disc_terms`): with ``P``
    held (``lambda4``, least squares, and the ``rms``) and free (``P_fit``,
    ``lambda4_P_free``)."""
    h, y = np.asarray(h, float), np.asarray(y, float)
    m = h >= h_min - 1e-12
    rhs = (y + 0.5 * l4 * h * (5.0 * np.log(1.0 / h) - 1.0))[m]
    c, *_ = np.linalg.lstsq(np.column_stack([np.ones(m.sum()), h[m]]), rhs, rcond=None)
    q = float(np.sum((rhs - P) * h[m]) / np.sum(h[m] ** 2))
    return {"h_min": h_min, "lambda4": (q - Q_d) / 2.5, "rms": float(np.sqrt(np.mean((rhs - P - q * h[m]) ** 2))),
            "P_fit": float(c[0]), "lambda4_P_free": float((c[1] - Q_d) / 2.5)}


def disc_c0(rows, c1: float, a: float, d0: float, theta: float = 0.0, h_min: float = 0.0) -> float:
    """``c0`` of a disc's degree-3 response at the log slope ``c1``, with each depth referred to
    the crease's local surface: ``mean(y (h/h_in)**2 - c1 ln(R/h_in))`` over ``rows`` of ``(R,
    h, y = odd/(S h**2))`` with ``h >= h_min``, where ``h_in = h (1 + (1 - theta) a d0 h/R)`` is
    the depth below the surface translated by the dipole's image (``d0`` =
    :func:`inner.sulcus.domain_correction.dirichlet_image_coefficients`' ``d0``; the image is
    ``(1 - theta)`` times the clamped one when the arc carries ``theta a h**2 F_-1``). The
    response is the crease's at its own depth ``h_in`` (module notes, "The disc's own terms")."""
    vals, hs = [], []
    for R, h, y in rows:
        R, h, y = float(R), np.asarray(h, float), np.asarray(y, float)
        h_in = h * (1.0 + (1.0 - theta) * a * d0 * h / R)
        vals.append(y * (h / h_in) ** 2 - c1 * np.log(R / h_in))
        hs.append(h)
    vals, hs = np.concatenate(vals), np.concatenate(hs)
    return float(np.mean(vals[hs >= h_min]))


def kappa3_from_disc(c0: float, c1: float, a: float, eps_c: float, X1: float, X2: float,
                     theta: float = 0.0) -> float:
    """The crease's constant ``kappa_3`` of :meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term`
    from a disc's fit ``odd / (S h**2) = c0 + c1 ln(R/h)`` (unit radius) with the arc carrying
    ``theta a h**2 F_-1`` (``theta = 0``: clamped, 1: transparent to the dipole): ``kappa_3 = c0
    + c1/4 - (2a/m) [(2 - theta) X1 - (1 - theta) X2]`` (module notes, "The disc's own terms";
    ``X1, X2`` = :func:`disc_image_integrals`)."""
    f = 2.0 * a / moment_per_amplitude(eps_c)
    return c0 + 0.25 * c1 - f * ((2.0 - theta) * X1 - (1.0 - theta) * X2)


def degree2_threshold_slope(a: float, b: float, eps_c: float) -> float:
    """Predicted ``d eps / d(S h)`` of the branch in a degree-2 far field ``S F_2`` (notes)."""
    m, mq = moment_per_amplitude(eps_c), moment_per_amplitude(eps_c, "quadrupole")
    return -1.5 * mq * b * degree2_coupling(eps_c) / (m * a)


@dataclass(frozen=True)
class ResponseBranches:
    """``eps(h)`` for each far-field amplitude (``eps[S]`` aligned with ``depths``)."""

    depths: tuple
    eps: dict
    degree: int
    eps_ref: float
    spec: object

    def odd_shift(self, S: float) -> np.ndarray:
        """``(eps(h; S) - eps(h; -S)) / 2`` at every depth."""
        return 0.5 * (np.array(self.eps[S]) - np.array(self.eps[-S]))

    def slope(self, S: float, with_h2: bool = True) -> tuple[float, float]:
        """``k1`` (and ``k2``) of ``odd_shift / S = k1 h + k2 h**2`` by least squares."""
        h = np.array(self.depths)
        cols = [h, h**2] if with_h2 else [h]
        c, *_ = np.linalg.lstsq(np.column_stack(cols), self.odd_shift(S) / S, rcond=None)
        return float(c[0]), float(c[1]) if with_h2 else 0.0


def response_branches(spec, amplitudes, depths=(0.04, 0.03, 0.02, 0.015, 0.01), degree: int = 2,
                      eps_ref: float | None = 0.3525, seed_spec=None, progress=None,
                      transparent_a: float | None = None) -> ResponseBranches:
    """Depth-controlled branches of the sulcus in the far fields ``S F_degree`` for ``S`` in
    ``amplitudes`` (both signs of each are run). For ``degree = 0`` the depth is measured from
    the translated surface (the prescribed ``-u2(0)`` is ``h - S``, reported as ``h``).
    ``transparent_a``: the arc also carries the crease's own dipole field ``a h**2 F_-1`` at
    each depth ``h`` (``a = transparent_a``), so that the disc has no image of it (and the
    branch stays at ``eps_c`` to the mesh's accuracy).

    One nucleation on ``seed_spec`` (default: 4 sectors, innermost ring 1e-3), transferred to
    every driven mesh; bounded and loud like :func:`inner.sulcus.branch.follow_branch`.
    """
    from outer.fe.mesh import QuarterDiscSpec

    seed_spec = seed_spec or QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5)
    seed = SulcusDomain(seed_spec)
    st0 = relax(seed, nucleate(seed, 0.36, n_push=15, n_hold=3, n_release=8, n_relax=5))
    out = {}
    for S in sorted({s for A in amplitudes for s in (A, -A)}):
        dom = DrivenSulcusDomain(spec, S, degree, eps_ref)
        shift = dom.surface_shift()
        if transparent_a is not None:
            dom.arc_dipole = transparent_a * depths[0] ** 2
        st = relax(dom, transfer(st0, seed, dom), h=st0.h - shift)
        if transparent_a is None:
            pts, _ = follow_branch(dom, st, [h - shift for h in depths])
        else:  # the arc data changes with the depth: one point at a time
            pts = []
            for h in depths:
                dom.arc_dipole = transparent_a * h**2
                p, (st,) = follow_branch(dom, st, [h - shift])
                pts += p
        out[S] = tuple(p.eps for p in pts)
        if progress:
            progress(f"S = {S:+g}: eps = {', '.join(f'{e:.6f}' for e in out[S])}")
    return ResponseBranches(tuple(depths), out, degree, eps_ref, spec)

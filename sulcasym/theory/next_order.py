"""The matching theory one order further: ``eps - eps_c = h**2/alpha + kappa h**3 + O(h**4)``.

Scaling: lengths by the reference slab thickness, strains nominal, energies per period in units
of ``mu H**2``; ``L`` the reference period; ``h`` the depth of the top crease tip **below the
homogeneous state** ``x_r = (lam X1, X2/lam)`` (the FE's gauge, :mod:`inner.slab`:
``h = -u2(0, 0)``). Multipole amplitudes as in :mod:`outer.layer`: a sulcus of depth ``h`` is
``a h**2 f1/r + b h**3 f2/r**2`` far from its core.

Notes
-----
**Orders.** In the inner variables ``Y = X/h`` the regular (outer) field at a sulcus, Taylor
expanded about the sulcus point, is a sum of homogeneous regular solutions of degree
``n = 0, 1, 2, ...``; a degree-``n`` term of outer size ``U_n |X|**n`` is ``h**(n-1) U_n |Y|**n``
in inner displacement units. The outer field is ``O(h**2)`` (the dipoles ``a h**2``) plus the
uniform increment ``delta = O(h**2)``, so the degree-1 part (a strain ``O(h**2)``) is the
leading-order bifurcation equation (:mod:`sulcasym.theory.bifurcation`), and relative corrections
``O(h)`` come from (i) the degree-0 part, (ii) the degree-2 part and (iii) the quadrupoles
``b h**3``, whose regular strain is ``O(h**3)``. Mirror symmetry about the sulcus (``u1`` odd,
``u2`` even in ``X1``) removes the horizontal translation, the rotation (degree 1) and the odd
degree-2 terms (``u1,11``, ``u2,12``); each remaining degree has exactly one symmetric
traction-free solution (:func:`outer.halfspace.homogeneous_solution`). Translation equations
hold by symmetry for the patterns here.

**(i) Depth renormalisation (degree 0).** The regular part of the outer field translates the
neighbourhood of sulcus ``i`` vertically by ``t = a h**2 R`` with

    R = sum_j u2^reg_ij,  u2 at sulcus i due to the unit dipole j (own regular part for j = i),

an exact symmetry of the nonlinear inner problem (the mirror is vertical), exactly as the image
field of a finite domain does (:mod:`inner.domain_correction`). The tip sits at ``x2 = t - h_in``
where ``h_in`` is the depth of the scale-free sulcus below its *local* surface, so the FE's
``h = h_in - t`` and ``h_in = h (1 + a R h)``. The dipole is ``a h_in**2``. **Gauge**: ``R`` is
taken in the gauge of the FE's ``h``. The spectral solver (:mod:`outer.layer`) omits the
``k = 0`` mode, i.e. it sets the mean of ``u2`` over a period to zero at every depth. For the
supported slabs that *is* the FE gauge: the ``k = 0`` mode of the linear problem is a rigid
vertical translation (incompressibility), which the bottom (``u2 = u_r2``) removes. Note that
the mean includes the dipole's concentrated surface displacement at the source (the area the
fold takes in: the half-space dipole has ``u2 = C delta(X1)`` on its face), so a periodic row
lifts the rest of the surface by ``C/L`` per unit amplitude; this makes ``R`` large for narrow
cells. For the unsupported slab the FE pins ``u2`` at the cell centre ``(L/4, -1/2)`` to its
homogeneous value; the theory does the same: ``R -> R - sum_j u2_j(L/4, -1/2)``. (For the
both-faces pattern the centre is a point of symmetry, ``u2 = 0`` there in either gauge.) The
same field predicts the FE's ``far_shift`` (``u2 - u_r2`` at ``(L/2, 0)``) as
``a h**2 (sum_j u2_j(L/2, 0) - pin)``: :attr:`NextOrderResult.far_shift_coefficient`.

**(ii), (iii) Quadrupoles.** Seen from outside, the sulcus is a surface source of dipole
moment ``P = m a h**2`` (traction ``t1 = -P delta'``) and quadrupole moment ``Q = m_q b h**3``
(``t2 = -Q delta''``), ``m, m_q`` the moments per unit amplitude
(:func:`outer.layer.moment_per_amplitude`); by the reciprocal theorem on a contour in the
linear region this is exact for its coupling to any regular field: the degree-``-n`` multipole
pairs with the degree-``n`` field, nothing else survives. A load's energy in a field ``u`` is
minus its work, ``-P u1,1 + Q u2,11``; Betti: ``P_i u1,1^(Q_j) = -Q_j u2,11^(P_i)``. So the
outer energy per period of ``N`` equal sulci (uniform increment ``u1,1 = -delta``; it has
``u2,11 = 0`` and does not couple to ``Q``) is, per sulcus,

    E/N = m a [ h_in**2 delta - (A/2) h_in**4 - B h_in**5 ],   A = a M = 1/alpha,  B = b Mq,

``M = sum_j u1,1`` due to unit dipoles (:mod:`sulcasym.theory.bifurcation`) and ``Mq = sum_j u1,1`` at
sulcus ``i`` due to the unit quadrupoles ``j``. The ``B`` term is the sum of two equal parts:
the dipoles in the quadrupoles' strain (iii) and the quadrupoles in the dipoles' degree-2 field
(ii) -- the cross terms of ``-1/2 W_mutual`` are equal by Betti. The core energy cancels at
``eps_c`` (paper Eq. inner_energy) and the inner energy responds to its far field only through
these pairings, so the branch ``dE/dh = 0`` is::

    delta = A h_in**2 + (5/2) B h_in**3
          = h**2/alpha + kappa h**3,     kappa = 2 a R / alpha + (5/2) b Mq.

The ``5/2`` is ``1`` (the quadrupoles' regular strain acting like ``delta``) plus ``3/2`` (the
response of a sulcus to a degree-2 field of outer amplitude ``S``: its threshold moves by
``-(3/2) (m_q b c_2 / (m a)) S h``, ``c_2 = u2,11`` of the unit field at the sulcus; measured
with the inner solver in :mod:`benchmarks.inner_degree2_response`).

**Energy route.** The FE's energy route records, at each depth, the strain ``eps_0`` at which
the depth-controlled crease costs no energy; from ``E = 0`` above::

    eps_0 - eps_c = A h_in**2 / 2 + B h_in**3 = h**2 / (2 alpha) + kappa_E h**3,
    kappa_E = a R / alpha + b Mq.

**Reduced energy.** At the equilibrium ``E/N = m a [alpha delta**2 / 2 - B alpha**2 delta**2
h_in]``, so::

    Delta E / (L delta**2) = Delta E~ (1 + e_1 h + O(h**2)),   e_1 = -2 b Mq alpha,

with ``h = sqrt(alpha delta)`` (``R`` does not enter: the energy at given ``delta`` is
gauge-free). Against the FE's depth instead, along the branch ``E/N = m a (A/2) h_in**4 (1 +
3 B h_in/A)``, i.e. ``Delta E = Delta E~ L (h**2/alpha)**2 (1 + e_h h)`` with ``e_h = 4 a R +
3 b Mq alpha`` (:attr:`NextOrderResult.energy_depth_coefficient`), which needs no threshold.

**The strain dependence of the outer problem (formally next-next order, but large near a
flexural resonance).** The outer fields are those of the slab linearised about ``x_r(eps)``,
not ``x_r(eps_c)``; with ``A(eps) = A + A' delta`` in the energy above, the branch and the
energy zero become ``delta (1 - A' h**2) = ...`` and ``delta_0 (1 - A' h**2/2) = ...``
(``strain_dependence=True``). This is a relative ``O(h**2)`` correction, ``A' h**2/A``, small for
supported slabs (``|A'/A| ~ 2``) but ``|A'/A| ~ 30`` for the unsupported slab at ``L = 2.4``,
whose flexural mode softens like ``1/(eps_buckle - eps)``: there it is as large as the
``O(h)`` terms at ``h ~ 0.03``. :attr:`NextOrderResult.inverse_alpha_strain_derivative` is
``A'``.

**The film grown on an unstressed substrate** (``loading='growth'``). The crease lies in the
film's material, so ``a``, ``b`` and the pairings above are unchanged; only the outer fields
differ: those of :class:`outer.growth_fields.GrownFilm` (the grown film's top-face compliance,
half-space part summed in closed form), which :func:`expand` takes in place of the layered slab.
``A'`` is the derivative in the film's strain with the substrate unstressed at every strain;
the gauge is the same (a rigid base under the substrate; the ``k = 0`` mode omitted). The outer
cubic energy (``cubic=True``) is the layered slab's and is refused for a grown film.

**Terms that vanish or are of higher order.** Horizontal translation, rotation, odd degree-2
terms (mirror symmetry); the translation equation (symmetry); the change of ``a`` with
``delta`` and the strain dependence above (relative ``O(h**2)``); the outer field's own nonlinearity
(degree ``-3`` in the inner far field, relative ``O(h**2)``); the quadrupoles' degree-0 field
(a depth change ``O(h**3)``). Only ``b`` and the slab's regular fields enter ``kappa``; the
quadrupole term vanishes for narrow supported cells (``zeta(-2) = 0``: a periodic row of
quadrupoles on a half-space has no regular surface strain), where the depth term dominates.

**Beyond kappa: the degree-3 field** (docs/next_order.md, "Beyond kappa"). The degree-3 part
of the regular field, of amplitude ``S = S_3 h**2`` in units of ``F_3``
(:attr:`NextOrderResult.degree3_amplitude`), is ``S h**2 F_3(Y)`` in inner units and moves
``eps_0`` by ``(k3/2) S_3 h**4`` when the isolated sulcus' response is ``eps(h; S) - eps(h; 0)
= k3 S h**2`` (:meth:`NextOrderResult.quartic_energy_route`). That response is not a constant:
in discs of radius ``R`` it is ``c0 + c1 ln(R/h)``, the outer region's second-order energy
(the dipole strain squared in the degree-3 strain, integrand ``dr/r``;
``validation/inner_degree3_response.py``). In a slab the cutoff is the slab's own, so the
theory gives the coefficient ``c1 S_3 / 2`` of ``h**4 ln(1/h)`` in ``eps_0`` but not the
``h**4`` term beside it (:meth:`NextOrderResult.degree3_term`). Neither is part of ``kappa``.

**The outer cubic energy: the ``h**4`` term's outer part** (docs/next_order.md, "The outer cubic energy").
The same cubic Lagrangian term over the slab cell, with the full first-order field of all the
dipoles, is the outer energy ``(a h**2)**3 J`` per sulcus (:func:`outer.cubic.pattern_cubic_energy`,
the Hadamard finite part at the sulcus with the logarithm referred to unit length). It replaces
the cutoff: on the energy route

    eps_0 - eps_c = (two terms) + [(S_3/2) (kappa_3 + c1 ln(1/h)) - (a**2/m) J] h**4,

(:meth:`NextOrderResult.quartic_term`; ``next_order(..., cubic=True)`` computes ``J``, a fraction of a
second per pattern). ``J`` and the log are derived; other ``h**4`` terms of the same order are
left out (the strain dependence ``A'`` of :meth:`NextOrderResult.energy_zero_strain`, the
quadrupoles' mutual energy and translation, the strain dependence of ``a``). ``kappa_3`` is the crease's own
constant in that referral, measured with the inner solver in discs whose own terms are removed
(:func:`inner.sulcus.far_field_response.kappa3_from_disc`: +2.30 with the arc clamped, +2.34
with it transparent to the dipole, about 2.39 at zero amplitude,
``validation/inner_degree3_response.py``); the FE's branch
pairs are consistent with it once an ``h**5`` term is allowed (median 2.09 over 23 pairs; 1.63
over ``h <= 0.05`` without it; ``validation/degree3_residuals.py``). The package caches it with ``lambda4``
(:mod:`inner.sulcus.higher_order_constants`, ``InnerConstants.kappa3``); :mod:`sulcasym.theory.depth` uses both.

**The degree-4 field: an ``h**5`` term** (docs/next_order.md, "The degree-4 field"). The
degree-4 part of the dipoles' regular field, ``S_4 h**2 F_4`` (:attr:`NextOrderResult.degree4_amplitude`,
``S_4 = a c_4``), couples to the crease at ``h**5``; its dipole-dipole cubic term is integrable
at the sulcus (an ``h**4`` piece already in ``J``), and its logarithm proportional to ``S_4``
comes with the crease's quadrupole (:func:`inner.sulcus.far_field_response.degree4_log_coefficient`).
So ``eps_0`` gains ``(lambda4 - l4 ln(1/h)) S_4 h**5`` (:meth:`NextOrderResult.quintic_term`).
``lambda4`` is the crease's constant: the FE's branch pairs give 3.47 (2.93-4.66 over 23
pairs) without the logarithm and 7.07 with it (the 9 bonded-minus-sliding pairs 3.63 and
7.25); the inner solver gives 8.5 with the logarithm (5.4-7.6 with its disc term free;
``validation/inner_degree4_response.py``). Other ``h**5 ln(1/h)`` terms (the depth term's
referral of the ``h**4`` log, the quadrupoles' degree-3 field) and the slab's finite part of
this one are not computed. Narrow
cells have ``S_4 ~ 0`` (the even degrees of a periodic row vanish as ``L -> 0``, as ``Mq``
does), so their ``h**5`` is in terms not computed here (the depth term's cross terms with the
``h**4`` ones, the quadrupoles' own cubic energy).

**Against the FE** (docs/next_order.md, "Resolved fits"). The slab FE's energy-route branches
bear out both terms once their own ``eps_c`` error and their ``h**4, h**5`` terms are fitted
(:func:`sulcasym.fe.fits.resolved_fits`): one ``b`` for all wide cells is -0.55 (-0.70 ..
-0.31). The next term is not derived; measured, its relative ``h**2`` coefficient is -36 ..
-59 at wide periods (about -1 to +4 at sliding ``L = 2``): there the ``h**4`` term equals the whole
cubic term (relative ``2 alpha kappa_E h``, about ``2.3 h``) at ``h ~ 0.05`` and its quadrupole
part at ``h ~ 0.02``; :meth:`NextOrderResult.leading_order_depth_limit` is the cubic's own
estimate and does not know it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from outer.errors import ParameterError
from outer.halfspace import degree3_coupling
from outer.cubic import pattern_cubic_energy, pattern_taylor_coefficients
from outer.growth_fields import GrownFilm
from outer.layer import Source, interaction_matrices, interaction_matrix, moment_per_amplitude, source_field

from ..constants import InnerConstants, load_cached_constants
from outer.pattern import Pattern

__all__ = ["NextOrderResult", "next_order", "with_cubic", "DEPTH_GAUGE", "pin_point"]

#: The depth gauge, as a sentence (the CLI and the docs quote it).
DEPTH_GAUGE = ("h is the depth of the top crease tip below the homogeneous state x_r = (lam X1, "
               "X2/lam), the bottom held at x_r (sliding, bonded) or, for an unsupported slab, u2 "
               "pinned to its homogeneous value at the cell centre (L/4, -1/2), as in the FE")


@dataclass(frozen=True)
class NextOrderResult:
    """The ``O(h)`` corrections of one periodic pattern (see the module notes).

    ``kappa`` (branch) and ``kappa_energy_route`` are the ``h**3`` coefficients of ``eps`` and of
    ``eps_0``; ``kappa = kappa_depth + kappa_quadrupole``. ``reduced_energy_coefficient`` is
    ``e_1`` of ``Delta E / (L delta**2) = Delta E~ (1 + e_1 h)``. ``surface_shift`` is ``R`` and
    ``quadrupole_strain`` is ``Mq`` (per unit amplitudes); ``far_surface_shift_coefficient`` is
    ``(u2 - u_r2)(L/2, 0) / h**2`` predicted for the FE. ``b`` enters only ``kappa_quadrupole``,
    ``kappa_energy_route`` and ``e_1``, all linearly. ``degree3_amplitude`` is ``S_3`` (always
    computed); ``cubic_energy_coefficient`` (``C_J``) and ``degree4_amplitude`` (``S_4``, the
    degree-4 part of the dipoles' regular field per ``a h**2``) are NaN unless
    ``next_order(..., cubic=True)``.
    """

    pattern: Pattern
    alpha: float
    kappa: float
    kappa_depth: float
    kappa_quadrupole: float
    kappa_energy_route: float
    reduced_energy_coefficient: float
    surface_shift: float
    quadrupole_strain: float
    far_surface_shift_coefficient: float
    b: float
    inverse_alpha_strain_derivative: float = float("nan")
    degree3_amplitude: float = float("nan")
    cubic_energy_coefficient: float = float("nan")
    degree4_amplitude: float = float("nan")
    gauge: str = DEPTH_GAUGE

    def kappa_with(self, b: float) -> float:
        """``kappa`` with another quadrupole strength ``b`` (it is linear in ``b``)."""
        return self.kappa_depth + 2.5 * b * self.quadrupole_strain

    @property
    def energy_depth_coefficient(self) -> float:
        """``e_h`` of the branch energy against the FE's depth, ``Delta E = Delta E~ L (h**2 /
        alpha)**2 (1 + e_h h)``: ``e_h = 4 a R + 3 b Mq alpha = 2 alpha kappa_depth + 3 alpha b
        Mq`` (from ``E/N = m a A h_in**4 / 2 (1 + 3 B h_in / A)`` on the branch)."""
        return 2.0 * self.alpha * self.kappa_depth + 3.0 * self.alpha * self.b * self.quadrupole_strain

    def quartic_energy_route(self, k3: float) -> float:
        """``C_3`` of ``eps_0 - eps_c = ... + C_3 h**4`` from the degree-3 part of the dipoles'
        regular field (module notes, "Beyond kappa"): ``C_3 = k3 S_3 / 2`` with ``S_3`` =
        :attr:`degree3_amplitude` and ``k3`` the isolated sulcus' response, ``eps(h; S) -
        eps(h; 0) = k3 S h**2`` in a degree-3 far field ``S F_3``. ``k3`` is not a constant:
        in a disc of radius ``R`` it is ``c0 + c1 ln(R/h)`` (``validation/
        inner_degree3_response.py``), and in a slab ``R`` is replaced by a cutoff of the
        slab's own that the theory does not give; only ``c1`` carries over. The branch's
        coefficient is ``3 C_3``."""
        return 0.5 * k3 * self.degree3_amplitude

    def degree3_term(self, h, c0: float, c1: float, cutoff: float) -> np.ndarray:
        """The degree-3 term of ``eps_0``, ``(S_3/2) (c0 + c1/4 + c1 ln(cutoff/h)) h**4``.

        ``c0 + c1 ln(R/h)`` is the isolated sulcus' branch shift per ``S h**2`` in a disc of
        radius ``R`` (``validation/inner_degree3_response.py``). The interaction energy whose
        branch that is, ``~ S h**4 (c0' + c1' ln(R/h))``, vanishes on the energy route at the
        strain above, with ``R`` read as the slab's ``cutoff`` (the ``c1/4`` is the derivative
        of the logarithm in the branch condition; with ``c1 = 0`` this is
        :meth:`quartic_energy_route` with ``k3 = c0``). The theory gives the cutoff for a slab
        no more than the disc's ``c0``; docs/next_order.md ("Beyond kappa") measures it on the
        FE's branch differences (about ``0.7 min(L/2, H)``). Add it to
        :meth:`energy_zero_strain` with ``resummed=True`` (the depth relation's own ``h**4``
        terms are then included, as in that measurement)."""
        h = np.asarray(h, dtype=float)
        return 0.5 * self.degree3_amplitude * (c0 + 0.25 * c1 + c1 * np.log(cutoff / h)) * h**4

    @staticmethod
    def _depths_and_constants(h, **constants) -> np.ndarray:
        """``h`` as a float array, refusing depths that are not positive finite numbers and
        constants that are not finite numbers (one sentence naming the parameter)."""
        for name, v in constants.items():
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                raise ParameterError(f"{name} must be a finite number, got {v!r}")
        try:
            h = np.asarray(h, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"h must be positive depths (numbers), got {h!r}") from None
        if not np.all(np.isfinite(h) & (h > 0)):
            raise ParameterError("h must be positive finite depths (slab thicknesses)")
        return h

    def quartic_term(self, h, kappa3: float, c1: float) -> np.ndarray:
        """The ``h**4`` term of ``eps_0``: ``[(S_3/2) (kappa3 + c1 ln(1/h)) + C_J] h**4`` with
        ``C_J`` = :attr:`cubic_energy_coefficient` (``-(a**2/m) J``, the outer cubic energy;
        ``next_order(..., cubic=True)``), ``c1`` the derived log slope
        (:func:`inner.sulcus.far_field_response.degree3_log_slope`) and ``kappa3`` the crease's
        constant (module notes, "The outer cubic energy"). Add it to
        :meth:`energy_zero_strain` with ``resummed=True``. NaN unless ``J`` was computed."""
        h = self._depths_and_constants(h, kappa3=kappa3, c1=c1)
        return (0.5 * self.degree3_amplitude * (kappa3 + c1 * np.log(1.0 / h)) + self.cubic_energy_coefficient) * h**4

    def quintic_term(self, h, lambda4: float, log_coefficient: float = 0.0) -> np.ndarray:
        """The degree-4 ``h**5`` term of ``eps_0``: ``(lambda4 - l4 ln(1/h)) S_4 h**5`` with
        ``S_4`` = :attr:`degree4_amplitude` (``a c_4``, the degree-4 part of the dipoles'
        regular field at the sulcus; ``next_order(..., cubic=True)``), ``l4`` =
        ``log_coefficient`` (derived: :func:`inner.sulcus.far_field_response.degree4_log_coefficient`,
        +1.30; 0 for the term without its logarithm) and ``lambda4`` the crease's constant
        (module notes, "The degree-4 field"): not derived; the FE's supported branch pairs give
        3.63 without the logarithm and 7.25 with it (``validation/degree3_residuals.py``), the
        inner solver 8.5 with it (``validation/inner_degree4_response.py``). Add it to
        :meth:`energy_zero_strain` (``resummed=True``) with :meth:`quartic_term`. NaN unless
        ``S_4`` was computed."""
        h = self._depths_and_constants(h, lambda4=lambda4, log_coefficient=log_coefficient)
        return (lambda4 - log_coefficient * np.log(1.0 / h)) * self.degree4_amplitude * h**5

    def leading_order_depth_limit(self, tol: float = 0.05) -> float:
        """Depth below which ``h**2 = alpha delta`` holds to ``tol``: ``|kappa h**3| <= tol
        h**2/|alpha|``, i.e. ``h <= tol / |kappa alpha|`` (the cubic term's estimate)."""
        return tol / abs(self.kappa * self.alpha)

    def inner_depth(self, h) -> np.ndarray:
        """``h_in`` solving ``h_in = h + a R h_in**2`` (the translation is made by the dipole
        ``a h_in**2`` itself): the depth relation with its ``(a R)**2 h**4`` term resummed."""
        h = np.asarray(h, dtype=float)
        aR = 0.5 * self.kappa_depth * self.alpha  # a R
        if aR == 0.0:
            return h
        disc = 1.0 - 4.0 * aR * h  # < 0: no real root, the expansion has broken down (NaN)
        return (1.0 - np.sqrt(np.where(disc >= 0, disc, np.nan))) / (2.0 * aR)

    def branch_strain(self, h, eps_c: float, resummed: bool = False,
                      strain_dependence: bool = False) -> np.ndarray:
        """Two-term branch ``eps_c + h**2/alpha + kappa h**3``; ``resummed``: ``eps_c +
        h_in**2/alpha + (5/2) b Mq h_in**3`` with :meth:`inner_depth`; ``strain_dependence``:
        divided by ``1 - A' h**2`` (the outer problem's dependence on ``delta``, module notes)."""
        h = np.asarray(h, dtype=float)
        if resummed:
            x = self.inner_depth(h)
            d = x**2 / self.alpha + self.kappa_quadrupole * x**3
        else:
            d = h**2 / self.alpha + self.kappa * h**3
        return eps_c + (d / (1.0 - self.inverse_alpha_strain_derivative * h**2) if strain_dependence else d)

    def energy_zero_strain(self, h, eps_c: float, resummed: bool = False,
                           strain_dependence: bool = False) -> np.ndarray:
        """Two-term energy-route strain ``eps_c + h**2/(2 alpha) + kappa_E h**3`` (``resummed``,
        ``strain_dependence``: as :meth:`branch_strain`, the latter with ``1 - A' h**2 / 2``)."""
        h = np.asarray(h, dtype=float)
        if resummed:
            x = self.inner_depth(h)
            d = x**2 / (2.0 * self.alpha) + self.b * self.quadrupole_strain * x**3
        else:
            d = h**2 / (2.0 * self.alpha) + self.kappa_energy_route * h**3
        return eps_c + (d / (1.0 - 0.5 * self.inverse_alpha_strain_derivative * h**2)
                        if strain_dependence else d)


def pin_point(pattern: Pattern) -> tuple[float, float] | None:
    """Where the FE fixes the rigid vertical translation of an unsupported slab (else ``None``)."""
    return (0.25 * pattern.L, -0.5) if pattern.support == "free" else None


class _LayeredFields:
    """The interaction interface of :class:`outer.growth_fields.GrownFilm` for a layered
    :class:`outer.modes.Slab` (the functions of :mod:`outer.layer`)."""

    def __init__(self, slab):
        self.slab = slab

    def interaction_matrices(self, sources, eps, L, components):
        return interaction_matrices(sources, self.slab, eps, L, components)

    def interaction_matrix(self, sources, eps, L, component="u11"):
        return interaction_matrix(sources, self.slab, eps, L, component=component)

    def u2(self, X, source, eps, L) -> float:
        return float(source_field(np.array([[X[0]], [X[1]]], dtype=float), source, self.slab, eps, L)["u2"][0])


class _GrownFields:
    """:class:`outer.growth_fields.GrownFilm` with the point field of :class:`_LayeredFields`
    (top-face points only: the far shift's ``(L/2, 0)``; a substrate has no pin)."""

    def __init__(self, film: GrownFilm):
        self.film = film

    def interaction_matrices(self, sources, eps, L, components):
        return self.film.interaction_matrices(sources, eps, L, components)

    def interaction_matrix(self, sources, eps, L, component="u11"):
        return self.film.interaction_matrix(sources, eps, L, component)

    def u2(self, X, source, eps, L) -> float:
        if X[1] != 0.0:
            raise ParameterError("the grown film's fields are computed on its top face", parameter="X")
        return self.film.surface_field(X[0], source, eps, L, ("u2",))["u2"]


def _fields(slab):
    """The outer fields' interface of ``slab``: a layered :class:`outer.modes.Slab` or a
    :class:`outer.growth_fields.GrownFilm` (the film grown on an unstressed substrate)."""
    return _GrownFields(slab) if isinstance(slab, GrownFilm) else _LayeredFields(slab)


def _u2_sum(X, sources, fields, eps_c, L) -> float:
    return float(sum(fields.u2(X, s, eps_c, L) for s in sources))


def next_order(L: float, support: str = "sliding", faces: str = "one",
               constants: InnerConstants | None = None, alpha: float | None = None,
               cubic: bool = False, loading: str = "compression") -> NextOrderResult:
    """``kappa`` and the next-order energy coefficient of a periodic pattern of equal sulci.

    ``alpha`` may be passed if already known (it is recomputed otherwise). Uses ``constants.b``;
    if it is not a number, the quadrupole terms are NaN (``kappa_depth`` is still returned).
    ``cubic``: also the outer cubic energy's coefficient (:attr:`NextOrderResult.cubic_energy_coefficient`,
    a fraction of a second; slabs and films compressed with their substrate). ``loading='growth'``: the
    film grown on an unstressed substrate (``support`` a :class:`~outer.substrate.Substrate`; the
    outer fields of :class:`outer.growth_fields.GrownFilm`, ``eps_c`` the film's strain). Raises
    :class:`~outer.errors.ParameterError` like :func:`sulcasym.theory.alpha`.
    """
    c = load_cached_constants() if constants is None else constants
    pattern = Pattern(support=support, L=L, faces=faces, loading=loading)
    problem = pattern.problem
    if cubic and problem.growth:
        raise ParameterError("cubic = True (the outer cubic energy) is computed for compression, not "
                             "for a grown film (its Taylor coefficients are the layered slab's)",
                             parameter="cubic")
    problem.check_flat_stable(pattern.L, c.eps_c)
    slab = GrownFilm(problem.substrate) if problem.growth else pattern.slab
    result = expand(pattern, slab, pattern.sources(), pin_point(pattern), c, alpha)
    return with_cubic(result, c) if cubic else result


def with_cubic(result: NextOrderResult, constants: InnerConstants) -> NextOrderResult:
    """``result`` with the outer cubic energy's coefficient ``C_J`` and the degree-4 amplitude
    ``S_4`` filled in (what ``next_order(..., cubic=True)`` adds; the regular field's Taylor
    coefficients are fitted once for both)."""
    c = constants
    coef = pattern_taylor_coefficients(result.pattern, c.eps_c)
    J = pattern_cubic_energy(result.pattern, c.eps_c, coefficients=coef)
    return replace(result, cubic_energy_coefficient=-(c.a**2 / moment_per_amplitude(c.eps_c)) * J,
                   degree4_amplitude=c.a * float(coef[4]))


def expand(pattern, slab, dipoles: list, pin: tuple[float, float] | None, c: InnerConstants,
           alpha: float | None = None) -> NextOrderResult:
    """The next-order coefficients of equal sulci ``dipoles`` (row 0 represents all) on the
    layered ``slab`` (an :class:`outer.modes.Slab`, or an :class:`outer.growth_fields.GrownFilm`
    for the film grown on an unstressed substrate) of period ``pattern.L``; ``pin``: where the
    rigid vertical translation is fixed (unsupported slabs), else ``None``. No stability check
    here (:func:`next_order` makes it)."""
    eps_c, L = c.eps_c, pattern.L
    fields = _fields(slab)
    quads = [Source(s.x1, s.face, "quadrupole", 1.0) for s in dipoles]
    d = {k: m.sum(axis=1) for k, m in fields.interaction_matrices(dipoles, eps_c, L, ("u11", "u2", "u1111")).items()}
    M, U2, U3 = d["u11"], d["u2"], d["u1111"]
    Mq = fields.interaction_matrix(quads, eps_c, L, "u11").sum(axis=1)
    if alpha is None:
        alpha = 1.0 / (c.a * M[0])
    shift0 = _u2_sum(pin, dipoles, fields, eps_c, L) if pin else 0.0
    R = float(U2[0]) - shift0
    far = _u2_sum((0.5 * L, 0.0), dipoles, fields, eps_c, L) - shift0
    b = c.b if isinstance(c.b, (int, float)) else float("nan")
    A_prime = _inverse_alpha_slope(dipoles, fields, L, c)
    k_depth = 2.0 * c.a * R / alpha
    k_quad = 2.5 * b * float(Mq[0])
    return NextOrderResult(
        pattern=pattern, alpha=float(alpha), kappa=k_depth + k_quad, kappa_depth=k_depth,
        kappa_quadrupole=k_quad, kappa_energy_route=0.5 * k_depth + b * float(Mq[0]),
        reduced_energy_coefficient=-2.0 * b * float(Mq[0]) * alpha, surface_shift=R,
        quadrupole_strain=float(Mq[0]), far_surface_shift_coefficient=c.a * far,
        b=float(b) if not math.isnan(b) else float("nan"), inverse_alpha_strain_derivative=A_prime,
        degree3_amplitude=c.a * float(U3[0]) / degree3_coupling(eps_c))


def _inverse_alpha_slope(dipoles: list, fields, L: float, c: InnerConstants, d: float = 2.5e-3) -> float:
    """``A' = d(1/alpha)/d eps`` of the outer problem linearised about ``x_r(eps)`` (centred
    difference; ``1/alpha = a M(eps)`` with ``a`` fixed; for a grown film the film's strain,
    the substrate unstressed at every ``eps``)."""
    from .bifurcation import BifurcationSystem

    vals = []
    for e in (c.eps_c - d, c.eps_c + d):
        ce = InnerConstants(eps_c=e, a=c.a, b=c.b)
        sources = tuple(Source(s.x1, s.face, "dipole", 1.0) for s in dipoles)
        system = BifurcationSystem(sources, fields.interaction_matrix(sources, e, L, "u11"), ce, L)
        vals.append(1.0 / system.depths_squared_per_delta()[0])
    return float((vals[1] - vals[0]) / (2 * d))

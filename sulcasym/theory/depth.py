"""The crease depth at a given strain, and the strain at a given depth, from the law with every
computed term, with an error estimate and the law's range of validity.

Scaling: lengths by the reference slab thickness, strains nominal; ``h`` the depth of the top
crease tip below the homogeneous state (:data:`sulcasym.theory.next_order.DEPTH_GAUGE`).

Notes
-----
**The law.** On the energy route (the strain ``eps_0`` at which a crease of depth ``h`` costs
no energy; docs/next_order.md)

    eps_0 - eps_c = F(h) = h_in**2/(2 alpha) + b Mq h_in**3
                  + [C_J + (S_3/2)(kappa_3 + c1 ln(1/h))] h**4 + (lambda4 - l4 ln(1/h)) S_4 h**5,

``h_in = h + a R h_in**2`` (:meth:`~sulcasym.theory.next_order.NextOrderResult.inner_depth`). The
energy per sulcus at the strain ``eps`` is ``m a h_in**2 (eps - eps_c - F)`` (the dipole couples
to the uniform increment; every other term is the energy at ``eps_c``), so the equilibrium
branch ``dE/dh = 0`` is

    eps - eps_c = F + h_in F'(h) / (2 h_in'(h))

(for ``F = c x**n`` in ``x = h_in``: ``(1 + n/2) c x**n``, the two-term branch's ``h**2/alpha``
and ``(5/2) b Mq``). :meth:`CreaseLaw.strain` evaluates it; :meth:`CreaseLaw.depth` inverts it.

**Error estimate** (in the strain, then divided by ``|d eps/dh|`` for the depth): the size of
the last term kept (the ``h**5`` term, ``|(1 + 5/2) (lambda4 - l4 ln(1/h)) S_4 h**5|`` on the
branch; where ``S_4`` nearly vanishes, narrow cells, the ``h**4`` term's size times ``h/l``, ``l =
min(L/2, 1)`` the length of the regular field's Taylor series, if that is larger; the size is
that of its parts, ``(|S_3/2| (|kappa_3| + |c1| ln(1/h)) + |C_J|) h**4``, not of their sum, which
passes through zero near ``h/L = 0.06`` in narrow cells while the finite elements' residual does
not) and of the
largest term left out, the outer problem's strain dependence (``|A'| h**2 / 2`` of ``eps_0 -
eps_c``, ``|A'| h**2`` of the branch's; large for the unsupported slab near its flexural
mode, ``|A'| ~ 90 - 190`` at ``L = 2.4``, :meth:`~sulcasym.theory.next_order.NextOrderResult.energy_zero_strain`), plus the spread of the constants: ``b``, ``kappa_3`` and ``lambda4`` moved by their
cached uncertainties (each term is linear in its constant) and ``a`` by power counting (the
leading term goes as ``a``, the ``h**4`` outer cubic energy as ``a**2``, the field amplitudes
``S_3``, ``S_4`` as ``a``). ``eps_c``'s uncertainty moves every strain alike and is kept apart
(:attr:`StrainResult.eps_c_error`): a comparison with finite elements that measure their
threshold against the same ``eps_c`` leaves it out.

**Range.** The finite elements of the whole cell (docs/next_order.md, "Beyond the cubic", "Out
of sample") bear the law out to about 4% of ``h**2/|alpha|`` for ``h <= 0.05`` in every support
and face case at ``L >= 1``. In narrow cells the bottom is out of reach and the law's residual is
a function of ``h/L`` alone (docs/next_order.md, "Narrow cells and the film near the pole"):
sliding ``L = 0.5``, 0.6, 0.75 and 1 collapse onto one curve, which reaches 4% of
``h**2/|alpha|`` at ``h/L = 0.056`` and grows as ``(h/L)**2`` beyond. :func:`depth_limit` is
``min(0.05, L/18)``. Strains and depths beyond it are refused, naming it.

**Subcritical patterns** (``alpha < 0``): the branch falls below ``eps_c`` and turns at the fold
``(h_f, eps_f)`` (:meth:`CreaseLaw.fold`, the least strain a crease exists at); for ``eps_f < eps
< eps_c`` the shallower state is the barrier (unstable) and the deeper one the stable crease;
at ``eps_c`` the flat layer jumps to the depth :meth:`CreaseLaw.jump`. Fold and jump are
reported with whether they lie in the law's range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError
from outer.validate import check_real, check_strain

from ..constants import InnerConstants
from .next_order import NextOrderResult

__all__ = ["H_MAX", "H_OVER_L_MAX", "depth_limit", "CreaseLaw", "StrainResult", "DepthResult", "Turning", "crease_law",
           "EnergyRouteCheck", "energy_route_check", "record_check"]

#: The depth up to which the finite elements bear out the law with every computed term (module notes).
H_MAX = 0.05
#: The largest ``h/L`` of the law's range in narrow cells, where its residual is a function of ``h/L``
#: (module notes, "Range"; ``validation/narrow_cell_range.py``).
H_OVER_L_MAX = 1.0 / 18.0
#: The deepest state searched for a fold or a jump (reported beyond the range, never used in it).
H_SEARCH = 0.3


def depth_limit(L: float) -> float:
    """``min(0.05, L/18)``: the law's range in depth for the period ``L`` (module notes)."""
    return min(H_MAX, H_OVER_L_MAX * L)


@dataclass(frozen=True)
class StrainResult:
    """The strain on the branch at the depth ``h`` and its error estimate (``eps_error`` =
    ``truncation_error + constants_error``; ``eps_c_error`` apart, module notes);
    ``energy_zero_strain`` the energy route's ``eps_0``; ``terms`` the branch's terms at ``h``;
    ``far_surface_shift`` the surface's rise at mid-period, ``(u2 - u_r2)(L/2, 0)``, to leading order."""

    h: float
    eps: float
    eps_error: float
    truncation_error: float
    constants_error: float
    eps_c_error: float
    energy_zero_strain: float
    terms: dict
    far_surface_shift: float
    h_max: float


@dataclass(frozen=True)
class Turning:
    """A state of a subcritical branch: the fold (``h``, ``eps``) or the jump at ``eps_c``;
    ``within_range``: ``h <= h_max``."""

    h: float
    eps: float
    within_range: bool


@dataclass(frozen=True)
class DepthResult:
    """The crease at the strain ``eps``: its depth ``h +- h_error`` (``stable``: the equilibrium
    is stable, else it is the nucleation barrier of a subcritical pattern), the strain's own
    estimate at that depth (:class:`StrainResult`), the ``barrier_h`` of a subcritical pattern
    (NaN if none in range) and, for a subcritical pattern, its ``fold`` and ``jump``.
    ``h_eps_c_error`` is what ``eps_c``'s own uncertainty moves ``h`` by (apart from
    ``h_error``, as for the strain: module notes; NaN when the constants carry none)."""

    eps: float
    h: float
    h_error: float
    stable: bool
    nature: str
    at_depth: StrainResult
    barrier_h: float = float("nan")
    fold: Turning | None = None
    jump: Turning | None = None
    h_eps_c_error: float = float("nan")


@dataclass(frozen=True)
class CreaseLaw:
    """The law with every computed term for one pattern (module notes), from its
    :class:`~sulcasym.theory.next_order.NextOrderResult` with the cubic terms
    (``next_order(..., cubic=True)``) and the inner constants (``kappa3``, ``lambda4``)."""

    next_order: NextOrderResult
    constants: InnerConstants
    c1: float
    l4: float

    def __post_init__(self):
        n, c = self.next_order, self.constants
        missing = [k for k, v in (("kappa3", c.kappa3), ("lambda4", c.lambda4), ("b", c.b)) if not math.isfinite(v)]
        if missing:
            raise ParameterError(f"the inner constants ({c.source}) have no {', '.join(missing)}: the law beyond "
                                 "the cubic needs them (`sulcasym inner --recompute` computes them)",
                                 parameter="constants")
        if not (math.isfinite(n.cubic_energy_coefficient) and math.isfinite(n.degree4_amplitude)):
            raise ParameterError("next_order must carry the cubic terms (next_order(..., cubic=True))",
                                 parameter="next_order")

    @property
    def h_max(self) -> float:
        """The law's range in depth (:func:`depth_limit`)."""
        return depth_limit(self.next_order.pattern.L)

    @property
    def alpha(self) -> float:
        return self.next_order.alpha

    # -- the law ------------------------------------------------------------------------------
    def _terms(self, h, kappa3=None, lambda4=None, b=None) -> dict:
        """The energy route's terms at ``h`` (array): leading (depth relation resummed),
        quadrupole, ``h**4`` and ``h**5``."""
        n, c = self.next_order, self.constants
        kappa3 = c.kappa3 if kappa3 is None else kappa3
        lambda4 = c.lambda4 if lambda4 is None else lambda4
        b = c.b if b is None else b
        x = n.inner_depth(h)
        l4 = self.l4 * (b / c.b if c.b else 1.0)
        return {"leading": x**2 / (2.0 * n.alpha), "quadrupole": b * n.quadrupole_strain * x**3,
                "h4": n.quartic_term(h, kappa3, self.c1), "h5": n.quintic_term(h, lambda4, l4)}

    def _quartic_size(self, h) -> np.ndarray:
        """The ``h**4`` term's size from its parts, ``(|S_3/2| (|kappa_3| + |c1| ln(1/h)) + |C_J|)
        h**4``: the scale of the next term in narrow cells (module notes, "Error estimate")."""
        n, c = self.next_order, self.constants
        h = np.asarray(h, dtype=float)
        return (0.5 * abs(n.degree3_amplitude) * (abs(c.kappa3) + abs(self.c1) * np.log(1.0 / h))
                + abs(n.cubic_energy_coefficient)) * h**4

    def _F(self, h, **k) -> np.ndarray:
        return sum(self._terms(h, **k).values())

    def _branch_of(self, f, h) -> np.ndarray:
        """``f + h_in f'(h) / (2 h_in'(h))`` by centred differences (relative step 1e-5)."""
        h = np.asarray(h, dtype=float)
        d = 1e-5 * h
        x = self.next_order.inner_depth
        dx = (x(h + d) - x(h - d)) / (2 * d)
        return f(h) + x(h) * (f(h + d) - f(h - d)) / (2 * d) / (2.0 * dx)

    def branch_strain(self, h) -> np.ndarray:
        """``eps`` on the equilibrium branch at the depths ``h`` (no range check)."""
        return self.constants.eps_c + self._branch_of(self._F, h)

    def energy_zero_strain(self, h) -> np.ndarray:
        """``eps_0`` of the energy route at the depths ``h`` (no range check)."""
        return self.constants.eps_c + self._F(np.asarray(h, dtype=float))

    def errors(self, h, route: str = "branch") -> tuple:
        """``(truncation, constants)`` error estimates of the strain at ``h`` on ``route``
        (``'branch'`` or ``'energy'``; module notes)."""
        h = np.asarray(h, dtype=float)
        c, u = self.constants, self.constants.uncertainty
        op = (lambda f: self._branch_of(f, h)) if route == "branch" else (lambda f: f(h))
        ell = min(0.5 * self.next_order.pattern.L, 1.0)
        trunc = np.maximum(np.abs(op(lambda y: self._terms(y)["h5"])), np.abs(op(self._quartic_size)) * h / ell)
        # the outer problem's strain dependence, not kept: delta (1 - A' h**2 / 2) on the energy
        # route, delta (1 - A' h**2) on the branch (NextOrderResult.energy_zero_strain)
        share = 1.0 if route == "branch" else 0.5
        trunc = trunc + share * abs(self.next_order.inverse_alpha_strain_derivative) * h**2 * np.abs(op(self._F))
        cons = np.zeros_like(h)
        for name, value in (("b", c.b), ("kappa3", c.kappa3), ("lambda4", c.lambda4)):
            du = u.get(name, float("nan"))
            if math.isfinite(du) and du > 0:
                cons = cons + np.abs(op(lambda y: self._F(y, **{name: value + du})) - op(self._F))
        da = u.get("a", float("nan"))
        if math.isfinite(da) and da > 0:
            power = {"leading": 1.0, "quadrupole": 0.0, "h4": 1.0, "h5": 1.0}
            for k, p in power.items():
                cons = cons + p * abs(da / c.a) * np.abs(op(lambda y: self._terms(y)[k]))
            cons = cons + abs(da / c.a) * np.abs(op(lambda y: np.full_like(y, self.next_order.cubic_energy_coefficient)
                                                    * y**4))  # C_J goes as a**2: one more power
        return trunc, cons

    # -- the user's questions -----------------------------------------------------------------
    def _check_depth(self, h, name: str = "h") -> float:
        h = check_real(h, name, lo=0.0, reason="a crease depth in slab thicknesses")
        if not h > 0:
            raise ParameterError(f"{name} = {h:g} must be a positive depth", parameter=name)
        if h > self.h_max:
            raise ParameterError(f"{name} = {h:g} is beyond the law's range h <= {self.h_max:g} at L = "
                                 f"{self.next_order.pattern.L:g} (where the finite elements bear it out; "
                                 "docs/next_order.md)", parameter=name)
        return h

    def strain(self, h: float) -> StrainResult:
        """The strain at which the crease is ``h`` deep (on the equilibrium branch), with its
        error estimate; refuses ``h`` beyond :attr:`h_max`."""
        h = self._check_depth(h)
        hh = np.array([h])
        tr, co = (float(v[0]) for v in self.errors(hh))
        terms = {k: float(self._branch_of(lambda y, k=k: self._terms(y)[k], hh)[0]) for k in self._terms(hh)}
        return StrainResult(h=h, eps=float(self.branch_strain(hh)[0]), eps_error=tr + co, truncation_error=tr,
                            constants_error=co, eps_c_error=float(self.constants.uncertainty.get("eps_c", math.nan)),
                            energy_zero_strain=float(self.energy_zero_strain(hh)[0]), terms=terms,
                            far_surface_shift=self.next_order.far_surface_shift_coefficient * h**2, h_max=self.h_max)

    def _grid(self, hi: float) -> tuple:
        h = np.geomspace(1e-7, hi, 4000)
        with np.errstate(invalid="ignore"):
            return h, self.branch_strain(h)

    def _roots(self, eps: float, hi: float) -> list:
        """Depths ``h <= hi`` on the branch at ``eps`` (sign changes on a grid, then bisection)."""
        h, e = self._grid(hi)
        g = e - eps
        out = []
        for i in np.nonzero(np.isfinite(g[:-1]) & np.isfinite(g[1:]) & (np.sign(g[:-1]) != np.sign(g[1:])))[0]:
            lo, up = h[i], h[i + 1]
            for _ in range(80):
                mid = 0.5 * (lo + up)
                if np.sign(self.branch_strain(np.array([mid]))[0] - eps) == np.sign(g[i]):
                    lo = mid
                else:
                    up = mid
            out.append(0.5 * (lo + up))
        return out

    def fold(self) -> Turning | None:
        """The fold of a subcritical branch (``None`` if supercritical, or none up to ``h = 0.3``)."""
        if self.alpha > 0:
            return None
        h, e = self._grid(H_SEARCH)
        ok = np.isfinite(e)
        i = int(np.argmin(np.where(ok, e, np.inf)))
        if i == 0 or i >= np.count_nonzero(ok) - 1:
            return None
        return Turning(h=float(h[i]), eps=float(e[i]), within_range=bool(h[i] <= self.h_max))

    def jump(self) -> Turning | None:
        """The depth a subcritical pattern jumps to at ``eps_c`` (the branch's return to it)."""
        if self.alpha > 0:
            return None
        roots = [r for r in self._roots(self.constants.eps_c, H_SEARCH) if r > 1e-5]
        return Turning(h=roots[0], eps=self.constants.eps_c, within_range=bool(roots[0] <= self.h_max)) if roots else None

    def depth(self, eps: float) -> DepthResult:
        """The crease depth at the strain ``eps`` on the branch, with its error (module notes).

        A supercritical pattern has one crease, ``eps > eps_c``. A subcritical one has, in the
        law's range, the barrier state for ``eps < eps_c`` and the stable crease where the
        branch rises again. Strains whose crease lies beyond the range, or at which no crease
        exists, are refused with the range (or the fold) named.
        """
        eps = check_strain(eps, "eps")
        c, L = self.constants, self.next_order.pattern.L
        hm = self.h_max
        eps_top = float(self.branch_strain(np.array([hm]))[0])
        rng = f"h <= {hm:g} at L = {L:g}, i.e. eps <= {eps_top:.6g} on this branch"
        roots = self._roots(eps, hm)
        if self.alpha > 0:
            if eps <= c.eps_c:
                raise ParameterError(f"eps = {eps:g} is at or below eps_c = {c.eps_c:.6g}: a supercritical "
                                     "pattern has no crease there", parameter="eps")
            if not roots:
                raise ParameterError(f"eps = {eps:g} gives a crease beyond the law's range ({rng}; the finite "
                                     "elements bear it out there)", parameter="eps")
            return self._result(eps, roots[0], True, "supercritical")
        fold, jump = self.fold(), self.jump()
        where = (f"the fold at h = {fold.h:.3g} and the strain {fold.eps:.6g}" if fold else "no fold up to h = 0.3") + (
            f", the jump at eps_c to h = {jump.h:.3g}" if jump else "")
        if not roots:
            beyond = "" if fold is None or fold.within_range else ", extrapolated beyond the law's range"
            if eps < c.eps_c and fold is not None and eps < fold.eps:
                raise ParameterError(f"eps = {eps:g} is below the fold of the subcritical branch (h = {fold.h:.3g} at "
                                     f"the strain {fold.eps:.6g}{beyond}): no crease exists there", parameter="eps")
            if eps >= c.eps_c:
                to = f" to h = {jump.h:.3g} (extrapolated)" if jump else ""
                raise ParameterError(f"eps = {eps:g} is above eps_c = {c.eps_c:.6g}: a subcritical crease has jumped"
                                     f"{to}, beyond the law's range h <= {hm:g}", parameter="eps")
            raise ParameterError(f"eps = {eps:g}: the barrier crease of this subcritical pattern lies beyond the "
                                 f"law's range h <= {hm:g} ({where}; extrapolated)", parameter="eps")
        # on a subcritical branch the shallower root is the barrier, a root past the fold stable
        stable = [r for r in roots if fold is not None and r > fold.h]
        barrier = [r for r in roots if fold is None or r <= fold.h]
        h, is_stable = (stable[0], True) if stable else (barrier[0], False)
        return self._result(eps, h, is_stable, "subcritical", barrier[0] if barrier else float("nan"), fold, jump)

    def _result(self, eps, h, stable, nature, barrier=float("nan"), fold=None, jump=None) -> DepthResult:
        s = self.strain(h)
        d = 1e-4 * h
        slope = float(np.diff(self.branch_strain(np.array([h - d, h + d])))[0] / (2 * d))
        per_strain = 1.0 / abs(slope) if slope else math.inf
        return DepthResult(eps=eps, h=h, h_error=s.eps_error * per_strain, stable=stable,
                           nature=nature, at_depth=s, barrier_h=barrier, fold=fold, jump=jump,
                           h_eps_c_error=s.eps_c_error * per_strain)


def crease_law(next_order: NextOrderResult, constants: InnerConstants) -> CreaseLaw:
    """The :class:`CreaseLaw` of a pattern: ``next_order`` with its cubic terms filled in
    (:func:`~sulcasym.theory.next_order.with_cubic`) and the derived log coefficients."""
    from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient

    from .next_order import with_cubic

    n = next_order if math.isfinite(next_order.cubic_energy_coefficient) else with_cubic(next_order, constants)
    return CreaseLaw(n, constants, degree3_log_slope(constants.a, constants.eps_c),
                     degree4_log_coefficient(constants.b, constants.eps_c))


@dataclass(frozen=True)
class EnergyRouteCheck:
    """The energy route of a finite-element branch against the law at its depths ``h <=
    h_max``: ``residual = eps_0(FE) - offset - law`` and its ``error`` estimate (truncation +
    constants, :meth:`CreaseLaw.errors`); ``offset`` the FE's own threshold error; ``unit`` is
    ``h**2/|alpha|``; ``depth_residual`` and ``depth_error`` the same in the depth (divided by
    ``d eps_0/dh``)."""

    h: np.ndarray
    eps0: np.ndarray
    law: np.ndarray
    error: np.ndarray
    offset: float
    unit: np.ndarray
    depth_residual: np.ndarray
    depth_error: np.ndarray

    @property
    def residual(self) -> np.ndarray:
        return self.eps0 - self.offset - self.law

    @property
    def worst_ratio(self) -> float:
        """``max |residual| / error``: at most 1 when every point is within its estimate."""
        return float(np.max(np.abs(self.residual) / self.error))


def energy_route_check(law: CreaseLaw, h, eps0, offset: float | None = None) -> EnergyRouteCheck:
    """Compare a finite-element branch's energy route (depths ``h``, strains ``eps0``) with
    ``law`` at its points ``h <= law.h_max``. ``offset``: the FE's error of the threshold at its
    tip mesh (``eps_c`` of the FE minus the law's); ``None``: fitted, the error-weighted mean of
    the differences (one constant)."""
    h, eps0 = np.asarray(h, dtype=float), np.asarray(eps0, dtype=float)
    m = np.isfinite(h) & np.isfinite(eps0) & (h > 0) & (h <= law.h_max + 1e-12)
    h, eps0 = h[m], eps0[m]
    model = law.energy_zero_strain(h)
    tr, co = law.errors(h, route="energy")
    err = tr + co
    if offset is None:
        w = 1.0 / err**2
        offset = float(np.sum(w * (eps0 - model)) / np.sum(w))
    d = 1e-4 * h
    slope = (law.energy_zero_strain(h + d) - law.energy_zero_strain(h - d)) / (2 * d)
    res = eps0 - offset - model
    return EnergyRouteCheck(h=h, eps0=eps0, law=model, error=err, offset=float(offset),
                            unit=h**2 / abs(law.alpha), depth_residual=res / np.abs(slope),
                            depth_error=err / np.abs(slope))


def record_check(record: dict, law: CreaseLaw) -> EnergyRouteCheck:
    """:func:`energy_route_check` of a ``sulcasym simulate --json`` record (its branch's ``h``
    and ``eps_energy_zero``) against ``law`` (the record's pattern:
    ``sulcasym.alpha(L, support, faces).crease_law``), with the FE threshold of its tip mesh as the
    offset where the record has one (``eps_c_fe_tip_mesh``, the pooled value of
    ``inner/data/slab_tip_thresholds.json``), else fitted."""
    p = law.next_order.pattern
    if (record["support"], float(record["L"]), record["faces"]) != (p.support, p.L, p.faces):
        raise ParameterError(f"record of {record['support']} L = {record['L']} ({record['faces']}) against the law of "
                             f"{p.support} L = {p.L:g} ({p.faces})", parameter="record")
    h = np.array([q.get("h", np.nan) for q in record["branch"]], dtype=float)
    eps0 = np.array([np.nan if q.get("eps_energy_zero") is None else q["eps_energy_zero"]
                     for q in record["branch"]], dtype=float)
    tip = record.get("eps_c_fe_tip_mesh")
    offset = tip - law.constants.eps_c if isinstance(tip, (int, float)) and math.isfinite(tip) else None
    return energy_route_check(law, h, eps0, offset)

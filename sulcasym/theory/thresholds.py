"""The linear thresholds of the flat layer: Biot's strain, the buckling (or wrinkling) strain
of a period, and the lowest threshold over all periods.

Scaling: lengths by the reference thickness of the top layer; strains nominal; ``L`` the
reference period, harmonics ``k_n = 2 pi n / L``.

Notes
-----
Biot's surface instability ``eps_B`` of the half-space (:func:`outer.biot.eps_biot`) bounds the
flat state of every layer. Below it, :meth:`outer.problem.Problem.buckling` finds the lowest
threshold over the first harmonics of the period. Over all periods: a supported slab has no
threshold below ``eps_B``; an unsupported slab buckles flexurally at a strain that vanishes as
``L -> inf`` (Euler: ``pi**2 / (3 L**2)``); a film's lowest wrinkling strain and its period
come from :func:`outer.substrate.critical_wrinkling` (Biot's, at vanishing wavelength, for a
substrate at least as stiff as the film).
"""

from __future__ import annotations

from dataclasses import dataclass

from outer.biot import eps_biot
from outer.errors import ParameterError
from outer.problem import Problem
from outer.substrate import Substrate
from outer.thresholds import Threshold
from outer.validate import check_int, check_period

__all__ = ["LinearThresholds", "linear_thresholds", "StiffeningThresholds", "gent_thresholds",
           "N_HARMONICS"]

#: Harmonics of the period searched by default.
N_HARMONICS = 8


@dataclass(frozen=True)
class LinearThresholds:
    """Biot's strain, the lowest threshold of one period and over all periods.

    ``buckling`` is ``None`` if no harmonic ``n <= harmonics`` has a threshold below Biot's.
    ``lowest_eps``/``lowest_L``: the lowest threshold over all periods and its period (``None``
    for ``L``: at vanishing wavelength, Biot's, or at infinite period); ``lowest_note`` says
    which.
    """

    problem: Problem
    L: float
    eps_biot: float
    buckling: Threshold | None
    harmonics: int
    lowest_eps: float
    lowest_L: float | None
    lowest_note: str

    def to_json(self) -> dict:
        """The thresholds as JSON fields (the same keys for every support)."""
        t = self.buckling
        p = self.problem.to_json()
        notes = dict(p.pop("notes", {}))
        if t is None:
            notes["buckling_strain"] = notes["buckling_mode"] = (
                f"no linear instability of the flat layer below eps_B (harmonics n <= {self.harmonics})")
        lowest = {"eps": self.lowest_eps, "L": self.lowest_L, "note": self.lowest_note}
        if self.lowest_L is None:
            lowest["notes"] = {"L": self.lowest_note}
        if self.problem.growth:  # the film's strains with their growth ratios g = 1 / (1 - eps)
            p["growth_ratio"] = {"buckling": None if t is None else 1.0 / (1.0 - t.eps),
                                 "lowest_over_periods": 1.0 / (1.0 - self.lowest_eps),
                                 "biot": 1.0 / (1.0 - self.eps_biot)}
            if t is None:
                p["growth_ratio"]["notes"] = {"buckling": "no linear instability below eps_B"}
        out = {**p, "L": self.L, "eps_biot": self.eps_biot,
               "buckling_strain": None if t is None else t.eps,
               "buckling_mode": None if t is None else {"k": t.k, "family": t.family},
               "lowest_over_periods": lowest,
               "searched": {"eps_max": self.eps_biot, "harmonics": self.harmonics}}
        if notes:
            out["notes"] = notes
        return out


def linear_thresholds(L: float, support: str | Substrate = "sliding",
                      harmonics: int = N_HARMONICS, loading: str = "compression",
                      material="neo-hookean") -> LinearThresholds:
    """The linear thresholds of the flat layer of period ``L`` (see the module).

    Parameters
    ----------
    L
        Reference period, ``1e-3 <= L <= 1e3``.
    support
        A slab support or a :class:`~outer.substrate.Substrate`.
    harmonics
        Harmonics searched, ``1 <= harmonics <= 1000``.
    loading
        ``'compression'`` or ``'growth'`` (a film grown on an unstressed substrate; every
        strain is then the film's, with its growth ratio ``g = 1 / (1 - eps)`` in the JSON).
    material
        ``'neo-hookean'`` or a law of :mod:`outer.material`; for a strain-stiffening law
        (``Gent(Jm)``, finite ``Jm``) the result is Biot's strain of its half-space, its
        restabilisation, the lock-up strain and the slab's own thresholds
        (:func:`gent_thresholds`).
    """
    problem = Problem(support, "one", loading, material)
    if not problem.neo_hookean:
        return gent_thresholds(L, problem, harmonics)
    L = check_period(L)
    harmonics = check_int(harmonics, "harmonics", lo=1, hi=1000, reason="harmonics of the period searched")
    eb = eps_biot()
    t = problem.buckling(L, harmonics)
    s = problem.substrate
    if s is not None:
        w = problem.critical_wrinkling()
        low = (w.eps, None, "Biot's, at vanishing wavelength") if w.at_biot else (
            w.eps, w.L, "the film's lowest wrinkling strain")
    elif problem.support == "free":
        low = (0.0, None, "flexural buckling, vanishing as L -> inf (Euler: pi^2 / (3 L^2))")
    else:
        low = (eb, None, "Biot's, at vanishing wavelength: a supported slab has no lower threshold")
    return LinearThresholds(problem, L, eb, t, harmonics, *low)


@dataclass(frozen=True)
class StiffeningThresholds:
    """The thresholds of a strain-stiffening slab: Biot's strain of its half-space (``None`` if
    it stays stable up to lock-up), the strain at which that surface is stable again, the lock-up
    strain of the loading (:func:`outer.material_biot.surface_instability`), and the slab's own
    lowest threshold of the period over the first harmonics
    (:func:`outer.material_layer.layer_buckling_strain`), searched below ``eps_max`` (Biot's
    strain where it exists, else lock-up; ``searched_to`` says which), with ``buckling_restable``
    the strain at which that mode is stable again before lock-up (``None`` if it is not, or if
    there is no buckling; :func:`outer.material_layer.mode_restabilisation`).

    ``lowest_eps``/``lowest_L``/``lowest_note``: the lowest threshold over all periods, as in
    :class:`LinearThresholds` (``lowest_eps`` ``None`` for a supported slab whose half-space
    stays stable up to lock-up: no threshold at vanishing wavelength).
    """

    problem: Problem
    L: float
    eps_biot: float | None
    eps_restable: float | None
    eps_lockup: float
    reason: str
    buckling: Threshold | None = None
    buckling_restable: float | None = None
    harmonics: int = N_HARMONICS
    eps_max: float | None = None
    searched_to: str = ""
    lowest_eps: float | None = None
    lowest_L: float | None = None
    lowest_note: str = ""

    def to_json(self) -> dict:
        """The thresholds as JSON fields (``null`` values with their reasons in ``notes``)."""
        t = self.buckling
        p = self.problem.to_json()
        notes = dict(p.pop("notes", {}))
        if t is None:
            below = "eps_B" if self.searched_to == "eps_B" else "lock-up"
            notes["buckling_strain"] = notes["buckling_mode"] = (
                f"no linear instability of the flat layer below {below} (harmonics n <= {self.harmonics})")
        if self.buckling_restable is None:
            notes["buckling_restable"] = ("no buckling below the bound searched" if t is None else
                                          "the buckling mode stays unstable up to lock-up")
        if self.eps_biot is None:
            notes["eps_biot"] = self.reason
        if self.eps_restable is None:
            notes["eps_restable"] = ("the surface is not unstable below lock-up" if self.eps_biot is None
                                     else "the surface stays unstable up to lock-up")
        lowest = {"eps": self.lowest_eps, "L": self.lowest_L, "note": self.lowest_note}
        if self.lowest_L is None:
            lowest["notes"] = {"L": self.lowest_note}
        if self.lowest_eps is None:
            lowest["notes"]["eps"] = self.lowest_note
        return {**p, "L": self.L, "eps_biot": self.eps_biot, "eps_restable": self.eps_restable,
                "eps_lockup": self.eps_lockup,
                "buckling_strain": None if t is None else t.eps,
                "buckling_mode": None if t is None else {"k": t.k, "family": t.family},
                "buckling_restable": self.buckling_restable,
                "lowest_over_periods": lowest,
                "searched": {"eps_max": self.eps_max, "bound": self.searched_to,
                             "harmonics": self.harmonics},
                "notes": notes}


def gent_thresholds(L: float, problem: Problem, harmonics: int = N_HARMONICS) -> StiffeningThresholds:
    """The thresholds of a strain-stiffening slab (see :class:`StiffeningThresholds`); a film on
    a substrate of such a material is refused (not computed yet)."""
    from outer.material_biot import surface_instability
    from outer.material_layer import layer_buckling_strain, mode_restabilisation, search_bound

    if problem.substrate is not None:
        raise ParameterError("a film of a strain-stiffening material is not computed yet (for the "
                             "slab supports: the slab's thresholds)", parameter="material")
    L = check_period(L)
    harmonics = check_int(harmonics, "harmonics", lo=1, hi=1000, reason="harmonics of the period searched")
    s = surface_instability(problem.material)
    eps_max, bound = search_bound(problem.material)
    t = layer_buckling_strain(problem.material, problem.support, L, harmonics, eps_max)
    again = None if t is None else mode_restabilisation(problem.material, t, problem.support)
    if problem.support == "free":
        low = (0.0, None, "flexural buckling, vanishing as L -> inf (Euler: pi^2 / (3 L^2))")
    elif s.eps_B is not None:
        low = (s.eps_B, None, "Biot's, at vanishing wavelength: a supported slab has no lower threshold")
    else:
        low = (None, None, "no threshold at vanishing wavelength: the half-space stays stable up to "
                           "lock-up (each period's own threshold is buckling_strain)")
    return StiffeningThresholds(problem, L, s.eps_B, s.eps_R, s.eps_lock, s.reason, t, again, harmonics,
                                eps_max, bound, *low)

"""The period selected at onset: the minimum of the reduced energy ``Delta E~(L)``.

Scaling: lengths by the reference thickness of the top layer; ``L`` the reference period,
``(1 - eps_c) L`` the Eulerian one.

Notes
-----
The search runs over the periods of ``L_range`` at which the flat layer is still stable at
``eps_c`` (:meth:`outer.problem.Problem.stable_windows`: all of them for a supported slab, those
below the longest stable period for an unsupported one, the stability windows of a film): a log
grid of about ``n_grid`` periods per window, then bounded Brent refinement about the grid's
minimum. Two outcomes select nothing, and are said so rather than returned as a period:

- ``alpha`` changes sign in a window: a pole of ``alpha``, where ``Delta E~`` is unbounded
  (:func:`sulcasym.theory.energy.refuse_sign_change`, a :class:`~outer.errors.ParameterError`);
- the minimum lies on an edge of the search (the energy still falls beyond it): a
  :class:`NoSelection` naming the edge, the direction the energy falls and what would widen
  the search. An edge of the range given is no selection; nor is the edge of a stability
  window, where the flat layer has buckled before it creases.

A film's curve is evaluated in one batched modal solve (:func:`sulcasym.theory.film.film_curve`),
a slab's period by period through :func:`sulcasym.theory.alpha`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError, SulcasymError
from outer.minimize import minimize_bounded
from outer.problem import L_RANGE, Problem
from outer.substrate import Substrate
from outer.validate import check_int, check_period, check_sequence

from ..constants import InnerConstants
from .energy import refuse_sign_change
from .film import film_curve, window_grid
from .patterns import alpha_curve, constants_or_cache, nature_of

__all__ = ["WavelengthResult", "NoSelection", "select_wavelength", "energy_curve"]

@dataclass(frozen=True)
class WavelengthResult:
    """The period minimising ``Delta E~``, with the search that found it.

    ``windows`` are the stable period windows searched (for a supported slab the whole range).
    """

    problem: Problem
    L: float
    L_eulerian: float
    alpha: float
    reduced_energy: float
    constants: InnerConstants
    search_range: tuple
    windows: tuple

    @property
    def support(self):
        """The support of :attr:`problem`."""
        return self.problem.support

    @property
    def faces(self) -> str:
        """The faces of :attr:`problem`."""
        return self.problem.faces

    @property
    def nature(self) -> str:
        """``'supercritical'`` (``alpha > 0``) or ``'subcritical'``."""
        return nature_of(self.alpha)


class NoSelection(SulcasymError):
    """No period is selected in the search: the reduced energy is lowest on an edge.

    Attributes
    ----------
    edge
        ``'L_min'`` or ``'L_max'`` (an end of the range given) or ``'stability'`` (the end of a
        window of periods at which the flat layer is still stable at ``eps_c``).
    L, alpha, reduced_energy
        The period at that edge and the values there (not a selection).
    search_range, windows
        The range and the stable windows searched.
    """

    def __init__(self, message: str, *, edge: str, L: float, alpha: float, reduced_energy: float,
                 search_range: tuple, windows: tuple):
        super().__init__(message)
        self.edge, self.L, self.alpha, self.reduced_energy = edge, L, alpha, reduced_energy
        self.search_range, self.windows = search_range, windows

    def to_json(self) -> dict:
        """The edge and its values, as JSON fields."""
        return {"selected": False, "edge": self.edge, "edge_L": self.L, "edge_alpha": self.alpha,
                "edge_reduced_energy": self.reduced_energy, "search_range": list(self.search_range),
                "stable_windows": [list(w) for w in self.windows]}


def energy_curve(problem: Problem, Ls, constants: InnerConstants) -> tuple[np.ndarray, np.ndarray]:
    """``(alpha, Delta E~)`` at the periods ``Ls``, all inside the problem's stable windows
    (the caller's check): one batched solve for a film, :func:`alpha_curve` for a slab (batched
    too, with its stability check, for one sulcus a period)."""
    if problem.substrate is not None:
        return film_curve(Ls, problem.substrate, constants, problem.loading)
    rs = alpha_curve([float(L) for L in Ls], problem.support, problem.faces, constants)
    return np.array([r.alpha for r in rs]), np.array([r.reduced_energy for r in rs])


def _range(L_range) -> tuple[float, float]:
    if L_range is None:
        return L_RANGE
    pair = check_sequence(L_range, "L_range", length=2, what="periods (L_min, L_max)")
    lo, hi = check_period(pair[0], "L_min"), check_period(pair[1], "L_max")
    if not lo < hi:
        raise ParameterError(f"L_min = {lo:g} must be below L_max = {hi:g}", parameter="L_min")
    return lo, hi


def _check_windows(windows, lo: float, hi: float) -> list:
    """Stable windows given by the caller: non-empty, each a pair of periods ``a < b`` in the
    search range ``[lo, hi]``."""
    def window(w, name):
        a, b = check_sequence(w, name, check_period, length=2, what="periods (start, end)")
        if not (lo <= a < b <= hi):
            raise ParameterError(f"{name} = ({a:g}, {b:g}) must satisfy L_min = {lo:g} <= start "
                                 f"< end <= L_max = {hi:g}", parameter="windows")
        return a, b

    return list(check_sequence(windows, "windows", window,
                               what="stable windows (None: computed here)"))


def _windows(problem: Problem, eps_c: float, lo: float, hi: float) -> list:
    if problem.substrate is None and problem.support == "free":
        # the unsupported slab's longest stable period, kept 0.1% off (the response diverges)
        from .patterns import longest_stable_period

        top = min(hi, 0.999 * longest_stable_period(problem.support, eps_c))
        return [(lo, top)] if lo < top else []
    return problem.stable_windows(eps_c, lo, hi)


def select_wavelength(support: str | Substrate = "sliding", faces: str = "one",
                      constants: InnerConstants | None = None,
                      L_range: tuple[float, float] | None = None,
                      n_grid: int = 80, windows: list | None = None,
                      loading: str = "compression") -> WavelengthResult:
    """The period minimising ``Delta E~(L)`` over the stable periods of ``L_range``.

    Parameters
    ----------
    support, faces
        The problem (:class:`outer.problem.Problem`): a slab support or a
        :class:`~outer.substrate.Substrate`.
    constants
        Inner constants (default: the package cache).
    L_range
        ``(L_min, L_max)``, default ``L_RANGE = (0.25, 12)`` thicknesses.
    n_grid
        Grid points over the range, ``3 <= n_grid <= 1000``.
    windows
        The stable windows of the range at ``eps_c``, if already computed
        (:meth:`outer.problem.Problem.stable_windows`).
    loading
        ``'compression'`` or ``'growth'`` (a film grown on an unstressed substrate).

    Returns
    -------
    WavelengthResult

    Raises
    ------
    NoSelection
        If the minimum lies on an edge of the search (see the module notes).
    ParameterError
        For invalid input, if no period of the range is flat at ``eps_c``, or if ``alpha``
        changes sign in a window (a pole: no period is selected at this order).
    """
    problem = Problem(support, faces, loading)
    n_grid = check_int(n_grid, "n_grid", lo=3, hi=1000,
                       reason="at least one interior point to refine; the cost is one alpha per point")
    c = constants_or_cache(constants)
    lo, hi = _range(L_range)
    if windows is None:
        windows = _windows(problem, c.eps_c, lo, hi)
    else:
        windows = _check_windows(windows, lo, hi)
    if not windows:
        elsewhere = _windows(problem, c.eps_c, *L_RANGE)
        where = ", ".join(f"{a:.5g} < L < {b:.5g}" for a, b in elsewhere) or "none"
        raise ParameterError(
            f"no period in L_min = {lo:g} <= L <= L_max = {hi:g} is flat at eps_c = {c.eps_c:.6f}: "
            f"the {problem.describe()} has buckled there first; valid: a search range in the "
            f"stable periods ({where} in {L_RANGE[0]:g} <= L <= {L_RANGE[1]:g})", parameter="L_range")
    best = None
    for a, b in windows:
        grid = window_grid(a, b, lo, b if problem.substrate is None else hi, n_grid)
        alphas, energy = energy_curve(problem, grid, c)
        refuse_sign_change(grid, alphas, problem.describe(),
                           "restrict the search range to one side of it, or compute alpha at "
                           "chosen periods", parameter="L_range")
        i = int(np.argmin(energy))
        if best is None or energy[i] < best[0]:
            best = (energy[i], i, grid)
    _, i, grid = best
    if i in (0, grid.size - 1):
        raise _no_selection(problem, c, grid, i, lo, hi, windows)
    L_best = float(minimize_bounded(lambda L: energy_curve(problem, [L], c)[1][0],
                                    grid[i - 1], grid[i + 1], xatol=1e-6, maxiter=200)[0])
    a_best, e_best = energy_curve(problem, [L_best], c)
    return WavelengthResult(problem, L_best, (1 - c.eps_c) * L_best, float(a_best[0]),
                            float(e_best[0]), c, (float(lo), float(hi)),
                            tuple((float(a), float(b)) for a, b in windows))


def _pole_beyond(problem, c, edge: float, far: float, n: int = 41) -> float | None:
    """The nearest period between ``edge`` and ``far`` at which ``alpha`` changes sign (the
    geometric midpoint of the two samples of ``n``), or None."""
    Ls = np.geomspace(edge, far, n)
    try:
        a, _ = energy_curve(problem, Ls, c)
    except ParameterError:  # beyond a stable window: no pole to name
        return None
    s = np.sign(a)
    j = np.nonzero((s[1:] != s[:-1]) & np.isfinite(a[1:]) & np.isfinite(a[:-1]))[0]
    return float(np.sqrt(Ls[j[0]] * Ls[j[0] + 1])) if j.size else None


def _no_selection(problem, c, grid, i, lo, hi, windows) -> NoSelection:
    L_edge = float(grid[i])
    a_edge, e_edge = energy_curve(problem, [L_edge], c)
    energy, a_edge = float(e_edge[0]), float(a_edge[0])
    if i == 0 and L_edge == lo:
        pole = _pole_beyond(problem, c, lo, lo / 2)
        edge, way = "L_min", (f"toward shorter periods, below L_min = {lo:g}; lower L_min to widen "
                              "the search" if pole is None else
                              f"toward shorter periods, to a pole of alpha near L = {pole:.4g} (alpha changes "
                              "sign there): a wider range meets the pole, where no period is selected")
    elif i == grid.size - 1 and L_edge == hi:
        pole = _pole_beyond(problem, c, hi, 2 * hi)
        edge, way = "L_max", (f"toward longer periods, above L_max = {hi:g}; raise L_max to widen "
                              "the search" if pole is None else
                              f"toward longer periods, to a pole of alpha near L = {pole:.4g} (alpha changes "
                              "sign there): a wider range meets the pole, where no period is selected")
    else:
        edge = "stability"
        way = (f"toward L = {L_edge:.5g}, the end of the periods at which the flat layer is still "
               f"stable at eps_c = {c.eps_c:.6f}: beyond it the layer buckles before it creases, "
               "and no wider range helps")
    msg = (f"no period is selected for the {problem.describe()} in {lo:g} <= L <= {hi:g}: the "
           f"reduced energy is lowest at the edge L = {L_edge:.5g} (Delta E~ = {energy:.5g}, "
           f"alpha = {a_edge:.5g}) and still falls {way}")
    return NoSelection(msg, edge=edge, L=L_edge, alpha=a_edge, reduced_energy=energy,
                       search_range=(float(lo), float(hi)),
                       windows=tuple((float(a), float(b)) for a, b in windows))

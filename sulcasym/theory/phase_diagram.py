"""Phase diagram of a film on a compliant substrate: creases or wrinkles first, and the nature
and spacing of the creases, against the modulus ratio ``R = mu_substrate / mu_film``.

Scaling: lengths by the reference film thickness, strains nominal; ``D`` the substrate depth
(``None``: a half-space).

Notes
-----
Under increasing compression the flat bilayer either creases at ``eps_c`` (the inner constant:
the crease is small against the film) or wrinkles at the minimal wrinkling strain ``eps_w``
(:func:`outer.substrate.critical_wrinkling`), whichever is lower; they are equal at ``R*``
(:func:`outer.substrate.critical_modulus_ratio`). For each ``R`` the creases are then described
at ``eps_c`` over the periods where the flat bilayer is still flat
(:func:`sulcasym.theory.select_wavelength`):

- ``selection = 'interior'``: the period ``L*`` minimising ``Delta E~`` lies inside the stable
  window; ``nature`` is the sign of ``alpha(L*)``.
- ``selection = 'range'`` or ``'stability'``: no period is selected, the energy is lowest on the
  edge of the search range or of the stable window (:class:`sulcasym.theory.NoSelection`);
  ``L_star`` is that edge, with ``alpha`` and the nature there.
- ``selection = 'pole'``: ``alpha`` changes sign in the stable window (soft substrates). There
  ``1/alpha`` crosses zero at ``L_p`` and ``Delta E~ -> -inf`` as ``L -> L_p`` from the
  supercritical side, so the leading order selects ``L* = L_p`` but cannot tell the nature
  (``'indeterminate'``, ``alpha`` reported as ``None``): it is set by the next order in ``h``.

Each ratio is computed or refused on its own: a ratio whose computation fails (a root that
does not converge, no stable period) is listed in ``refused`` with its reason, and the other
rows stand; ``R*`` is ``None`` with the reason in ``R_star_note`` (JSON: ``notes``) when it
cannot be found.
A ``None`` field of a row has its reason in the row's ``notes``.

For ``R < R*`` the crease columns describe creases in cells short enough that the flat state
survives to ``eps_c``; an unconstrained film has wrinkled before.

Runtime: about 0.2 s per modulus ratio plus about 2 s for ``R*`` on an idle core.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from outer.errors import ParameterError, SulcasymError
from outer.substrate import Substrate, critical_modulus_ratio
from outer.validate import check_modulus_ratio, check_sequence, check_substrate_depth

from outer.problem import L_RANGE, Problem

from ..constants import InnerConstants
from .film import alpha_poles
from .patterns import constants_or_cache, nature_of
from .wavelength import NoSelection, select_wavelength

__all__ = ["PhaseRow", "PhaseDiagram", "phase_row", "phase_diagram", "DEFAULT_RATIOS"]

#: Default modulus ratios: 25 on a log scale from 0.05 to 20.
DEFAULT_RATIOS = tuple(float(r) for r in np.geomspace(0.05, 20.0, 25))


@dataclass(frozen=True)
class PhaseRow:
    """One modulus ratio: the first instability and the creases at ``eps_c``.

    ``strain`` is ``min(eps_c, eps_wrinkle)``; ``L_wrinkle`` is ``None`` when the first
    linear instability is Biot's at vanishing wavelength. See the module notes for
    ``selection`` and ``nature``.
    """

    R: float
    first_instability: str
    strain: float
    eps_wrinkle: float
    L_wrinkle: float | None
    alpha: float | None
    L_star: float
    reduced_energy: float | None
    nature: str
    selection: str
    window: tuple

    def notes(self) -> dict:
        """Why each ``None`` field of the row is ``None``."""
        out = {}
        if self.L_wrinkle is None:
            out["L_wrinkle"] = "the first linear instability is Biot's, at vanishing wavelength"
        if self.selection == "pole":
            why = ("alpha changes sign through a pole at L*: the leading order cannot tell the "
                   "nature (the next order does)")
            out["alpha"] = out["reduced_energy"] = why
        return out

    def to_json(self) -> dict:
        """The row as a JSON-ready dict (``status`` ``'computed'``, ``notes`` for ``None`` values)."""
        return {"R": self.R, "status": "computed", "first_instability": self.first_instability,
                "strain": self.strain, "alpha": self.alpha, "L_star": self.L_star,
                "nature": self.nature, "selection": self.selection,
                "reduced_energy": self.reduced_energy, "eps_wrinkle": self.eps_wrinkle,
                "L_wrinkle": self.L_wrinkle, "stable_window": list(self.window),
                "notes": self.notes()}


@dataclass(frozen=True)
class PhaseDiagram:
    """Rows over ``R`` for one substrate depth, with ``R*`` and the constants used; the
    ratios that could not be computed are in ``refused`` as ``(R, reason)``."""

    depth: float | None
    R_star: float | None
    rows: tuple
    constants: InnerConstants
    L_range: tuple
    refused: tuple = ()
    R_star_note: str | None = None
    loading: str = "compression"

    def to_json(self) -> dict:
        """The diagram as a JSON-ready dict (keys ``R_star`` and ``rows`` among them; a refused
        ratio is a row with ``status`` ``'refused'`` and its ``reason``)."""
        c = self.constants
        rows = [r.to_json() for r in self.rows] + [{"R": R, "status": "refused", "reason": why}
                                                   for R, why in self.refused]
        if self.loading == "growth":  # the film's strains with their growth ratios
            for r in rows:
                if r["status"] == "computed":
                    r["growth_ratio"] = 1.0 / (1.0 - r["strain"])
                    r["growth_ratio_wrinkle"] = 1.0 / (1.0 - r["eps_wrinkle"])
        out = {"loading": self.loading, "substrate_depth": self.depth, "R_star": self.R_star, "eps_c": c.eps_c,
               "g_c": 1.0 / (1.0 - c.eps_c),
               "a": c.a, "constants_source": c.source, "L_range": list(self.L_range),
               "rows": sorted(rows, key=lambda r: r["R"])}
        notes = {}
        if self.R_star is None:
            notes["R_star"] = self.R_star_note
        if self.depth is None:
            notes["substrate_depth"] = "a half-space substrate"
        if notes:
            out["notes"] = notes
        return out


def phase_row(R: float, depth: float | None = None,
              constants: InnerConstants | None = None, loading: str = "compression") -> PhaseRow:
    """The :class:`PhaseRow` of one modulus ratio (about 0.2 s)."""
    c = constants_or_cache(constants)
    s = Substrate(R, depth)
    problem = Problem(s, "one", loading)
    w = problem.critical_wrinkling()
    first = "crease" if c.eps_c < w.eps else "wrinkle"
    lo, hi = L_RANGE
    windows = problem.stable_windows(c.eps_c, lo, hi)
    if not windows:
        raise ParameterError(f"the flat {problem.describe()} has wrinkled at eps_c for "
                             f"every period in {lo:g} <= L <= {hi:g}", parameter="ratios")
    poles = alpha_poles(s, c, windows=windows, loading=loading)
    if poles:
        L_star = float(poles[0])
        alpha = energy = None
        nature, selection = "indeterminate", "pole"
    else:
        try:
            sel = select_wavelength(s, "one", c, windows=windows, loading=loading)
            L_star, alpha, energy, selection = sel.L, sel.alpha, sel.reduced_energy, "interior"
        except NoSelection as edge:
            L_star, alpha, energy = edge.L, edge.alpha, edge.reduced_energy
            selection = "stability" if edge.edge == "stability" else "range"
        nature = nature_of(alpha)
    window = next((a, b) for a, b in windows if a <= L_star <= b)
    return PhaseRow(float(s.modulus), first, float(min(c.eps_c, w.eps)), float(w.eps),
                    None if w.at_biot else float(w.L), alpha, L_star, energy, nature,
                    selection, (float(window[0]), float(window[1])))


def phase_diagram(ratios=DEFAULT_RATIOS, depth: float | None = None,
                  constants: InnerConstants | None = None, loading: str = "compression") -> PhaseDiagram:
    """Rows for every ratio in ``ratios`` and ``R*`` (bracketed by the rows where possible);
    ``loading='growth'``: the film grown on an unstressed substrate (strains are the film's,
    ``g = 1 / (1 - eps)``)."""
    Problem(Substrate(1.0), "one", loading)  # validates the loading
    c = constants_or_cache(constants)
    ratios = sorted(check_sequence(ratios, "ratios", check_modulus_ratio, what="modulus ratios"))
    if depth is not None:
        depth = check_substrate_depth(depth)
    rows, refused = [], []
    for R in ratios:
        try:
            rows.append(phase_row(R, depth, c, loading))
        except SulcasymError as exc:  # this ratio only: the others stand
            refused.append((R, str(exc)))
    try:
        if loading == "growth":
            from outer.growth_wrinkling import critical_modulus_ratio as growth_R_star

            R_star, note = growth_R_star(c.eps_c, depth), None
        else:
            R_star, note = critical_modulus_ratio(c.eps_c, depth, bracket=_bracket(rows, c.eps_c)), None
    except SulcasymError as exc:
        R_star, note = None, f"R* not found: {exc}"
    return PhaseDiagram(depth, R_star, tuple(rows), c, L_RANGE, tuple(refused), note, loading)


def _bracket(rows, eps_c):
    """Adjacent ratios whose minimal wrinkling strains straddle ``eps_c``, or ``None``."""
    for r0, r1 in zip(rows[:-1], rows[1:]):
        if (r0.eps_wrinkle - eps_c) * (r1.eps_wrinkle - eps_c) < 0:
            return (r0.R, r1.R)
    return None

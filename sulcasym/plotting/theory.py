"""Figures of the matching theory (the paper's Fig. 1c and its reduced-energy inset), for every
support.

Scaling: lengths by the reference thickness of the top layer. The curves are arrays ``(L,
alpha, Delta E~)`` (:func:`sulcasym.theory.wavelength.energy_curve` or :func:`sulcasym.theory.alpha_curve`). The figures are built as
:class:`matplotlib.figure.Figure` objects, without pyplot, so importing this module never
switches the caller's matplotlib backend.

Where ``alpha`` changes sign between two neighbouring periods the curves have a pole (``|alpha|
-> inf``, ``Delta E~`` unbounded): the lines are broken there, the pole is drawn as a dotted
vertical line, and the energy minimum is marked only where it is a true interior minimum of a
pole-free stretch, never at a sample next to a pole.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_alpha", "plot_energy", "energy_minimum", "poles", "title"]


def title(problem, constants) -> str:
    """The figure title: the problem and the inner constants."""
    return f"{problem.describe()}; $\\epsilon_c$ = {constants.eps_c:.4f}, a = {constants.a:.4f}"


def poles(L, alpha) -> list[float]:
    """Periods (geometric midpoints of the two samples) where ``alpha`` changes sign."""
    s = np.sign(alpha)
    j = np.nonzero(s[1:] != s[:-1])[0]
    return [float(np.sqrt(L[i] * L[i + 1])) for i in j]


def energy_minimum(L, alpha, E) -> tuple[int | None, bool]:
    """Index of the lowest ``E`` that is a minimum of its pole-free stretch, and whether it
    is on the edge of the sampled range; ``(None, False)`` if there is none.

    A stretch is a run of samples between sign changes of ``alpha``. Its lowest sample counts
    unless it sits next to a pole (there ``E`` falls without bound: a singular point, not a
    minimum); the ends of the sampled range count, flagged as edges.
    """
    s = np.sign(alpha)
    cuts = [0] + [i + 1 for i in np.nonzero(s[1:] != s[:-1])[0]] + [len(L)]
    best, edge = None, False
    for a, b in zip(cuts[:-1], cuts[1:]):
        i = a + int(np.argmin(E[a:b]))
        next_to_pole = (i == a and a > 0) or (i == b - 1 and b < len(L))
        if next_to_pole or not np.isfinite(E[i]):
            continue
        if best is None or E[i] < E[best]:
            best, edge = i, i in (0, len(L) - 1)
    return best, edge


def _broken(L, y, alpha):
    """``(L, y)`` with NaN inserted at each pole so that the line is not drawn across it."""
    s = np.sign(alpha)
    j = np.nonzero(s[1:] != s[:-1])[0] + 1
    return np.insert(L, j, np.nan), np.insert(y, j, np.nan)


def plot_energy(L, a, E, title: str = "", ax=None):
    """``Delta E~(L)`` (``a``: ``alpha`` at the same periods) with its minimum marked (see
    :func:`energy_minimum`); returns the figure."""
    L, a, E = (np.asarray(x, dtype=float) for x in (L, a, E))
    fig = None
    if ax is None:
        fig = Figure(figsize=(5, 3.5))
        ax = fig.subplots()
    ax.plot(*_broken(L, E, a), color="tab:blue")
    for Lp in poles(L, a):
        ax.axvline(Lp, color="0.5", ls=":", lw=0.8)
    i, edge = energy_minimum(L, a, E)
    if i is not None:
        where = " (range edge)" if edge else ""
        label = (f"lowest away from the pole, L = {L[i]:.3g}{where}: no selection" if poles(L, a)
                 else f"min at L = {L[i]:.3g}{where}")  # a pole in range: wavelength selects nothing
        ax.plot(L[i], E[i], "o", color="tab:green", label=label)
        ax.legend(frameon=False)
    ax.set_xlabel("L (reference period / thickness)")
    ax.set_ylabel(r"$\Delta\tilde E$")
    if fig is not None:
        ax.set_title(title, fontsize=9)
    return fig if fig is not None else ax.figure


def plot_alpha(L, a, E, title: str = ""):
    """``alpha(L)`` (theory) with the reduced energy ``E`` as an inset, like the paper's Fig. 1c."""
    L, a, E = (np.asarray(x, dtype=float) for x in (L, a, E))
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    ax.plot(*_broken(L, a, a), color="tab:blue", label="theory")
    for Lp in poles(L, a):
        ax.axvline(Lp, color="0.5", ls=":", lw=0.8)
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("L (reference period / thickness)")
    ax.set_ylabel(r"$\alpha = h^2 / (\epsilon - \epsilon_c)$")
    ax.set_title(title, fontsize=9)
    ax.legend(frameon=False, loc="lower right")
    inset = fig.add_axes([0.55, 0.45, 0.3, 0.3])
    plot_energy(L, a, E, ax=inset)
    inset.tick_params(labelsize=7)
    inset.xaxis.label.set_size(7)
    inset.yaxis.label.set_size(7)
    if inset.get_legend() is not None:
        inset.legend(frameon=False, fontsize=6)
    return fig

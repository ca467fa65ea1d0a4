"""Figure of the film-on-substrate phase diagram (:mod:`sulcasym.theory.phase_diagram`); no
physics. Built as a :class:`matplotlib.figure.Figure`, without pyplot.

Scaling: lengths by the reference film thickness, strains nominal.
"""

from __future__ import annotations

import numpy as np

from outer.errors import ParameterError
from matplotlib.figure import Figure

from outer.biot import eps_biot

__all__ = ["plot_phase_diagram"]

_NATURE_STYLE = {
    "supercritical": dict(marker="o", color="tab:blue", mfc="tab:blue"),
    "subcritical": dict(marker="o", color="tab:red", mfc="white"),
    "indeterminate": dict(marker="D", color="0.35", mfc="white"),
}


def plot_phase_diagram(diagram):
    """Two panels over ``R``: the first instability's strain, and the periods; returns the figure.

    Top: the minimal wrinkling strain, ``eps_c`` and ``eps_B``, the first instability shaded
    (wrinkles left of ``R*``, creases right). Bottom: the crease period ``L*`` (marker by
    nature; diamonds where ``alpha`` has a pole in the stable window, at the pole), the
    critical wrinkling period, and the periods beyond the longest one still flat at ``eps_c``.
    """
    rows = diagram.rows
    R = np.array([r.R for r in rows])
    c = diagram.constants
    eb = eps_biot()
    fig = Figure(figsize=(6.0, 6.4))
    (ax1, ax2) = fig.subplots(2, 1, sharex=True,
                                   gridspec_kw={"height_ratios": [1, 1.1], "hspace": 0.08})
    Rs = diagram.R_star
    if not rows:
        raise ParameterError("no modulus ratio of the diagram could be computed: nothing to plot "
                             f"({diagram.refused[0][1] if diagram.refused else 'no rows'})",
                             parameter="ratios")
    for ax in (ax1, ax2) if Rs is not None else ():  # R* unknown: no shading (R_star_note says why)
        ax.axvspan(R.min() / 1.1, Rs, color="tab:orange", alpha=0.08, lw=0)
        ax.axvspan(Rs, R.max() * 1.1, color="tab:blue", alpha=0.06, lw=0)
        ax.axvline(Rs, color="0.3", lw=0.8, ls=":")
    growth = getattr(diagram, "loading", "compression") == "growth"
    tr = (lambda e: 1.0 / (1.0 - np.asarray(e, dtype=float))) if growth else (lambda e: np.asarray(e, dtype=float))
    sym = "g" if growth else r"\epsilon"
    ew = np.array([r.eps_wrinkle for r in rows])
    ax1.plot(R, tr(ew), "-", color="tab:orange", lw=1.5, label=rf"wrinkling, min$_L\,{sym}_w$")
    ax1.axhline(tr(c.eps_c), color="tab:blue", lw=1.5, label=rf"creasing, ${sym}_c$ = {float(tr(c.eps_c)):.4f}")
    ax1.axhline(tr(eb), color="0.5", lw=0.8, ls="--", label=rf"Biot, ${sym}_B$ = {float(tr(eb)):.4f}")
    Rf, first = R, np.minimum(ew, c.eps_c)
    if Rs is not None:  # R* itself: where the two thresholds cross
        Rf, first = np.append(R, Rs), np.append(first, c.eps_c)
    order = np.argsort(Rf)
    ax1.plot(Rf[order], tr(first[order]), color="k", lw=2.5, alpha=0.25, label="first instability")
    ax1.set_ylabel("growth ratio g of the film" if growth else "nominal strain")
    lo_y, hi_y = float(tr(0.0)), float(tr(0.5))
    ax1.set_ylim(lo_y, hi_y)
    if Rs is not None:
        ax1.text(Rs * 1.05, lo_y + 0.06 * (hi_y - lo_y), f"R* = {Rs:.4f}", fontsize=8)
    ax1.text(R.min() * 1.1, lo_y + 0.91 * (hi_y - lo_y), "wrinkles first", fontsize=8, color="tab:orange",
             va="top")
    ax1.text(R.max() / 1.1, lo_y + 0.91 * (hi_y - lo_y), "creases first", fontsize=8, color="tab:blue",
             va="top", ha="right")
    ax1.legend(frameon=False, fontsize=7, loc="lower right")
    depth = "half-space substrate" if diagram.depth is None else (
        f"substrate of depth D = {diagram.depth:g} on a rigid base")
    ax1.set_title(f"{'Film grown on an unstressed' if growth else 'Film on a'} {depth}; a = {c.a:.4f}",
                  fontsize=9)

    top = diagram.L_range[1]
    edge = np.array([r.window[1] for r in rows])
    short = edge < top  # the longest period still flat at eps_c lies inside the range
    ax2.fill_between(R, np.where(short, edge, top * 1.5), top * 1.5, color="0.85", lw=0,
                     label=r"flat bilayer wrinkled at $\epsilon_c$")
    Lw = np.array([np.nan if r.L_wrinkle is None else r.L_wrinkle for r in rows])
    ax2.plot(R, Lw, "-", color="tab:orange", lw=1.2, label="critical wrinkling period")
    Ls = np.array([r.L_star for r in rows])
    ax2.plot(R, Ls, "-", color="0.6", lw=0.8)
    for nature, style in _NATURE_STYLE.items():
        sel = np.array([r.nature == nature for r in rows])
        if np.any(sel):
            label = {"indeterminate": r"pole of $\alpha$ (nature at next order)"}.get(
                nature, f"crease period L*, {nature}")
            ax2.plot(R[sel], Ls[sel], ls="none", ms=5, label=label, **style)
    edge_sel = np.array([r.selection == "range" for r in rows])
    if np.any(edge_sel):
        ax2.plot(R[edge_sel], Ls[edge_sel], "^", color="tab:blue", ms=7, mfc="none",
                 label="L* at the search-range edge")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_ylim(diagram.L_range[0] * 2, top * 1.5)
    ax2.set_xlabel(r"modulus ratio $R = \mu_{substrate} / \mu_{film}$")
    ax2.set_ylabel("reference period / film thickness")
    ax2.legend(frameon=False, fontsize=7, loc="lower right")
    return fig

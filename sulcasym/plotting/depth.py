"""The depth law against finite-element branches: the theory's band and the FE points.

Scaling: lengths by the slab thickness; the strain plotted as ``(eps_0 - eps_c) 2 alpha / h**2``,
the energy route in units of its leading term (1 at ``h -> 0``). Built as a
:class:`matplotlib.figure.Figure`, without pyplot.
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot_depth_check"]


def plot_depth_check(cases: dict, fe_error: float = 0.0):
    """One panel per case of ``cases`` (title -> ``(law, check)``: a
    :class:`sulcasym.theory.depth.CreaseLaw` and its :class:`~sulcasym.theory.depth.EnergyRouteCheck`):
    the law with every computed term and its error band (plus ``fe_error``, the FE's relative
    error of the leading term), and the FE's energy route less its tip offset."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import NullFormatter

    n = len(cases)
    fig = Figure(figsize=(3.2 * n, 3.0))
    axes = fig.subplots(1, n, squeeze=False)
    for ax, (title, (law, chk)) in zip(axes[0], cases.items()):
        h = np.geomspace(0.002, law.h_max, 200)
        lead = h**2 / (2.0 * law.alpha)
        y = (law.energy_zero_strain(h) - law.constants.eps_c) / lead
        tr, co = law.errors(h, route="energy")
        band = (tr + co) / np.abs(lead) + fe_error
        ax.fill_between(h, y - band, y + band, color="C0", alpha=0.25, lw=0, label="law, error band")
        ax.plot(h, y, color="C0", lw=1.2, label="law, every term")
        lead_fe = chk.h**2 / (2.0 * law.alpha)
        ax.plot(chk.h, (chk.eps0 - chk.offset - law.constants.eps_c) / lead_fe, "o", ms=3.5, color="C3",
                label="FE (energy route)")
        ax.set_xscale("log")
        ax.set_xticks([0.003, 0.01, 0.03])
        ax.set_xticklabels(["0.003", "0.01", "0.03"])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("crease depth h")
        ax.tick_params(labelsize=8)
    axes[0][0].set_ylabel(r"$(\epsilon_0 - \epsilon_c)\,2\alpha/h^2$")
    axes[0][0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig

"""Figures of the matching theory (the paper's Fig. 1c and its reduced-energy inset)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_alpha", "plot_energy"]


def _arrays(results):
    L = np.array([r.pattern.L for r in results])
    return L, np.array([r.alpha for r in results]), np.array([r.reduced_energy for r in results])


def _title(results):
    p, c = results[0].pattern, results[0].constants
    return (f"{p.support} slab, sulci on {'one face' if p.faces == 'one' else 'both faces'}; "
            f"$\\epsilon_c$ = {c.eps_c:.4f}, a = {c.a:.4f}")


def plot_energy(results, ax=None):
    """``Delta E~(L)`` with its minimum marked; returns the figure."""
    L, _, E = _arrays(results)
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(L, E, color="tab:blue")
    i = int(np.argmin(E))
    ax.plot(L[i], E[i], "o", color="tab:green", label=f"min at L = {L[i]:.3g}")
    ax.set_xlabel("L (reference period / thickness)")
    ax.set_ylabel(r"$\Delta\tilde E$")
    ax.legend(frameon=False)
    if fig is not None:
        ax.set_title(_title(results), fontsize=9)
    return fig if fig is not None else ax.figure


def plot_alpha(results):
    """``alpha(L)`` (theory) with the reduced energy as an inset, like the paper's Fig. 1c."""
    L, a, _ = _arrays(results)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(L, a, color="tab:blue", label="theory")
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("L (reference period / thickness)")
    ax.set_ylabel(r"$\alpha = h^2 / (\epsilon - \epsilon_c)$")
    ax.set_title(_title(results), fontsize=9)
    ax.legend(frameon=False, loc="lower right")
    inset = fig.add_axes([0.55, 0.45, 0.3, 0.3])
    plot_energy(results, ax=inset)
    inset.tick_params(labelsize=7)
    inset.xaxis.label.set_size(7)
    inset.yaxis.label.set_size(7)
    inset.legend(frameon=False, fontsize=6)
    return fig

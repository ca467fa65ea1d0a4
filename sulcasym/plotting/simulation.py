"""Figures of a slab simulation: the bifurcation diagram and the deformed cells.

Scaling: lengths by the reference slab thickness. No physics here: every plotted number comes
from :mod:`sulcasym.fe.comparison` or the cell's own energy density
(:func:`sulcasym.fe.run_files.element_energy_excess`).
"""

from __future__ import annotations

import numpy as np

from ..fe.run_files import element_energy_excess

__all__ = ["plot_bifurcation", "plot_deformed", "draw_deformed"]


def plot_bifurcation(record: dict, path) -> None:
    """``h`` against ``eps`` (FE points, theory ``h = sqrt(alpha (eps - eps_c))``, and the
    energy-zero strains ``eps_0`` of the energy route) and the energy per period against ``eps``."""
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    br = record["branch"]
    h = np.array([p["h"] for p in br])
    eps = np.array([p["eps"] for p in br])
    E = np.array([p["energy_per_period"] for p in br])
    fig = Figure(figsize=(9, 3.6))
    ax, bx = fig.subplots(1, 2)
    ax.plot(eps, h, "o-", ms=3, label="FE")
    a, ec = record["alpha_theory"], record["eps_c"]
    if a is not None and np.isfinite(a):
        hh = np.linspace(0, h.max(), 100)
        ax.plot(ec + hh**2 / a, hh, "k--", label=rf"theory $\alpha$={a:.3g}")
    ax.plot(record["eps_c_fe"] + np.linspace(0, h.max(), 100) ** 2 / record["alpha_fe"],
            np.linspace(0, h.max(), 100), "r:", label=rf"fit $\alpha_{{fe}}$={record['alpha_fe']:.3g}")
    ax.plot([p["eps_energy_zero"] for p in br], h, "s", ms=2.5, mfc="none", color="C2",
            label=rf"$\epsilon_0$ ($\Delta E=0$), $\alpha_{{fe}}^E$={record['alpha_fe_energy']:.3g}")
    ax.set_xlabel(r"$\epsilon$")
    ax.set_ylabel("$h$")
    ax.legend(fontsize=8)
    ax.set_title(f"{record['support']} L={record['L']:g} faces={record['faces']}", fontsize=9)
    bx.plot(eps, E, "o-", ms=3, label="FE")
    et = record["reduced_energy_theory"]
    if et is not None and np.isfinite(et):
        ee = np.linspace(eps.min(), eps.max(), 100)
        bx.plot(ee, et * record["L"] * (ee - record["eps_c_fe"]) ** 2 * np.sign(ee - record["eps_c_fe"]) ** 2,
                "k--", label=r"$\tilde E L \delta^2$")
    bx.set_xlabel(r"$\epsilon$")
    bx.set_ylabel(r"$\Delta E$ per period")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def _vertex_positions(cell, state) -> np.ndarray:
    """Deformed positions of the mesh vertices, (2, n_vertices)."""
    vd = cell.space.basis.nodal_dofs[0]
    u = cell.space.u_of(state.z)
    return cell.fe_mesh.p + u[:, vd]


def draw_deformed(ax, cell, state, zoom: float | None = None, lim: float | None = None):
    """Draw one deformed cell, mirrored to a full period, coloured by ``W(F_s) - W(F_r)``
    (symmetric colour limits ``lim``, default the 99 % quantile); returns the collection."""
    from matplotlib.collections import PolyCollection

    t = cell.fe_mesh.t
    x = _vertex_positions(cell, state)
    c = element_energy_excess(cell, state)
    lim = lim or float(np.quantile(np.abs(c), 0.99)) or 1.0
    for sgn in (1.0, -1.0):
        verts = np.stack([sgn * x[0][t.T], x[1][t.T]], axis=-1)
        pc = PolyCollection(verts, array=c, cmap="RdBu_r", edgecolors="none")
        pc.set_clim(-lim, lim)
        pc.set_in_layout(False)  # clipped to the axes anyway; its bbox costs tight_layout ~0.5 s
        ax.add_collection(pc)
    if zoom:
        ax.set_xlim(-zoom, zoom)
        ax.set_ylim(-1.5 * zoom, 0.5 * zoom)
    else:
        ax.set_xlim(x[0].max() * -1.02, x[0].max() * 1.02)
        ax.set_ylim(x[1].min() - 0.02, x[1].max() + 0.02)
    ax.set_aspect("equal")
    return pc


def plot_deformed(cell, states: dict, path, zoom: float | None = None) -> None:
    """Deformed cells (:func:`draw_deformed`), one panel per state (``states`` maps ``h`` to
    a state), written to ``path``."""
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    n = len(states)
    fig = Figure(figsize=(3.6 * n, 2.6))
    axes = fig.subplots(1, n, squeeze=False)
    for ax, (h, st) in zip(axes[0], sorted(states.items())):
        pc = draw_deformed(ax, cell, st, zoom)
        ax.set_title(f"h = {h:.3g}, eps = {st.eps:.4f}", fontsize=9)
        fig.colorbar(pc, ax=ax, shrink=0.7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)



"""Figures and files of a slab simulation: bifurcation diagram, deformed meshes, VTU.

Scaling: lengths by the reference slab thickness. No physics here: every plotted number comes
from :mod:`sulcasym.simulation` or the cell's own energy density.
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot_bifurcation", "plot_deformed", "draw_deformed", "write_vtu", "write_branch_csv"]

_CSV_FIELDS = ("h", "eps", "energy_excess", "energy_per_period", "energy_slope", "eps_energy_zero", "h_bottom",
               "far_shift", "n_active", "max_penetration", "iterations", "unstable_modes", "seconds")


def write_branch_csv(record: dict, path) -> None:
    """The branch points of a comparison record as CSV (one row per point)."""
    with open(path, "w") as f:
        f.write(",".join(_CSV_FIELDS) + "\n")
        for p in record["branch"]:
            f.write(",".join(repr(p[k]) for k in _CSV_FIELDS) + "\n")


def plot_bifurcation(record: dict, path) -> None:
    """``h`` against ``eps`` (FE points, theory ``h = sqrt(alpha (eps - eps_c))``, and the
    energy-zero strains ``eps_0`` of the energy route) and the energy per period against ``eps``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    br = record["branch"]
    h = np.array([p["h"] for p in br])
    eps = np.array([p["eps"] for p in br])
    E = np.array([p["energy_per_period"] for p in br])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.6))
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
    plt.close(fig)


def _element_excess(cell, state) -> np.ndarray:
    w = cell.energy_density_excess(state)
    return np.sum(w * cell.space.dx, axis=1) / cell.space.elem_area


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
    c = _element_excess(cell, state)
    lim = lim or float(np.quantile(np.abs(c), 0.99)) or 1.0
    for sgn in (1.0, -1.0):
        verts = np.stack([sgn * x[0][t.T], x[1][t.T]], axis=-1)
        pc = PolyCollection(verts, array=c, cmap="RdBu_r", edgecolors="none")
        pc.set_clim(-lim, lim)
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
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(states)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 2.6), squeeze=False)
    for ax, (h, st) in zip(axes[0], sorted(states.items())):
        pc = draw_deformed(ax, cell, st, zoom)
        ax.set_title(f"h = {h:.3g}, eps = {st.eps:.4f}", fontsize=9)
        fig.colorbar(pc, ax=ax, shrink=0.7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def write_vtu(cell, state, path) -> None:
    """The deformed state as an unstructured grid (meshio): vertex displacement, element
    energy excess and mean pressure, on the reference mesh."""
    import meshio

    vd = cell.space.basis.nodal_dofs[0]
    u = cell.space.u_of(state.z)[:, vd]
    pts = np.column_stack([cell.fe_mesh.p.T, np.zeros(cell.fe_mesh.p.shape[1])])
    disp = np.column_stack([u.T, np.zeros(u.shape[1])])
    pmean = state.z[cell.space.p_dofs[:, 0]]
    mesh = meshio.Mesh(pts, [("quad", cell.fe_mesh.t.T)], point_data={"displacement": disp},
                       cell_data={"energy_excess": [_element_excess(cell, state)], "pressure": [pmean]})
    mesh.write(str(path))

"""Figures and files of a slab simulation: bifurcation diagram, deformed meshes, VTU.

Scaling: lengths by the reference slab thickness. No physics here: every plotted number comes
from :mod:`sulcasym.simulation` or the cell's own energy density.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np

from inner.cache import write_text_atomic

__all__ = ["plot_bifurcation", "plot_deformed", "draw_deformed", "write_vtu", "write_branch_csv",
           "RunFiles", "load_run"]

_CSV_FIELDS = ("h", "eps", "energy_excess", "energy_per_period", "energy_slope", "eps_energy_zero", "h_bottom",
               "far_shift", "n_active", "max_penetration", "iterations", "unstable_modes", "seconds")


def _csv_value(v) -> str:
    return str(int(v)) if isinstance(v, (int, np.integer)) else repr(float(v))


def _csv_line(p: dict) -> str:
    return ",".join(_csv_value(p[k]) for k in _CSV_FIELDS) + "\n"


def write_branch_csv(record: dict, path) -> None:
    """The branch points of a comparison record as CSV (one row per point), atomically."""
    write_text_atomic(path, ",".join(_CSV_FIELDS) + "\n" + "".join(_csv_line(p) for p in record["branch"]))


class RunFiles:
    """The files of one ``simulate`` run in ``out``, written so that nothing is lost.

    :meth:`start` removes the outputs of any earlier run in ``out`` and writes ``result.json``
    with ``"status": "running"``; :meth:`point` appends each branch point to ``branch.csv``
    (flushed and fsync-ed: an interrupted or killed run keeps every point found);
    :meth:`abort` rewrites ``result.json`` with ``"status": "interrupted"`` or ``"failed"``
    and the partial branch; :meth:`finish` writes the complete record (``"status":
    "complete"``) and the branch sorted by ``h``. Every ``result.json`` write is atomic.
    """

    OUTPUTS = ("result.json", "branch.csv", "bifurcation.png", "deformed.png", "sulcus.vtu")

    def __init__(self, out, header: dict):
        self.out = Path(out)
        self.header = dict(header)
        self.points: list[dict] = []
        self._csv = None

    def start(self) -> None:
        self.out.mkdir(parents=True, exist_ok=True)
        for name in self.OUTPUTS:
            (self.out / name).unlink(missing_ok=True)
        self._write_result({"status": "running", **self.header, "branch": []})
        self._csv = open(self.out / "branch.csv", "w")
        self._csv.write(",".join(_CSV_FIELDS) + "\n")
        self._flush()

    def point(self, row: dict) -> None:
        self.points.append(row)
        self._csv.write(_csv_line(row))
        self._flush()

    def abort(self, status: str, error: str) -> None:
        self._close()
        self._write_result({"status": status, "error": error, **self.header,
                            "n_points": len(self.points), "branch": self.points})

    def finish(self, record: dict) -> None:
        self._close()
        write_branch_csv(record, self.out / "branch.csv")
        self._write_result({"status": "complete", **self.header, **record})

    def _flush(self) -> None:
        self._csv.flush()
        os.fsync(self._csv.fileno())

    def _close(self) -> None:
        if self._csv is not None and not self._csv.closed:
            self._csv.close()

    def _write_result(self, data: dict) -> None:
        from .cli_common import json_safe

        write_text_atomic(self.out / "result.json", json.dumps(json_safe(data), indent=2))


def load_run(out) -> dict:
    """The record of a ``simulate`` run folder: ``result.json`` (``status`` says whether it
    is ``complete``) with its ``branch`` read from ``branch.csv`` when the run did not finish
    (a killed run's ``result.json`` still says ``running``; its CSV has every point found)."""
    out = Path(out)
    data = json.loads((out / "result.json").read_text())
    if data.get("status") != "complete":
        with open(out / "branch.csv") as f:
            rows = list(csv.DictReader(f))
        data["branch"] = [{k: float(v) for k, v in r.items()} for r in rows]
    return data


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

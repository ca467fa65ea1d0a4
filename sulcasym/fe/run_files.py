"""The files of a slab simulation: ``result.json``, ``branch.csv`` (written as the branch is
traced, so nothing is lost), and the deformed state as VTU for ParaView.

Scaling: lengths by the reference slab thickness. No physics here: every number comes from
:mod:`sulcasym.fe.comparison` or the cell's own energy density.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np

from inner.cache import write_text_atomic

from ..serialize import json_safe

__all__ = ["RunFiles", "load_run", "write_branch_csv", "write_vtu", "element_energy_excess"]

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


def element_energy_excess(cell, state) -> np.ndarray:
    """The energy excess ``W(F) - W(F_r)`` of each element of the cell in ``state``."""
    w = cell.energy_density_excess(state)
    return np.sum(w * cell.space.dx, axis=1) / cell.space.elem_area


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
                       cell_data={"energy_excess": [element_energy_excess(cell, state)], "pressure": [pmean]})
    mesh.write(str(path))

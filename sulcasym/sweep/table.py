"""The table of a sweep: one row per task, as CSV and Parquet.

Scaling: as :mod:`sulcasym.fe.comparison`.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["sweep_table", "write_table"]

_SPEC_COLUMNS = ("support", "L", "faces", "quick", "l_r", "n_seg", "r_min", "h_max", "h_fit", "fit_order",
                 "eps_nucleate", "aspect", "stability_every")
_RECORD_COLUMNS = ("alpha_fe", "alpha_fe_stderr", "alpha_fe_energy", "alpha_fe_energy_stderr", "alpha_theory",
                   "alpha_rel_error", "alpha_energy_rel_error", "alpha_fe_linear_fit", "eps_c_fe",
                   "eps_c_fe_stderr", "eps_c_fe_energy", "eps_c", "a", "a_fe_energy", "reduced_energy_fe",
                   "reduced_energy_theory", "theory_note", "fit_points", "n_dofs", "smallest_element")


def sweep_table(entries):
    """One row per task (a ``pandas.DataFrame``): spec, status and error, ``alpha_fe`` both
    routes with their window spreads (``*_spread_lo``/``_hi``), ``eps_c_fe``, theory values,
    the simulation's and the task's seconds, the worker and the store key."""
    import pandas as pd

    rows = []
    for e in entries:
        spec, rec = e["spec"], e.get("record") or {}
        row = {k: spec.get(k) for k in _SPEC_COLUMNS}
        film = spec.get("substrate")  # a film is simulated on a layer (R, D) under a bonded base
        row |= {"support": "substrate" if film else row["support"],
                "substrate_modulus": film[0] if film else None, "substrate_depth": film[1] if film else None}
        row["h_fit"] = None if row["h_fit"] is None else ":".join(f"{x:g}" for x in row["h_fit"])
        row |= {"status": e["status"], "error": e.get("error")}
        row |= {k: rec.get(k) for k in _RECORD_COLUMNS}
        for name, col in (("alpha_fe_window_spread", "alpha_fe"), ("alpha_fe_energy_window_spread", "alpha_fe_energy")):
            lo, hi = rec.get(name) or (None, None)
            row |= {f"{col}_spread_lo": lo, f"{col}_spread_hi": hi}
        row |= {"simulate_seconds": rec.get("seconds"), "task_seconds": e.get("task_seconds"),
                "task_cpu_seconds": e.get("task_cpu_seconds"),
                "worker": e.get("worker"), "started": e.get("started"), "version": e.get("version"),
                "key": e["key"]}
        rows.append(row)
    table = pd.DataFrame(rows)
    for col in table.columns:  # None in a numeric column is a missing value
        if col not in ("support", "faces", "h_fit", "status", "error", "theory_note", "worker", "started",
                       "version", "key", "quick"):
            table[col] = pd.to_numeric(table[col], errors="coerce")
    return table


def write_table(table, out) -> tuple[Path, Path]:
    """Write ``table`` as ``out/table.csv`` and ``out/table.parquet`` (each atomically)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = out / "table.csv", out / "table.parquet"
    for path, write in zip(paths, (lambda p: table.to_csv(p, index=False), lambda p: table.to_parquet(p, index=False))):
        tmp = path.with_name(f".{path.name}.tmp")
        write(tmp)
        os.replace(tmp, path)
    return paths

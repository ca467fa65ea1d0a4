"""Stored FE branches: the ``simulate --json`` records the validation scripts read, and how to add to them.

Scaling: lengths by the slab thickness (``h`` the crease depth, ``L`` the reference period),
strains nominal.

A store is a directory searched recursively for ``*.json`` records with a ``branch`` (the
record of :func:`sulcasym.sweep.simulate_task`, also inside sweep cache entries); records with
a bending length are left out. Keys: ``(support, L, faces, quick)`` (:func:`load_runs`, the
default mesh of each case winning), and the tip mesh of a record (:func:`record_mesh`,
:func:`mesh_signature`, :func:`record_fan`). :func:`run_specs` computes missing branches into a
store, serially and single-threaded; :func:`store_script_args` is the command line of the
scripts that do so.
"""

from __future__ import annotations

import argparse
import dataclasses
import glob
import json
import os

import numpy as np

from provenance import repo_path
from sulcasym.constants import load_cached_constants


def stored_records(dirs):
    """Every stored branch record (``*.json`` with a ``branch``, no bending length) under
    ``dirs``, oldest file first, with its path in ``_file``; sweep cache entries unwrapped."""
    files = sorted({f for d in dirs for f in glob.glob(os.path.join(d, "**", "*.json"), recursive=True)},
                   key=os.path.getmtime)
    for f in files:
        try:
            rec = json.load(open(f))
        except (json.JSONDecodeError, UnicodeDecodeError, OSError):
            continue
        if isinstance(rec, dict) and isinstance(rec.get("record"), dict):  # sweep cache entries
            rec = rec["record"]
        if not isinstance(rec, dict) or "branch" not in rec or rec.get("l_r", 0) != 0:
            continue
        rec["_file"] = f
        yield rec


def load_runs(dirs) -> dict:
    """``{(support, L, faces, quick): record}``; the newest file wins on duplicates."""
    runs = {}
    for rec in stored_records(dirs):
        f = rec["_file"]
        key = (rec["support"], round(float(rec["L"]), 4), rec["faces"], bool(rec["quick"]))
        old = runs.get(key)
        if old is not None and record_mesh(old) != record_mesh(rec):
            # another mesh of the same case (a refinement or unit-fan store beside the sweep's):
            # the default mesh keeps the key, so a mixed listing cannot thin the pooled family
            if _is_default_mesh(old) and not _is_default_mesh(rec):
                print(f"note: {repo_path(f)} ({mesh_signature(record_mesh(rec))}, fan {record_fan(rec)}) left out: "
                      f"the case has a default-mesh record ({repo_path(old['_file'])})")
                continue
        runs[key] = rec
    return runs


def record_mesh(rec):
    """The fine mesh of a stored record, as a :class:`inner.slab.mesh.SlabMeshSpec`."""
    from inner.slab.mesh import SlabMeshSpec

    return SlabMeshSpec(**rec["mesh"])


def _is_default_mesh(rec) -> bool:
    """True if a record's fine mesh is the default of its resolution."""
    from inner.slab.simulation import SimulationSpec

    spec = SimulationSpec(support=rec["support"], L=float(rec["L"]), faces=rec["faces"], quick=bool(rec["quick"]))
    return record_mesh(rec) == spec.fine_mesh()


def arrays(rec):
    """``(h, eps, eps_energy_zero, far_shift)`` of a record's branch points, as arrays."""
    b = rec["branch"]
    return tuple(np.array([p[k] for p in b]) for k in ("h", "eps", "eps_energy_zero", "far_shift"))


def record_fan(rec: dict) -> str:
    """The top crease's fan of a stored record: ``"unit"`` (the isosceles fan with legs 1,
    :attr:`inner.slab.mesh.SlabMeshSpec.unit_fan`: the same mesh about the tip for every such
    cell), else ``"L=..."`` (a fan of the cell's own)."""
    return "unit" if record_mesh(rec).unit_fan else f"L={float(rec['L']):g}"


def mesh_signature(m) -> tuple:
    """``(n_seg, r_min, aspect)`` of a :class:`inner.slab.mesh.SlabMeshSpec`: what the tip mesh
    of a unit-fan cell depends on (the tip-threshold family)."""
    return (m.n_seg, float(m.r_min), float(m.aspect))


def unit_fan_spec(support: str, L: float, n_seg: int | None = None):
    """A full-resolution one-face spec whose fine mesh has ``fan="unit"`` (the override is not a
    :class:`~inner.slab.simulation.SimulationSpec` field, so such specs must not go through
    ``sulcasym sweep``, whose content address would not see it: :func:`run_specs` stores them)."""
    from inner.slab.simulation import SimulationSpec

    @dataclasses.dataclass(frozen=True)
    class UnitFanSpec(SimulationSpec):
        def fine_mesh(self):
            return dataclasses.replace(super().fine_mesh(), fan="unit")

    return UnitFanSpec(support=support, L=L, faces="one", quick=False, n_seg=n_seg)


def run_specs(store: str, items, extra: dict | None = None) -> None:
    """Compute and store the branches of ``items`` (``(spec, file name)``) not yet in
    ``store``: serially, one thread each, the record of :func:`sulcasym.sweep.simulate_task`
    with its wall time (and the fields of ``extra``), written atomically. A branch that fails to
    converge leaves ``NAME.failed.json`` (its Newton histories) and stops the run."""
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(k, "1")
    import time

    from inner.cache import write_text_atomic
    from outer.errors import ConvergenceError, convergence_chain
    from sulcasym.serialize import json_safe
    from sulcasym.sweep import simulate_task

    c = load_cached_constants()
    os.makedirs(store, exist_ok=True)
    for spec, name in items:
        path = os.path.join(store, name)
        if os.path.exists(path):
            continue
        t0 = time.perf_counter()
        try:
            rec = simulate_task(spec, c)
        except ConvergenceError as exc:  # keep the diagnosis of a long run beside the store
            write_text_atomic(path + ".failed.json", json.dumps(
                {"spec": json_safe(vars(spec)), "error": str(exc), "seconds": time.perf_counter() - t0,
                 "convergence": convergence_chain(exc)}))
            raise
        rec["task_seconds"] = time.perf_counter() - t0
        rec.update(extra or {})
        write_text_atomic(path, json.dumps(json_safe(rec)))
        print(f"{spec.support} L={spec.L:g}: {rec['task_seconds']:.0f} s, {rec['n_dofs']} dofs, alpha_fe_energy "
              f"{rec['alpha_fe_energy']:.4f} (theory {rec['alpha_theory']:.4f})", flush=True)


def store_script_args(doc: str, default_store: str, what: str, run_missing, argv=None):
    """The command line shared by the scripts that add branches to the pooled fit:
    ``[--sweep-store DIR] [--store DIR] [--run] [--markdown FILE]``; runs ``run_missing(store)``
    with ``--run``. Returns ``(args, inner constants)``."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--sweep-store", default="runs/sweep-fig1c/results",
                   help="the Fig. 1c sweep's store (docs/sweep.md): the default-mesh branches")
    p.add_argument("--store", default=default_store, help=f"where the {what} branch records are kept")
    p.add_argument("--run", action="store_true", help=f"compute the missing {what} branches first")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the output to FILE, headed by the command that made it")
    args = p.parse_args(argv)
    if args.run:
        run_missing(args.store)
    return args, load_cached_constants()

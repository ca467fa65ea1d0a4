"""Cells whose own tip mesh kept them out of the pooled fit, recomputed with the unit fan (issue 11).

Sliding ``L = 2.5, 3`` and bonded ``L = 3`` (``1 < L/2 <= 1.5``: by default a cell half cut by
its diagonal, a tip mesh of their own) are run at full resolution with
``SlabMeshSpec(fan="unit")``: isosceles fans with legs 1 and a narrow parallelogram between
them, so the mesh about the top crease is node for node that of ``L = 2`` and ``L/2 > 1.5``.
Their branches then join the pooled fit of ``benchmarks/next_order_fe.py`` (one ``eps_c``
error for the family) and the table is printed. About 4 minutes per run on one idle core.

    python benchmarks/unit_fan_cells.py [--sweep-store runs/sweep-fig1c/results]
                                        [--store runs/unit-fan] [--run]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import next_order_fe as nof  # noqa: E402

CASES = [("sliding", 2.5), ("sliding", 3.0), ("bonded", 3.0)]


def _unit_fan_spec(support: str, L: float):
    from inner.slab.simulation import SimulationSpec

    @dataclasses.dataclass(frozen=True)
    class UnitFanSpec(SimulationSpec):
        def fine_mesh(self):
            return dataclasses.replace(super().fine_mesh(), fan="unit")

    return UnitFanSpec(support=support, L=L, faces="one", quick=False)


def run_missing(store: str) -> None:
    """Compute the unit-fan branches not yet in ``store`` (serially, one thread)."""
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(k, "1")
    from sulcasym.cli_common import json_safe
    from sulcasym.constants import load_cached_constants
    from sulcasym.sweep import simulate_task

    os.makedirs(store, exist_ok=True)
    for support, L in CASES:
        path = os.path.join(store, f"{support}_L{L:g}_unit_fan.json")
        if os.path.exists(path):
            continue
        t0 = time.perf_counter()
        rec = simulate_task(_unit_fan_spec(support, L), load_cached_constants())
        rec["task_seconds"] = time.perf_counter() - t0
        with open(path + ".tmp", "w") as f:
            json.dump(json_safe(rec), f)
        os.replace(path + ".tmp", path)
        print(f"{support} L={L:g}: {rec['task_seconds']:.0f} s, {rec['n_dofs']} dofs, alpha_fe_energy "
              f"{rec['alpha_fe_energy']:.4f} (theory {rec['alpha_theory']:.4f})", flush=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sweep-store", default="runs/sweep-fig1c/results")
    p.add_argument("--store", default="runs/unit-fan")
    p.add_argument("--run", action="store_true", help="compute the missing unit-fan branches first")
    args = p.parse_args(argv)
    if args.run:
        run_missing(args.store)
    from sulcasym.constants import load_cached_constants

    c = load_cached_constants()
    extra = nof.load_runs([args.store])
    if not extra:
        raise SystemExit(f"no unit-fan branches in {args.store} (use --run)")
    runs = {k: v for k, v in nof.load_runs([args.sweep_store]).items() if nof.record_fan(v) == "unit"}
    runs.update(extra)  # the unit-fan L = 2.5, 3 records (their default-mesh ones have other fans)
    print(f"unit-fan branches: {len(extra)} new ({', '.join(f'{k[0]} L={k[1]:g}' for k in sorted(extra))}) "
          f"+ the sweep's own")
    for window, powers in nof.POOL_WINDOWS:
        nof.print_common(nof.common_offset_table(runs, c, False, window, powers))


if __name__ == "__main__":
    main()

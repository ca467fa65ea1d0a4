"""Cells whose own tip mesh kept them out of the pooled fit, recomputed with the unit fan (issue 11).

Sliding ``L = 2.5, 3`` and bonded ``L = 3`` (``1 < L/2 <= 1.5``: by default a cell half cut by
its diagonal, a tip mesh of their own) are run at full resolution with
``SlabMeshSpec(fan="unit")``: isosceles fans with legs 1 and a narrow parallelogram between
them, so the mesh about the top crease is node for node that of ``L = 2`` and ``L/2 > 1.5``.
(The override is not a :class:`SimulationSpec` field, so such specs must not go through
``sulcasym sweep``, whose content address would not see it; this script stores them itself.)
Their branches then join the pooled fit of ``benchmarks/next_order_fe.py`` (one ``eps_c``
error for the family) and the table is printed. About 4 minutes per run on one idle core.

    python benchmarks/unit_fan_cells.py [--sweep-store runs/sweep-fig1c/results]
                                        [--store runs/unit-fan] [--run]
"""

from __future__ import annotations

import dataclasses
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import next_order_fe as nof  # noqa: E402

CASES = [("sliding", 2.5), ("sliding", 3.0), ("bonded", 3.0)]


def _unit_fan_spec(support: str, L: float, n_seg: int | None = None):
    from inner.slab.simulation import SimulationSpec

    @dataclasses.dataclass(frozen=True)
    class UnitFanSpec(SimulationSpec):
        def fine_mesh(self):
            return dataclasses.replace(super().fine_mesh(), fan="unit")

    return UnitFanSpec(support=support, L=L, faces="one", quick=False, n_seg=n_seg)


def run_missing(store: str) -> None:
    """Compute the unit-fan branches not yet in ``store`` (serially, one thread)."""
    nof.run_specs(store, [(_unit_fan_spec(s, L), f"{s}_L{L:g}_unit_fan.json") for s, L in CASES])


def main(argv=None):
    args, c = nof.store_script_args(__doc__, "runs/unit-fan", "unit-fan", run_missing, argv)
    extra = nof.load_runs([args.store])
    if not extra:
        raise SystemExit(f"no unit-fan branches in {args.store} (use --run)")
    runs = {k: v for k, v in nof.load_runs([args.sweep_store]).items() if nof.record_fan(v) == "unit"}
    runs.update(extra)  # the unit-fan L = 2.5, 3 records (their default-mesh ones have other fans)
    print(f"unit-fan branches: {len(extra)} new ({', '.join(f'{k[0]} L={k[1]:g}' for k in sorted(extra))}) "
          f"+ the sweep's own")
    for window, powers in nof.POOL_WINDOWS:
        nof.print_common(nof.common_offset_table(runs, c, False, window, powers))
    pool = nof.resolved_pool(runs, c, sensitivity=True)
    nof.print_resolved("Resolved fits (higher orders free, sulcasym.finite_depth.resolved_fits), common tip offset, "
                       "unit-fan cells", [pool])
    nof.print_sensitivity("The pooled b and held alpha under other fit choices (same branches)", pool["sensitivity"])


if __name__ == "__main__":
    main()

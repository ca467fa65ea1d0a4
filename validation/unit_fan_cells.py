"""Cells whose own tip mesh kept them out of the pooled fit, recomputed with the unit fan.

Sliding ``L = 2.5, 3`` and bonded ``L = 3`` (``1 < L/2 <= 1.5``: by default a cell half cut by
its diagonal, a tip mesh of their own) are run at full resolution with
``SlabMeshSpec(fan="unit")``: isosceles fans with legs 1 and a narrow parallelogram between
them, so the mesh about the top crease is node for node that of ``L = 2`` and ``L/2 > 1.5``.
(The override is not a :class:`SimulationSpec` field, so such specs must not go through
``sulcasym sweep``, whose content address would not see it; this script stores them itself:
:func:`fe_branches.unit_fan_spec`.)
Their branches then join the pooled fit of ``validation/next_order_fe.py`` (one ``eps_c``
error for the family) and the table is printed. About 4 minutes per run on one idle core.

    python validation/unit_fan_cells.py [--sweep-store runs/sweep-fig1c/results]
                                        [--store runs/unit-fan] [--run] [--markdown FILE]
"""

from __future__ import annotations

from fe_branches import load_runs, record_fan, run_specs, store_script_args, unit_fan_spec
from pooled_fits import POOL_WINDOWS, common_offset_table, print_common, print_resolved, print_sensitivity, resolved_pool
from provenance import markdown_output

CASES = [("sliding", 2.5), ("sliding", 3.0), ("bonded", 3.0)]


def run_missing(store: str) -> None:
    """Compute the unit-fan branches not yet in ``store`` (serially, one thread)."""
    run_specs(store, [(unit_fan_spec(s, L), f"{s}_L{L:g}_unit_fan.json") for s, L in CASES])


def main(argv=None):
    args, c = store_script_args(__doc__, "runs/unit-fan", "unit-fan", run_missing, argv)
    extra = load_runs([args.store])
    if not extra:
        raise SystemExit(f"no unit-fan branches in {args.store} (use --run)")
    runs = {k: v for k, v in load_runs([args.sweep_store]).items() if record_fan(v) == "unit"}
    runs.update(extra)  # the unit-fan L = 2.5, 3 records (their default-mesh ones have other fans)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        print(f"unit-fan branches: {len(extra)} new ({', '.join(f'{k[0]} L={k[1]:g}' for k in sorted(extra))}) "
              f"+ the sweep's own")
        for window, powers in POOL_WINDOWS:
            print_common(common_offset_table(runs, c, False, window, powers))
        pool = resolved_pool(runs, c, sensitivity=True)
        print_resolved("Resolved fits (higher orders free, sulcasym.fe.fits.resolved_fits), common tip offset, "
                       "unit-fan cells", [pool])
        print_sensitivity("The pooled b and held alpha under other fit choices (same branches)", pool["sensitivity"])


if __name__ == "__main__":
    main()

"""The tip offset on a second mesh: pooled energy-route fits at ``n_seg = 8`` and 12.

Runs (or reads) the full-resolution slab branches of sliding ``L = 0.5, 1, 2, 3 (unit fan), 4.29,
8`` and bonded ``L = 2, 4`` with ``n_seg = 12`` (finer angular resolution at every scale, 1.4-1.6e5 dofs,
about 3-4 minutes each on one idle core), then prints for both meshes the pooled tables of
:func:`pooled_fits.common_offset_table` and the resolved fits (the unit-fan
branches pooled; the others, sliding ``L = 0.5, 1`` and on ``n_seg = 8`` also sliding ``L = 3``,
whose default mesh has a fan of its own, each with its own offset), the ``n_seg = 8`` branches taken from
the Fig. 1c sweep store (docs/sweep.md). See docs/next_order.md, "The tip offset" and
"Resolved fits".

    python validation/tip_mesh_refinement.py [--sweep-store runs/sweep-fig1c/results]
                                             [--store runs/tip-mesh-n12] [--run] [--markdown FILE]
"""

from __future__ import annotations

from fe_branches import load_runs, run_specs, store_script_args, unit_fan_spec
from pooled_fits import (POOL_WINDOWS, common_offset_table, own_offset_tables, print_common, print_resolved,
                         print_sensitivity, resolved_pool)
from provenance import markdown_output

CASES = [("sliding", 2.0), ("sliding", 8.0), ("bonded", 4.0), ("sliding", 4.29), ("bonded", 2.0), ("sliding", 1.0),
         ("sliding", 0.5)]
UNIT_FAN_CASES = [("sliding", 3.0)]  # with the unit fan (validation/unit_fan_cells.py): in the pool
N_SEG = 12


def run_missing(store: str) -> None:
    """Compute the ``n_seg = 12`` branches not yet in ``store`` (serially, one thread)."""
    from inner.slab.simulation import SimulationSpec

    run_specs(store, [(SimulationSpec(support=s, L=L, faces="one", quick=False, n_seg=N_SEG),
                       f"{s}_L{L:g}_n{N_SEG}.json") for s, L in CASES]
              + [(unit_fan_spec(s, L, N_SEG), f"{s}_L{L:g}_n{N_SEG}_unit_fan.json") for s, L in UNIT_FAN_CASES])


def main(argv=None):
    args, c = store_script_args(__doc__, "runs/tip-mesh-n12", f"n_seg = {N_SEG}", run_missing, argv)
    fine = {k: v for k, v in load_runs([args.store]).items() if not k[3]}
    base = {k: v for k, v in load_runs([args.sweep_store]).items() if k in fine}
    if not fine:
        raise SystemExit(f"no n_seg = {N_SEG} branches in {args.store} (use --run)")
    from inner.slab.simulation import SimulationSpec

    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        for label, runs, n_seg in (("n_seg = 8 (the sweep's full mesh)", base, 8), (f"n_seg = {N_SEG}", fine, N_SEG)):
            print(f"\n=== {label}: {', '.join(f'{k[0]} L={k[1]:g}' for k in sorted(runs))}")
            mesh = SimulationSpec(quick=False, n_seg=n_seg).fine_mesh()
            for window, powers in POOL_WINDOWS:
                print_common(common_offset_table(runs, c, False, window, powers, mesh=mesh))
            pool = resolved_pool(runs, c, mesh=mesh, sensitivity=True)
            print_resolved(f"Resolved fits (higher orders free), common tip offset, {label}", [pool])
            print_sensitivity(f"The pooled b and held alpha under other fit choices, {label}", pool["sensitivity"])
            print_resolved(f"Resolved fits, own offset, {label}",
                           own_offset_tables(runs, c, exclude={tuple(k) for k in pool["keys"]}))


if __name__ == "__main__":
    main()

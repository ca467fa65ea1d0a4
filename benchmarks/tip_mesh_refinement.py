"""The tip offset on a second mesh (issue 11): pooled energy-route fits at ``n_seg = 8`` and 12.

Runs (or reads) the full-resolution slab branches of sliding ``L = 2, 8`` and bonded ``L = 4``
with ``n_seg = 12`` (finer angular resolution at every scale, 1.4-1.6e5 dofs, about 3-4
minutes each on one idle core), then prints the pooled tables of
:func:`benchmarks.next_order_fe.common_offset_table` for both meshes, the ``n_seg = 8``
branches taken from the Fig. 1c sweep store (docs/sweep.md). See docs/next_order.md, "The tip
offset".

    python benchmarks/tip_mesh_refinement.py [--sweep-store runs/sweep-fig1c/results]
                                             [--store runs/tip-mesh-n12] [--run]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import next_order_fe as nof  # noqa: E402

CASES = [("sliding", 2.0), ("sliding", 8.0), ("bonded", 4.0)]
N_SEG = 12


def run_missing(store: str) -> None:
    """Compute the ``n_seg = 12`` branches not yet in ``store`` (serially, one thread)."""
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(k, "1")
    from inner.slab.simulation import SimulationSpec
    from sulcasym.cli_common import json_safe
    from sulcasym.constants import load_cached_constants
    from sulcasym.sweep import simulate_task

    os.makedirs(store, exist_ok=True)
    for support, L in CASES:
        path = os.path.join(store, f"{support}_L{L:g}_n{N_SEG}.json")
        if os.path.exists(path):
            continue
        t0 = time.perf_counter()
        rec = simulate_task(SimulationSpec(support=support, L=L, faces="one", quick=False, n_seg=N_SEG),
                            load_cached_constants())
        rec["n_seg"] = N_SEG
        rec["task_seconds"] = time.perf_counter() - t0
        with open(path + ".tmp", "w") as f:
            json.dump(json_safe(rec), f)
        os.replace(path + ".tmp", path)
        print(f"{support} L={L:g}: {rec['task_seconds']:.0f} s, {rec['n_dofs']} dofs", flush=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sweep-store", default="runs/sweep-fig1c/results")
    p.add_argument("--store", default="runs/tip-mesh-n12")
    p.add_argument("--run", action="store_true", help="compute the missing n_seg = 12 branches first")
    args = p.parse_args(argv)
    if args.run:
        run_missing(args.store)
    from sulcasym.constants import load_cached_constants

    c = load_cached_constants()
    fine = {k: v for k, v in nof.load_runs([args.store]).items() if not k[3]}
    base = {k: v for k, v in nof.load_runs([args.sweep_store]).items() if k in fine}
    if not fine:
        raise SystemExit(f"no n_seg = {N_SEG} branches in {args.store} (use --run)")
    from inner.slab.simulation import SimulationSpec

    for label, runs, n_seg in (("n_seg = 8 (the sweep's full mesh)", base, 8), (f"n_seg = {N_SEG}", fine, N_SEG)):
        print(f"\n=== {label}: {', '.join(f'{k[0]} L={k[1]:g}' for k in sorted(runs))}")
        mesh = SimulationSpec(quick=False, n_seg=n_seg).fine_mesh()
        for window, powers in nof.POOL_WINDOWS:
            nof.print_common(nof.common_offset_table(runs, c, False, window, powers, mesh=mesh))


if __name__ == "__main__":
    main()

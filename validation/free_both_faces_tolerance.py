"""The unsupported slab at ``L = 1`` with creases on both faces, full mesh: a cross-check run.

The default run used to fail at its first depth step: the tip-depth Newton stalled at a scaled
residual of 1.3-2.7e-8 against its tolerance 1e-8 (three times). Newton now accepts such a state
at its residual floor (:mod:`inner.core.newton`, module notes), and the default run completes.
This script runs the same :class:`inner.slab.simulation.SimulationSpec` the old way, with the
residual tolerance raised to 3e-8 and the floor acceptance off (for this run only, by the
dataclass defaults of :class:`inner.core.newton.NewtonOptions`; the library keeps 1e-8), which
converges to the same states by the ordinary test: the two branches agree to 4e-9 in ``eps_0`` (docs/next_order.md, "Both
faces against one face"). It stores the record and prints its resolved own-offset row
(:func:`pooled_fits.own_offset_tables`). About 3 minutes on one idle core.

    python validation/free_both_faces_tolerance.py [--store runs/free-both-tol] [--run] [--markdown FILE]
"""

from __future__ import annotations

import argparse
import importlib

from fe_branches import load_runs, run_specs
from pooled_fits import own_offset_tables, print_resolved
from provenance import markdown_output

TOL_RES = 3e-8
NAME = "free_L1_both_tol3e-8.json"


def run(store: str) -> None:
    """Compute and store the branch (one thread) unless ``store`` has it: the default spec,
    the Newton tolerance raised for this process only."""
    from inner.slab.simulation import SimulationSpec

    import dataclasses

    nw = importlib.import_module("inner.core.newton")
    names = [f.name for f in dataclasses.fields(nw.NewtonOptions)]
    d = list(nw.NewtonOptions.__init__.__defaults__)  # one per field, in field order
    d[names.index("tol_res")] = TOL_RES
    d[names.index("floor_iters")] = 0  # the old way: no acceptance at the residual's floor
    nw.NewtonOptions.__init__.__defaults__ = tuple(d)
    run_specs(store, [(SimulationSpec(support="free", L=1.0, faces="both", quick=False), NAME)],
              extra={"note": f"diagnostic: Newton tol_res {TOL_RES:g} (library default 1e-8)"})


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--store", default="runs/free-both-tol", help="where the branch record is kept")
    p.add_argument("--run", action="store_true", help="compute the branch first if the store lacks it")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the table to FILE, headed by the command that made it")
    args = p.parse_args(argv)
    if args.run:
        run(args.store)
    runs = load_runs([args.store])
    if not runs:
        raise SystemExit(f"no branch in {args.store} (use --run)")
    from sulcasym.constants import load_cached_constants

    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        print_resolved(f"Resolved fit, own offset (Newton tolerance {TOL_RES:g})",
                       own_offset_tables(runs, load_cached_constants()))


if __name__ == "__main__":
    main()

"""``sulcasym simulate``: a full nonlinear slab branch compared with the theory.

Writes to ``--out``: ``result.json`` (``status``: ``running`` until the run ends, then
``complete``, ``interrupted`` or ``failed``; keys ``alpha_fe``, ``alpha_theory``, ``eps_c_fe``,
``eps_c``, ``a``, ``branch``, ...), ``branch.csv`` (each point appended and flushed as it
converges), ``bifurcation.png``, ``deformed.png`` and ``sulcus.vtu``. The outputs of an
earlier run in the same folder are removed first, so nothing stale is left. Progress goes to
stderr. :func:`sulcasym.fe.run_files.load_run` reads a finished or partial run.

With ``--loading growth`` (a film on a substrate of depth ``D``) the flat grown film's
stability is checked first by the FE; if it wrinkles below the crease threshold, that is the
result (``first_instability``: ``wrinkle``, the FE's and the theory's strains and growth ratios)
and no branch is traced.
"""

from __future__ import annotations

import argparse
import sys
import time

from outer.errors import ParameterError
from outer.validate import (L_R_MAX, SIM_L_MAX, SIM_L_MIN, check_bending_length, check_int,
                            check_output_dir, check_simulation_period)

from .. import __version__
from ..serialize import json_safe
from .common import (add_constant_overrides, add_constants, add_dry_run, add_problem, checked_type,
                     constants_from, emit_json, input_spec, problem_from_args)

NAME = "simulate"
HELP = "full nonlinear FE of a slab (or film) cell: branch vs theory"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_problem(parser)
    parser.add_argument("--L", type=checked_type(check_simulation_period, "real"), required=True,
                        help=f"reference period in thicknesses, {SIM_L_MIN:g} <= L <= "
                             f"{SIM_L_MAX:g}")
    parser.add_argument("--quick", action="store_true",
                        help="coarse meshes (about 15 s; the full resolution about 30 s)")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="output folder (created; earlier outputs in it are replaced)")
    parser.add_argument("--json", action="store_true", help="print the result JSON to stdout")
    add_constants(parser)
    add_constant_overrides(parser)
    parser.add_argument("--l-r", type=checked_type(check_bending_length, "real"),
                        default=0.0, help=f"surface bending regularisation length, 0 <= l_r <= "
                                          f"{L_R_MAX:g} (0: none, the mesh alone)")
    parser.add_argument("--stability-every", type=checked_type(lambda v: check_int(
        v, "stability_every", lo=0, hi=1000), "int"), default=0,
                        help="count unstable modes at every k-th branch point (slow; 0 = never)")
    add_dry_run(parser, "finite elements")


def plan(spec, problem, constants, out) -> dict:
    """What ``simulate`` would run: the cell, its fine mesh and the branch (``--dry-run``)."""
    from inner.slab.mesh import slab_cell_mesh

    mesh = slab_cell_mesh(spec.fine_mesh())
    if spec.substrate is not None:  # the film's cell and the substrate layer below it
        from outer.substrate_fe import with_substrate

        from inner.slab.cell import mesh_substrate_depth

        mesh = with_substrate(mesh, mesh_substrate_depth(spec.substrate[1], spec.cell_options["growth"]))
    n_v, n_e, n_t = mesh.p.shape[1], mesh.facets.shape[1], mesh.t.shape[1]
    return {"dry_run": True, **problem.to_json(), "L": spec.L, "quick": spec.quick,
            "elements": int(n_t), "dofs": int(2 * (n_v + n_e + n_t) + 3 * n_t),  # Q2 u, P1disc p
            "branch_points": int(len(spec.depth_grid())), "eps_c": constants.eps_c, "a": constants.a,
            "constants_source": constants.source, "out": str(out),
            "files": ["result.json", "branch.csv", "bifurcation.png", "deformed.png", "sulcus.vtu"]}


def run(args) -> int:
    from ..fe.comparison import run_comparison
    from ..fe.run_files import RunFiles, write_vtu
    from ..fe.spec import simulation_spec
    from ..plotting.simulation import plot_bifurcation, plot_deformed
    from ..theory import alpha

    problem = problem_from_args(args)
    constants = constants_from(args)
    spec = simulation_spec(problem, args.L, constants=constants, quick=args.quick,
                           stability_every=args.stability_every, l_r=args.l_r)
    if not problem.growth:  # refuses a flat layer already buckled (a grown film: the FE checks it)
        alpha(args.L, problem.support, problem.faces, constants)
    out = check_output_dir(args.out, "out", create=not args.dry_run)
    if args.dry_run:
        p = plan(spec, problem, constants, out)
        if args.json:
            emit_json(p, args)
        else:
            print(f"would simulate a {problem.describe()}, L = {spec.L:g} "
                  f"({'quick' if spec.quick else 'full'} meshes): {p['elements']} elements, about "
                  f"{p['dofs']} dofs, {p['branch_points']} branch points; eps_c = {constants.eps_c:.6f}, "
                  f"a = {constants.a:.6f}; into {out}/ ({', '.join(p['files'])})")
        return 0
    files = RunFiles(out, {"sulcasym_version": __version__, "input": input_spec(args)})
    files.start()
    t0 = time.perf_counter()

    def progress(msg):
        print(f"[simulate {time.perf_counter() - t0:7.1f}s] {msg}", file=sys.stderr, flush=True)

    try:
        result, record = run_comparison(spec, constants, progress, on_point=files.point)
    except KeyboardInterrupt:
        files.abort("interrupted", "interrupted by the user (Ctrl-C)")
        raise KeyboardInterrupt(f"{len(files.points)} branch points saved in {out}/branch.csv "
                                "(result.json: status interrupted)") from None
    except Exception as exc:
        files.abort("failed", f"{type(exc).__name__}: {exc}")
        raise
    record = json_safe(record)
    files.finish(record)
    if result is None:  # the flat grown film wrinkles first: no branch
        return _report_wrinkle(record, args)
    plot_bifurcation(record, out / "bifurcation.png")
    plot_deformed(result.cell, result.states, out / "deformed.png")
    write_vtu(result.cell, result.states[max(result.states)], out / "sulcus.vtu")
    progress(f"wrote {out}/result.json, branch.csv, bifurcation.png, deformed.png, sulcus.vtu")
    if args.json:
        emit_json({"status": "complete", **record}, args)
    else:
        th = record["alpha_theory"]
        known = isinstance(th, float) and th == th
        theory = f"{th:.4f}" if known else "not computed"
        rel = lambda v: f" ({100 * (v / th - 1):+.1f}% of the theory)" if known else ""  # noqa: E731
        print(f"alpha_theory = {theory}\n"
              f"alpha_fe (energy route, the better estimate) = {record['alpha_fe_energy']:.4f}"
              f"{rel(record['alpha_fe_energy'])}\n"
              f"alpha_fe (direct fit of the branch) = {record['alpha_fe']:.4f}{rel(record['alpha_fe'])}\n"
              f"eps_c_fe = {record['eps_c_fe']:.5f}   eps_c = {record['eps_c']:.5f}")
        if spec.loading == "growth":
            flat = (f"the flat film is stable up to eps = {record['flat_stable_up_to']:g}"
                    if record["flat_instability_fe"] is None else
                    f"the flat film wrinkles at eps = {record['flat_instability_fe']:.6f}, above eps_c")
            print(f"growth ratio at the threshold: g_c_fe = {1 / (1 - record['eps_c_fe']):.6f} (direct fit), "
                  f"{record['growth_ratio_c_fe_energy']:.6f} (energy route)   g_c = {record['growth_ratio_c']:.6f}; "
                  f"{flat}")
        if record["energy_route_note"]:
            print(f"note: {record['energy_route_note']}")
    return 0


def _report_wrinkle(record: dict, args) -> int:
    """The result of a grown film whose flat state wrinkles before it creases."""
    if args.json:
        emit_json({"status": "complete", **record}, args)
        return 0
    e, ew = record["flat_instability_fe"], record["wrinkling_theory"]
    print(f"the flat grown film wrinkles before it creases: FE eps = {e:.6f} (g = {1 / (1 - e):.6f}), "
          f"theory eps_w = {ew:.6f} (g_w = {1 / (1 - ew):.6f}, period {record['wrinkling_theory_period']:g}; "
          f"relative difference in eps {record['flat_instability_rel_error']:+.1e}); crease threshold "
          f"eps_c = {record['eps_c']:.6f} (g_c = {record['growth_ratio_c']:.6f})\n"
          f"the theory is taken at the substrate's depth at that strain, "
          f"{record['wrinkling_theory_depth']:.4g}: the cell is meshed in the grown film's frame, where the "
          f"substrate's depth is --substrate-depth at eps_c")
    return 0

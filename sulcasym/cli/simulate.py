"""``sulcasym simulate``: a full nonlinear slab branch compared with the theory.

Writes to ``--out``: ``result.json`` (``status``: ``running`` until the run ends, then
``complete``, ``interrupted`` or ``failed``; keys ``alpha_fe``, ``alpha_theory``, ``eps_c_fe``,
``eps_c``, ``a``, ``branch``, ...), ``branch.csv`` (each point appended and flushed as it
converges), ``bifurcation.png``, ``deformed.png`` and ``sulcus.vtu``. The outputs of an
earlier run in the same folder are removed first, so nothing stale is left. Progress goes to
stderr. :func:`sulcasym.fe.run_files.load_run` reads a finished or partial run.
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
                        help="coarse meshes (about half a minute)")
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

        mesh = with_substrate(mesh, spec.substrate[1])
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
    if problem.growth:
        raise ParameterError("--loading growth: the nonlinear FE of a grown film is not implemented "
                             "(the theory commands take it)", parameter="loading")
    spec = simulation_spec(problem, args.L, quick=args.quick, stability_every=args.stability_every,
                           l_r=args.l_r)
    constants = constants_from(args)
    alpha(args.L, problem.support, problem.faces, constants)  # refuses a flat layer already buckled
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
    plot_bifurcation(record, out / "bifurcation.png")
    plot_deformed(result.cell, result.states, out / "deformed.png")
    write_vtu(result.cell, result.states[max(result.states)], out / "sulcus.vtu")
    progress(f"wrote {out}/result.json, branch.csv, bifurcation.png, deformed.png, sulcus.vtu")
    if args.json:
        emit_json({"status": "complete", **record}, args)
    else:
        th = record["alpha_theory"]
        theory = f"{th:.4f}" if isinstance(th, float) and th == th else "not computed"
        print(f"alpha_theory = {theory}\n"
              f"alpha_fe (energy route, the better estimate) = {record['alpha_fe_energy']:.4f}\n"
              f"alpha_fe (direct fit of the branch) = {record['alpha_fe']:.4f}\n"
              f"eps_c_fe = {record['eps_c_fe']:.5f}   eps_c = {record['eps_c']:.5f}")
        if record["energy_route_note"]:
            print(f"note: {record['energy_route_note']}")
    return 0

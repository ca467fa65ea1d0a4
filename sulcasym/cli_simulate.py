"""``sulcasym simulate``: a full nonlinear slab branch compared with the theory.

Writes to ``--out``: ``branch.csv``, ``result.json`` (keys ``alpha_fe``, ``alpha_theory``,
``eps_c_fe``, ``eps_c``, ``a``, ``branch``, ...), ``bifurcation.png``, ``deformed.png`` and
``sulcus.vtu``. Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from .cli_common import add_faces, add_support, emit_json, json_safe, period


def add_args(parser: argparse.ArgumentParser) -> None:
    add_support(parser)
    parser.add_argument("--L", type=period, required=True, help="reference period (slab thicknesses)")
    add_faces(parser)
    parser.add_argument("--quick", action="store_true", help="coarse meshes (a minute or two)")
    parser.add_argument("--out", required=True, help="output directory (created)")
    parser.add_argument("--json", action="store_true", help="print the result JSON to stdout")
    parser.add_argument("--eps-c", type=float, default=None,
                        help="inner eps_c to compare with (default: the package cache)")
    parser.add_argument("--a", type=float, default=None,
                        help="inner dipole strength a (default: the package cache)")
    parser.add_argument("--l-r", type=float, default=0.0,
                        help="surface bending regularisation length (default 0: the mesh alone)")
    parser.add_argument("--stability-every", type=int, default=0,
                        help="count unstable modes at every k-th branch point (slow; 0 = never)")


def _constants(args):
    from .constants import InnerConstants, load_cached_constants

    if args.eps_c is not None and args.a is not None:
        return InnerConstants(eps_c=args.eps_c, a=args.a, source="command line")
    c = load_cached_constants()
    if args.eps_c is not None or args.a is not None:
        return InnerConstants(eps_c=args.eps_c if args.eps_c is not None else c.eps_c,
                              a=args.a if args.a is not None else c.a, source="command line + cache")
    return c


def run(args) -> int:
    from inner.slab.simulation import SimulationSpec

    from . import sim_plots
    from .simulation import run_comparison

    constants = _constants(args)
    spec = SimulationSpec(support=args.support, L=args.L, faces=args.faces, quick=args.quick,
                          stability_every=args.stability_every, l_r=args.l_r)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    def progress(msg):
        print(f"[simulate {time.perf_counter() - t0:7.1f}s] {msg}", file=sys.stderr, flush=True)

    result, record = run_comparison(spec, constants, progress)
    record = json_safe(record)
    (out / "result.json").write_text(json.dumps(record, indent=2))
    sim_plots.write_branch_csv(record, out / "branch.csv")
    sim_plots.plot_bifurcation(record, out / "bifurcation.png")
    sim_plots.plot_deformed(result.cell, result.states, out / "deformed.png")
    deepest = result.states[max(result.states)]
    sim_plots.write_vtu(result.cell, deepest, out / "sulcus.vtu")
    progress(f"wrote {out}/result.json, branch.csv, bifurcation.png, deformed.png, sulcus.vtu")
    if args.json:
        emit_json(record)
    else:
        print(f"alpha_fe = {record['alpha_fe']:.4f}   alpha_theory = {record['alpha_theory']}\n"
              f"alpha_fe (energy route) = {record['alpha_fe_energy']:.4f}\n"
              f"eps_c_fe = {record['eps_c_fe']:.5f}   eps_c = {record['eps_c']:.5f}")
        if record["energy_route_note"]:
            print(f"note: {record['energy_route_note']}")
    return 0

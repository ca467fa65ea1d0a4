"""``sulcasym sweep``: a grid of slab simulations on Dask, stored, tabled and plotted.

Writes to ``--out``: ``table.csv`` and ``table.parquet`` (one row per task), ``provenance.json``
(command, version, git commit, date, inner constants), ``alpha_L.png``
with ``--plot``, and (unless ``--store`` names another directory) the task results under
``results/<key>.json``. A progress bar goes to stderr when it is a terminal.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from outer.errors import ParameterError
from outer.problem import FACES, SUPPORT_NAMES
from outer.validate import (D_MAX, D_MIN, L_R_MAX, R_MAX, R_MIN, check_bending_length, check_int,
                            check_output_dir)

from .common import add_dry_run, checked_type, emit_json, modulus_ratio, substrate_depth

#: Seconds to wait for a scheduler given by --scheduler before giving up.
CONNECT_TIMEOUT = 5
#: Workers of the embedded cluster: each is a process of about 0.3 GB before its first task.
MAX_WORKERS = 64


NAME = "sweep"
HELP = "a grid of simulate tasks on Dask: stored, resumable, one table"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--spec", metavar="FILE", help="TOML sweep file (keys support, faces, L, resolution, "
                        "l_r); options given on the command line replace its values")
    parser.add_argument("--support", nargs="+", choices=SUPPORT_NAMES,
                        help="supports (required without --spec); substrate: a film on --substrate-modulus")
    parser.add_argument("--substrate-modulus", nargs="+", type=modulus_ratio, metavar="R",
                        help=f"with --support substrate: modulus ratios, {R_MIN:g} <= R <= {R_MAX:g}")
    parser.add_argument("--substrate-depth", nargs="+", type=substrate_depth, metavar="D",
                        help=f"with --support substrate: substrate depths on a rigid base, "
                             f"{D_MIN:g} <= D <= {D_MAX:g}")
    parser.add_argument("--faces", nargs="+", choices=FACES, help="faces (default: one)")
    parser.add_argument("--L", nargs="+", metavar="L", help="periods: numbers and/or start:stop:step ranges, "
                        "scheduled in the order given (required without --spec)")
    res = parser.add_mutually_exclusive_group()
    res.add_argument("--quick", action="store_true", help="coarse meshes (same as --resolution quick)")
    res.add_argument("--resolution", nargs="+", choices=("quick", "full"), help="mesh levels (default: full)")
    parser.add_argument("--l-r", nargs="+", type=checked_type(check_bending_length, "real"),
                        help=f"surface bending regularisation lengths, 0 <= l_r <= {L_R_MAX:g} (default 0)")
    parser.add_argument("--workers", type=checked_type(lambda v: check_int(
        v, "workers", lo=1, hi=MAX_WORKERS, reason="each worker is a process"), "int"), default=None,
                        help=f"single-threaded workers of the embedded LocalCluster, 1 <= workers <= "
                             f"{MAX_WORKERS} (default: one per core)")
    parser.add_argument("--dashboard", metavar="ADDRESS", default=None,
                        help="serve the embedded cluster's Dask dashboard at this address (e.g. :8787; "
                             "needs bokeh); default: no dashboard")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="connect to this Dask scheduler instead "
                        "(e.g. tcp://host:8786; start its workers with --nthreads 1)")
    parser.add_argument("--out", required=True, help="output directory (created)")
    parser.add_argument("--store", help="result store directory (default: OUT/results; share it between sweeps)")
    parser.add_argument("--retry-failed", action="store_true", help="recompute tasks stored as failed")
    parser.add_argument("--collect", action="store_true", help="run nothing: write the table (and plot) of what "
                        "the store holds now (tasks not stored yet are rows with status 'pending')")
    parser.add_argument("--plot", action="store_true", help="draw alpha(L): theory and FE points (OUT/alpha_L.png)")
    parser.add_argument("--json", action="store_true", help="print tasks, ran, cached, failed, table as JSON")
    add_dry_run(parser, "cluster, no task")


def grids_from_args(args) -> list:
    """The :class:`sulcasym.sweep.SweepGrid` list of the ``--spec`` file (one grid without it),
    each with the axes given on the command line replaced."""
    from ..sweep import SweepGrid, load_grid_file, parse_periods

    cli = {}
    if args.support:
        cli["support"] = tuple(args.support)
    if args.faces:
        cli["faces"] = tuple(args.faces)
    if args.L:
        cli["L"] = tuple(parse_periods(args.L))
    if args.quick or args.resolution:
        cli["resolution"] = ("quick",) if args.quick else tuple(args.resolution)
    if args.l_r:
        cli["l_r"] = tuple(args.l_r)
    for name in ("substrate_modulus", "substrate_depth"):
        if getattr(args, name):
            cli[name] = tuple(getattr(args, name))
    grids = []
    for axes in load_grid_file(args.spec) if args.spec else [{}]:
        axes = axes | cli
        for name in ("support", "L"):
            if name not in axes:
                raise ParameterError(f"--{name} is required (or give it in the --spec file)")
        grids.append(SweepGrid(**axes))
    return grids


def _progress_bar(n: int):
    """A tqdm bar on a terminal; otherwise nothing (the log says what finished)."""
    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=n, unit="task", file=sys.stderr, dynamic_ncols=True)


def _git_commit() -> str | None:
    """The commit of the package's checkout, if it is one (provenance only)."""
    import subprocess

    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=pathlib.Path(__file__).parent, capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None


def _provenance(args, constants, report) -> dict:
    from .. import __version__

    return {"command": "sulcasym " + " ".join(sys.argv[1:]) if sys.argv[0].endswith("sulcasym") else None,
            "argv": sys.argv, "version": __version__, "git_commit": _git_commit(),
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "store": str(report.store),
            "constants": {"eps_c": constants.eps_c, "a": constants.a, "source": constants.source},
            "tasks": report.tasks, "failed": report.failed}


def _connect(address: str):
    """A client of the scheduler at ``address``, or one line naming it (exit 2) if none answers
    within :data:`CONNECT_TIMEOUT` seconds."""
    from distributed import Client

    try:
        return Client(address, set_as_default=False, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ParameterError(f"--scheduler {address}: no Dask scheduler answered there within "
                             f"{CONNECT_TIMEOUT} s ({type(exc).__name__}); start one (dask scheduler) "
                             "or leave --scheduler out for a local cluster", parameter="scheduler") from None


def _run(args, specs, constants, store, bar):
    from .. import sweep

    def on_result(entry, cached):
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"{entry['spec']['support']} L={entry['spec']['L']:g} "
                                f"{'cached' if cached else entry['status']}")

    client = _connect(args.scheduler) if args.scheduler else sweep.local_client(args.workers, args.dashboard)
    try:
        return sweep.run_sweep(specs, constants, store, client, retry_failed=args.retry_failed, on_result=on_result)
    finally:
        if bar is not None:
            bar.close()
        cluster = client.cluster
        client.close()
        if cluster is not None and not args.scheduler:
            cluster.close()


def _dry_run(args, specs, constants, out, store_dir) -> int:
    """``--dry-run``: the tasks and how many the store already holds; nothing started."""
    from .. import sweep

    cached = 0
    if store_dir.is_dir():
        cached = sweep.collect(specs, constants, sweep.ResultStore(store_dir)).cached
    where = args.scheduler or f"a local cluster of {args.workers or 'one worker per core'}"
    plan = {"dry_run": True, "tasks": len(specs), "cached": cached, "to_run": 0 if args.collect else len(specs) - cached,
            "scheduler": args.scheduler, "workers": args.workers, "out": str(out), "store": str(store_dir),
            "constants": {"eps_c": constants.eps_c, "a": constants.a, "source": constants.source},
            "specs": [{"support": s.support, "faces": s.faces, "L": s.L, "quick": s.quick, "l_r": s.l_r,
                       **({"substrate": list(s.substrate)} if s.substrate else {})} for s in specs]}
    plan = {k: v for k, v in plan.items() if v is not None}  # no scheduler, no --workers: not given
    if args.json:
        emit_json(plan, args)
        return 0
    print(f"would {'collect' if args.collect else 'run'} {len(specs)} tasks ({cached} already in {store_dir}, "
          f"{plan['to_run']} to run) on {where}; table and provenance into {out}/")
    for s in specs[:20]:
        print(f"  {s.support} {s.faces} L={s.L:g} {'quick' if s.quick else 'full'} l_r={s.l_r:g}"
              + (f" R={s.substrate[0]:g} D={s.substrate[1]:g}" if s.substrate else ""))
    if len(specs) > 20:
        print(f"  ... and {len(specs) - 20} more")
    return 0


def run(args) -> int:
    from .. import sweep
    from ..constants import load_cached_constants

    sweep.check_dashboard(args.dashboard)
    if args.dashboard is not None and args.scheduler:
        raise ParameterError("--dashboard serves the embedded cluster's; a --scheduler has its own",
                             parameter="dashboard")
    if args.workers is not None and args.scheduler:
        raise ParameterError("--workers sets the embedded cluster; with --scheduler the cluster has its own",
                             parameter="workers")
    specs = list(dict.fromkeys(s for grid in grids_from_args(args) for s in grid.specs()))
    constants = load_cached_constants()
    out = check_output_dir(args.out, "out", create=not args.dry_run)
    store_dir = check_output_dir(args.store, "store", create=not args.dry_run) if args.store else out / "results"
    if args.dry_run:
        return _dry_run(args, specs, constants, out, store_dir)
    store = sweep.ResultStore(store_dir)
    t0 = time.perf_counter()
    bar = None if args.collect else _progress_bar(len(specs))
    if args.collect:
        report = sweep.collect(specs, constants, store)
    else:
        report = _run(args, specs, constants, store, bar)
    table = sweep.sweep_table(report.entries)
    csv, parquet = sweep.write_table(table, out)
    (out / "provenance.json").write_text(json.dumps(_provenance(args, constants, report), indent=2))
    if args.plot:
        from ..plotting.sweep import plot_alpha_sweep

        plot_alpha_sweep(table, out / "alpha_L.png", constants)
    summary = {"tasks": report.tasks, "ran": report.ran, "cached": report.cached, "failed": report.failed,
               "table": str(csv), "parquet": str(parquet), "store": str(store.root),
               "seconds": time.perf_counter() - t0}
    if args.json:
        emit_json(summary, args)
    else:
        print(f"{report.tasks} task{'s' if report.tasks != 1 else ''}: {report.ran} ran, {report.cached} cached, {report.failed} failed "
              f"({summary['seconds']:.1f} s)\ntable: {csv}")
        for e in report.entries:
            if e["status"] == "failed":
                print(f"failed: {e['spec']['support']} L={e['spec']['L']:g}: {e['error']}")
    return 0

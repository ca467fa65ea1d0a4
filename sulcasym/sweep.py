"""Sweeps of slab simulations on Dask: a grid of specs, a content-addressed store, one table.

Scaling: as :mod:`sulcasym.simulation` (lengths by the reference slab thickness).

Each grid point is one task, ``task(spec, constants) -> record`` (by default
:func:`simulate_task`: :func:`sulcasym.simulation.run_comparison`, whose record is the JSON of
``sulcasym simulate`` with the full branch), run on a ``dask.distributed`` cluster. The client
stores each finished task atomically (write to a temporary file, ``os.replace``) under the
content address of its spec, the package version, the inner constants and the task function
(:func:`task_key`), so a second run of the same sweep computes nothing and an interrupted sweep
resumes where it stopped. A task that raises is stored as ``status = 'failed'`` with its
message (and, for a convergence failure, the last iterations of each failed solve under
``convergence``: :func:`outer.errors.convergence_chain`); a worker that dies mid-task is retried by the scheduler on another worker
(``distributed.scheduler.allowed-failures`` times) and then stored as failed: every grid point
ends as exactly one row of :func:`sweep_table`.

Threads: each worker runs one task at a time (``threads_per_worker=1``) and MKL (PARDISO),
OpenMP and OpenBLAS are pinned to one thread, by the environment of the worker processes
(:data:`SINGLE_THREAD_ENV`, set before they import numpy) and again inside every task with
:func:`threadpoolctl.threadpool_limits` (for workers this module did not start).

Expected runtime: the engine adds well under a second per task (``docs/sweep.md``); a task is a
simulation, about 2 minutes (``--quick``) to several minutes (full resolution) on one core.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import logging
import math
import os
import socket
import tempfile
import time
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path

from outer.errors import ParameterError, convergence_chain
from outer.validate import check_simulation_period
from outer.modes import SUPPORTS

# The one place this module reaches into inner/ (kept together for the package layout change).
from inner.slab.simulation import SimulationSpec

from . import __version__
from .cli_common import json_safe
from .constants import InnerConstants
from outer.pattern import FACES

__all__ = ["SweepGrid", "ResultStore", "SweepReport", "SINGLE_THREAD_ENV", "parse_periods", "load_grid_file",
           "task_key", "simulate_task", "run_sweep", "collect", "local_client", "sweep_table", "write_table"]

log = logging.getLogger(__name__)

SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
RESOLUTIONS = ("quick", "full")


def parse_periods(items) -> list[float]:
    """Periods from numbers and ``'start:stop:step'`` ranges (``stop`` included when it lies
    on the grid), in the order given, duplicates dropped. Each period must be finite and > 0."""
    out: list[float] = []
    for item in items:
        if isinstance(item, str) and ":" in item:
            try:
                start, stop, step = (float(x) for x in item.split(":"))
            except ValueError:
                raise ParameterError(f"L range {item!r} must read start:stop:step (three numbers)",
                                     parameter="L") from None
            if not (step > 0 and stop >= start and math.isfinite(stop)):
                raise ParameterError(f"L range {item!r} needs step > 0 and stop >= start", parameter="L")
            n = int(math.floor((stop - start) / step + 1e-9))
            out += [round(start + k * step, 10) for k in range(n + 1)]
        else:
            try:
                out.append(float(item))
            except ValueError:
                raise ParameterError(f"L = {item!r} must be a number or a start:stop:step range",
                                     parameter="L") from None
    return [check_simulation_period(L) for L in dict.fromkeys(out)]


@dataclass(frozen=True)
class SweepGrid:
    """The grid of a sweep: every combination of its axes is one :class:`SimulationSpec`.

    Parameters
    ----------
    support, faces
        Tuples of supports (``sliding``, ``bonded``, ``free``) and faces (``one``, ``both``).
    L
        Periods, in the order their tasks should be scheduled (earlier first).
    resolution
        ``'quick'`` (coarse meshes) and/or ``'full'``.
    l_r
        Surface bending regularisation lengths (``>= 0``).
    """

    support: tuple = ("sliding",)
    faces: tuple = ("one",)
    L: tuple = (2.0,)
    resolution: tuple = ("full",)
    l_r: tuple = (0.0,)

    def __post_init__(self):
        for name, allowed in (("support", SUPPORTS), ("faces", FACES), ("resolution", RESOLUTIONS)):
            values = getattr(self, name)
            if not values or any(v not in allowed for v in values):
                raise ParameterError(f"{name} = {list(values)} must be a non-empty list of {', '.join(allowed)}")
        if not self.L:
            raise ParameterError("L must name at least one period")
        if not self.l_r or any(not (math.isfinite(x) and x >= 0) for x in self.l_r):
            raise ParameterError(f"l_r = {list(self.l_r)} must be lengths >= 0")

    def specs(self) -> list[SimulationSpec]:
        """The tasks, period-major (all supports at the first period first), duplicates dropped.
        Invalid combinations (``faces='both'`` on a supported slab) raise ``ParameterError``."""
        out = [SimulationSpec(support=s, L=float(L), faces=f, quick=r == "quick", l_r=float(lr))
               for L, s, f, r, lr in itertools.product(self.L, self.support, self.faces, self.resolution, self.l_r)]
        return list(dict.fromkeys(out))


_AXES = ("support", "faces", "L", "resolution", "l_r")


def load_grid_file(path) -> list[dict]:
    """The grids of a TOML sweep file, each a dict of :class:`SweepGrid` fields, in order.

    Either one grid at the top level (``support = ["sliding"]``, ``L = [0.5, "1:8:0.5"]``,
    ``resolution = ["full"]``, ``faces = ["one"]``, ``l_r = [0.0]``; scalars are accepted for
    lists) or several as ``[[grid]]`` tables, whose tasks are scheduled one grid after the
    other. Unknown keys raise ``ParameterError``."""
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"sweep file {path}: {exc}") from None
    tables = data.pop("grid") if isinstance(data.get("grid"), list) else []
    if data and tables:
        raise ParameterError(f"sweep file {path}: give the axes at the top level or in [[grid]] tables, not both")
    out = []
    for table in tables or [data]:
        unknown = set(table) - set(_AXES)
        if unknown:
            raise ParameterError(f"sweep file {path}: unknown keys {sorted(unknown)} (use {', '.join(_AXES)})")
        axes = {k: tuple(v) if isinstance(v, list) else (v,) for k, v in table.items()}
        if "L" in axes:
            axes["L"] = tuple(parse_periods(axes["L"]))
        if "l_r" in axes:
            axes["l_r"] = tuple(float(x) for x in axes["l_r"])
        out.append(axes)
    return out


def _task_name(task) -> str:
    return f"{task.__module__}.{task.__qualname__}"


def task_key(spec: SimulationSpec, constants: InnerConstants, task=None) -> str:
    """The content address (sha256 hex) of a task: its full spec, the package version, the
    inner constants' values and the task function's name."""
    payload = {"spec": asdict(spec), "version": __version__, "task": _task_name(task or simulate_task),
               "constants": {"eps_c": repr(constants.eps_c), "a": repr(constants.a), "b": repr(constants.b)}}
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=repr).encode()).hexdigest()


def _plain(value):
    """JSON for numpy scalars and arrays."""
    return value.tolist() if hasattr(value, "tolist") else repr(value)


class ResultStore:
    """A directory of task results, one JSON file per content address (``<key>.json``),
    each written atomically, so a reader never sees a half-written result."""

    def __init__(self, root):
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.root / f"{key}.json"

    def get(self, key: str) -> dict | None:
        p = self.path(key)
        return json.loads(p.read_text()) if p.is_file() else None

    def put(self, key: str, entry: dict) -> Path:
        fd, tmp = tempfile.mkstemp(dir=self.root, prefix=f".{key[:12]}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as f:
                json.dump(json_safe(entry), f, indent=1, default=_plain)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path(key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return self.path(key)


def simulate_task(spec: SimulationSpec, constants: InnerConstants) -> dict:
    """The default task: the comparison record of one simulation (with its branch)."""
    from .simulation import run_comparison

    _, record = run_comparison(spec, constants, progress=lambda m: log.debug("%s L=%g: %s", spec.support, spec.L, m))
    return record


def _execute(task, spec: SimulationSpec, constants: InnerConstants) -> dict:
    """Run one task on a worker, single-threaded; an exception becomes a failed outcome."""
    for k, v in SINGLE_THREAD_ENV.items():  # effective for libraries not yet loaded
        os.environ.setdefault(k, v)
    from threadpoolctl import threadpool_limits

    t0, c0 = time.perf_counter(), time.thread_time()
    outcome = {"status": "ok", "error": None, "record": None, "worker": f"{socket.gethostname()}:{os.getpid()}",
               "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    with threadpool_limits(limits=1):
        try:
            outcome["record"] = task(spec, constants)
        except Exception as exc:  # recorded, the sweep goes on
            outcome.update(status="failed", error=f"{type(exc).__name__}: {exc}")
            chain = convergence_chain(exc)
            if chain:  # the iterations that failed (and any retry's), for diagnosis
                outcome["convergence"] = chain
    outcome |= {"task_seconds": time.perf_counter() - t0, "task_cpu_seconds": time.thread_time() - c0}
    return outcome


@dataclass
class SweepReport:
    """What one invocation did: counts, the entries in grid order, and its wall time."""

    keys: list
    entries: list
    ran: int
    cached: int
    seconds: float
    store: Path = field(repr=False, default=None)

    @property
    def tasks(self) -> int:
        return len(self.entries)

    @property
    def failed(self) -> int:
        return sum(e["status"] == "failed" for e in self.entries)


def run_sweep(specs, constants: InnerConstants, store: ResultStore, client, task=None, retry_failed: bool = False,
              on_result=None) -> SweepReport:
    """Run the specs not yet in ``store`` on the Dask ``client``; returns a :class:`SweepReport`.

    Tasks are submitted in the order of ``specs`` with decreasing priority (the first finish
    first); each result is stored as soon as it arrives. ``on_result(entry, cached)`` is called
    for every task (cached ones first). ``retry_failed`` recomputes stored failures."""
    task = task or simulate_task
    t0 = time.perf_counter()
    keys = list(dict.fromkeys(task_key(s, constants, task) for s in specs))
    by_key = {task_key(s, constants, task): s for s in specs}
    entries, todo = {}, []
    for key in keys:
        entry = store.get(key)
        if entry is not None and (entry["status"] == "ok" or not retry_failed):
            entries[key] = entry
            if on_result:
                on_result(entry, True)
        else:
            todo.append(key)
    cached = len(entries)
    log.info("sweep: %d tasks, %d cached, %d to run", len(keys), cached, len(todo))
    with client.as_current():  # as_completed finds the client of the futures
        return _gather(client, task, todo, by_key, entries, cached, keys, constants, store, on_result, t0)


def _gather(client, task, todo, by_key, entries, cached, keys, constants, store, on_result, t0) -> SweepReport:
    from distributed import as_completed

    futures = {client.submit(_execute, task, by_key[k], constants, key=f"sulcasym-sweep-{k}",
                             priority=len(todo) - i): k for i, k in enumerate(todo)}
    try:  # results are gathered as they finish and then released, so a worker's later death loses none
        for fut, outcome in as_completed(futures, with_results=True, raise_errors=False):
            key = futures.pop(fut)
            if fut.status != "finished":  # the worker died (KilledWorker) or the task was lost
                exc = fut.exception()
                outcome = {"status": "failed", "error": f"{type(exc).__name__}: {exc}", "record": None,
                           "worker": None, "started": None, "task_seconds": float("nan")}
            fut.release()
            entry = {"key": key, "spec": asdict(by_key[key]), "version": __version__, "task": _task_name(task),
                     "constants": {"eps_c": constants.eps_c, "a": constants.a, "b": constants.b,
                                   "source": constants.source}} | outcome
            store.put(key, entry)
            entries[key] = json.loads(json.dumps(json_safe(entry), default=_plain))
            log.info("sweep: finished %s L=%g (%s, %.0f s)", by_key[key].support, by_key[key].L, outcome["status"],
                     outcome["task_seconds"])
            if outcome["status"] != "ok":
                log.warning("sweep task %s L=%g failed: %s", by_key[key].support, by_key[key].L, outcome["error"])
            if on_result:
                on_result(entries[key], False)
    finally:
        for fut in futures:  # an interrupted sweep leaves no tasks behind on a shared scheduler
            if not fut.done():
                fut.cancel()
    return SweepReport(keys=keys, entries=[entries[k] for k in keys], ran=len(todo), cached=cached,
                       seconds=time.perf_counter() - t0, store=store.root)


# Tasks run for minutes: no statistical profiler in the workers (a stack sample every 10 ms by
# default) and slower memory/system polling, which cost CPU the simulations share.
_QUIET_CLUSTER = {"distributed.worker.profile.enabled": False, "distributed.worker.memory.monitor-interval": "1s",
                  "distributed.admin.system-monitor.interval": "2s"}


def collect(specs, constants: InnerConstants, store: ResultStore, task=None) -> SweepReport:
    """The report of what ``store`` holds for ``specs``, computing nothing: tasks not stored
    yet (e.g. of a sweep still running) are entries with ``status = 'pending'``."""
    task = task or simulate_task
    t0 = time.perf_counter()
    by_key = {task_key(s, constants, task): s for s in specs}
    entries = [store.get(k) or {"key": k, "spec": asdict(s), "status": "pending", "error": None, "record": None}
               for k, s in by_key.items()]
    return SweepReport(keys=list(by_key), entries=entries, ran=0,
                       cached=sum(e["status"] != "pending" for e in entries), seconds=time.perf_counter() - t0,
                       store=store.root)


def local_client(n_workers: int | None = None):
    """A ``Client`` on an embedded ``LocalCluster``: ``n_workers`` (default: one per core)
    single-threaded worker processes with :data:`SINGLE_THREAD_ENV`, no dashboard, no worker
    profiler."""
    import dask
    from distributed import Client, LocalCluster

    n = n_workers or os.cpu_count() or 1
    if n < 1:
        raise ParameterError(f"workers = {n} must be >= 1")
    with dask.config.set(_QUIET_CLUSTER | {"distributed.nanny.pre-spawn-environ": SINGLE_THREAD_ENV}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               scheduler_port=0, env=SINGLE_THREAD_ENV, silence_logs=logging.ERROR)
    return Client(cluster, set_as_default=False)


_SPEC_COLUMNS = ("support", "L", "faces", "quick", "l_r", "n_seg", "r_min", "h_max", "h_fit", "fit_order",
                 "eps_nucleate", "aspect", "stability_every")
_RECORD_COLUMNS = ("alpha_fe", "alpha_fe_stderr", "alpha_fe_energy", "alpha_fe_energy_stderr", "alpha_theory",
                   "alpha_rel_error", "alpha_energy_rel_error", "alpha_fe_linear_fit", "eps_c_fe",
                   "eps_c_fe_stderr", "eps_c_fe_energy", "eps_c", "a", "a_fe_energy", "reduced_energy_fe",
                   "reduced_energy_theory", "theory_note", "fit_points", "n_dofs", "smallest_element")


def sweep_table(entries):
    """One row per task (a ``pandas.DataFrame``): spec, status and error, ``alpha_fe`` both
    routes with their window spreads (``*_spread_lo``/``_hi``), ``eps_c_fe``, theory values,
    the simulation's and the task's seconds, the worker and the store key."""
    import pandas as pd

    rows = []
    for e in entries:
        spec, rec = e["spec"], e.get("record") or {}
        row = {k: spec.get(k) for k in _SPEC_COLUMNS}
        row["h_fit"] = None if row["h_fit"] is None else ":".join(f"{x:g}" for x in row["h_fit"])
        row |= {"status": e["status"], "error": e.get("error")}
        row |= {k: rec.get(k) for k in _RECORD_COLUMNS}
        for name, col in (("alpha_fe_window_spread", "alpha_fe"), ("alpha_fe_energy_window_spread", "alpha_fe_energy")):
            lo, hi = rec.get(name) or (None, None)
            row |= {f"{col}_spread_lo": lo, f"{col}_spread_hi": hi}
        row |= {"simulate_seconds": rec.get("seconds"), "task_seconds": e.get("task_seconds"),
                "task_cpu_seconds": e.get("task_cpu_seconds"),
                "worker": e.get("worker"), "started": e.get("started"), "version": e.get("version"),
                "key": e["key"]}
        rows.append(row)
    table = pd.DataFrame(rows)
    for col in table.columns:  # None in a numeric column is a missing value
        if col not in ("support", "faces", "h_fit", "status", "error", "theory_note", "worker", "started",
                       "version", "key", "quick"):
            table[col] = pd.to_numeric(table[col], errors="coerce")
    return table


def write_table(table, out) -> tuple[Path, Path]:
    """Write ``table`` as ``out/table.csv`` and ``out/table.parquet`` (each atomically)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = out / "table.csv", out / "table.parquet"
    for path, write in zip(paths, (lambda p: table.to_csv(p, index=False), lambda p: table.to_parquet(p, index=False))):
        tmp = path.with_name(f".{path.name}.tmp")
        write(tmp)
        os.replace(tmp, path)
    return paths

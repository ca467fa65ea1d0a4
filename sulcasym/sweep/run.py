"""Running a sweep on Dask: the task, its single-threaded execution, scheduling and collection.

Scaling: as :mod:`sulcasym.fe.comparison`.
"""

from __future__ import annotations

import json
import logging
import os
import re
import socket
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from inner.slab.simulation import SimulationSpec
from outer.errors import ParameterError, convergence_chain

from .. import __version__
from ..constants import InnerConstants
from ..serialize import json_safe
from .store import ResultStore, json_default, task_key, task_name

__all__ = ["simulate_task", "run_sweep", "collect", "local_client", "SweepReport", "SINGLE_THREAD_ENV"]

log = logging.getLogger(__name__)

SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def simulate_task(spec: SimulationSpec, constants: InnerConstants) -> dict:
    """The default task: the comparison record of one simulation (with its branch)."""
    from ..fe.comparison import run_comparison

    _, record = run_comparison(spec, constants, progress=lambda m: log.debug("%s L=%g: %s", spec.support, spec.L, m))
    return record


simulate_task.task_name = "sulcasym.sweep.simulate_task"  # pinned: see sulcasym.sweep.store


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
            entry = {"key": key, "spec": asdict(by_key[key]), "version": __version__, "task": task_name(task),
                     "constants": {"eps_c": constants.eps_c, "a": constants.a, "b": constants.b,
                                   "source": constants.source}} | outcome
            store.put(key, entry)
            entries[key] = json.loads(json.dumps(json_safe(entry), default=json_default))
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


def check_dashboard(address):
    """A dashboard address ``HOST:PORT`` or ``:PORT`` (``None``: no dashboard)."""
    if address is not None and not (isinstance(address, str) and re.fullmatch(r"[\w.\-]*:\d{1,5}", address)):
        raise ParameterError(f"dashboard = {address!r} is not an address HOST:PORT or :PORT (e.g. :8787)",
                             parameter="dashboard")
    return address


def local_client(n_workers: int | None = None, dashboard: str | None = None):
    """A ``Client`` on an embedded ``LocalCluster``: ``n_workers`` (default: one per core)
    single-threaded worker processes with :data:`SINGLE_THREAD_ENV`, no worker profiler, and a
    dashboard only when ``dashboard`` gives its address (e.g. ``":8787"``)."""
    import dask
    from distributed import Client, LocalCluster

    n = n_workers or os.cpu_count() or 1
    if n < 1:
        raise ParameterError(f"workers = {n} must be >= 1", parameter="workers")
    dashboard = check_dashboard(dashboard)
    with dask.config.set(_QUIET_CLUSTER | {"distributed.nanny.pre-spawn-environ": SINGLE_THREAD_ENV}):
        # without a dashboard the scheduler's own HTTP server (health, metrics) still listens:
        # on a free port, not on 8787, and with no dashboard routes
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=dashboard or ":0",
                               scheduler_port=0, env=SINGLE_THREAD_ENV, silence_logs=logging.ERROR,
                               scheduler_kwargs={"dashboard": dashboard is not None})
    return Client(cluster, set_as_default=False)

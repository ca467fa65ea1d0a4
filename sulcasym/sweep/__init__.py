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

from .grid import MAX_PERIODS, RESOLUTIONS, SweepGrid, load_grid_file, parse_periods
from .run import SINGLE_THREAD_ENV, SweepReport, check_dashboard, collect, local_client, run_sweep, simulate_task
from .store import DEFAULT_TASK_NAME, ResultStore, task_key
from .table import sweep_table, write_table

__all__ = ["SweepGrid", "ResultStore", "check_dashboard", "SweepReport", "SINGLE_THREAD_ENV", "RESOLUTIONS", "MAX_PERIODS",
           "DEFAULT_TASK_NAME",
           "parse_periods", "load_grid_file", "task_key", "simulate_task", "run_sweep", "collect",
           "local_client", "sweep_table", "write_table"]

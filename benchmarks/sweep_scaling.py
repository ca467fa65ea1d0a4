"""Benchmark: the sweep engine's speed-up on 2 workers against 1, and its per-task overhead.

All in one run (so the ratios share the machine's load):

1. ``--n-tasks`` coarse FE tasks (periods ``L0, L0 + 0.25, ...``; the cheap spec of
   ``tests/sweep/test_sweep.py`` unless ``--quick``) on a ``LocalCluster`` of 1 worker, then of 2
   workers, each into a fresh store: the speed-up is the ratio of the two sweeps' wall times.
2. The same sweep again on the 2-worker store: the resume's wall time and its ``ran`` count.
3. The engine's overhead: one of those tasks as a plain in-process ``simulate`` call against
   its ``task_seconds`` in the worker, and ``--n-noop`` no-op tasks through the engine
   (submit, pickle, gather, atomic store write) per task.

Usage (about 10 minutes on an idle 2-core machine; ``--task cpu`` about 1 minute)::

    python benchmarks/sweep_scaling.py --out sweep_bench.json
    python benchmarks/sweep_scaling.py --task cpu --out sweep_bench_cpu.json
"""

import argparse
import json
import logging
import os
import tempfile
import time

from sulcasym import sweep
from sulcasym.constants import load_cached_constants
from inner.slab.simulation import SimulationSpec


def noop_task(spec, constants):
    return {"L": spec.L}


def cpu_task(spec, constants):
    """Fixed single-threaded work (dense LU solves, ~2-3 s on an idle core): the engine's
    scaling without the FE's memory traffic."""
    import numpy as np

    rng = np.random.default_rng(int(100 * spec.L))
    A = rng.standard_normal((300, 300)) + 300 * np.eye(300)
    x = np.ones(300)
    for _ in range(1500):
        x = np.linalg.solve(A, x) * 300
    return {"L": spec.L, "x0": float(x[0])}


def _sweep(specs, constants, n_workers, store_dir, task=None):
    """One sweep on a fresh LocalCluster: its report, the cluster's start-up seconds, and the
    CPU seconds of this process (client, scheduler and nannies) during the sweep."""
    t0 = time.perf_counter()
    client = sweep.local_client(n_workers)
    t_up = time.perf_counter() - t0
    try:
        c0 = time.process_time()
        report = sweep.run_sweep(specs, constants, sweep.ResultStore(store_dir), client, task=task)
        cpu = time.process_time() - c0
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
    return report, t_up, cpu


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-tasks", type=int, default=4)
    p.add_argument("--n-noop", type=int, default=20)
    p.add_argument("--L0", type=float, default=1.0)
    p.add_argument("--quick", action="store_true", help="the --quick spec instead of the cheap test spec")
    p.add_argument("--task", choices=("fe", "cpu"), default="fe", help="FE tasks, or fixed dense-LU work")
    p.add_argument("--out", help="write the measurements as JSON")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    constants = load_cached_constants()
    cheap = {} if args.quick else dict(r_min=1e-3, h_max=0.07)  # tests/sweep/test_sweep.py::test_one_real_coarse_task
    specs = [SimulationSpec("sliding", args.L0 + 0.25 * k, quick=True, **cheap) for k in range(args.n_tasks)]
    root = tempfile.mkdtemp(prefix="sweep_bench_")
    out = {"load_before": os.getloadavg(), "n_tasks": args.n_tasks, "spec": repr(specs[0])}

    task = cpu_task if args.task == "cpu" else None
    out["task"] = args.task
    one, up1, _ = _sweep(specs, constants, 1, f"{root}/w1", task)
    two, up2, _ = _sweep(specs, constants, 2, f"{root}/w2", task)
    again, _, _ = _sweep(specs, constants, 2, f"{root}/w2", task)
    out |= {"seconds_1_worker": one.seconds, "seconds_2_workers": two.seconds, "speedup": one.seconds / two.seconds,
            "cluster_startup_seconds": [up1, up2], "failed": [one.failed, two.failed],
            "resume_seconds": again.seconds, "resume_ran": again.ran, "resume_cached": again.cached}

    t0, c0 = time.perf_counter(), time.process_time()
    (task or sweep.simulate_task)(specs[0], constants)
    plain, plain_cpu = time.perf_counter() - t0, time.process_time() - c0
    in_worker = one.entries[0]["task_seconds"]
    noop, _, noop_cpu = _sweep([SimulationSpec("sliding", 1.0 + 0.01 * k) for k in range(args.n_noop)], constants, 1,
                     f"{root}/noop", task=noop_task)
    out |= {"plain_simulate_seconds": plain, "task_seconds_in_worker": in_worker,
            "in_worker_over_plain": in_worker / plain, "plain_cpu_seconds": plain_cpu,
            "task_cpu_seconds_in_worker": one.entries[0]["task_cpu_seconds"],
            "in_worker_cpu_over_plain": one.entries[0]["task_cpu_seconds"] / plain_cpu,
            "engine_seconds_per_noop_task": noop.seconds / args.n_noop,
            "client_cpu_seconds_per_noop_task": noop_cpu / args.n_noop,
            "sum_task_seconds_1_worker": sum(e["task_seconds"] for e in one.entries),
            "load_after": os.getloadavg()}
    print(json.dumps(out, indent=2))
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

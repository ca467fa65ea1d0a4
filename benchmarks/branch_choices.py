"""What each choice of the tip-depth continuation saves, one at a time, on one branch.

Usage::

    python benchmarks/branch_choices.py [--support sliding] [--L 2] [--quick] [--json FILE]

Runs :func:`inner.slab.simulation.simulate` (full resolution unless ``--quick``) in this
process, each variant twice, interleaved: as it is; without the self-similar predictor
(:class:`inner.slab.similarity.SimilarityPredictor` replaced by the plain secant); with the
crease transferred unscaled (converged at the coarse mesh's depth, then pinned at the nearest
grid depth, as before the scaled transfer); and with ``q**2`` steps beyond 1.5 times the fit
range (the deep part of the bifurcation diagram; not used: it saves nothing). Prints for each the CPU seconds (median of the two), the
branch points, the Newton iterates (one per residual evaluation of an iterate, in every solve,
the failed attempts' included; nucleation too), the Newton steps of the kept branch points, and
the ``alpha_fe`` of both routes (which must not move). The machine should be otherwise idle.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import statistics
import time

import numpy as np

import inner.slab.simulation as simulation
from inner.slab.simulation import SimulationSpec, simulate
from outer.fe.threads import single_threaded


class _Counter(logging.Handler):
    """Newton iterates, from the solver's debug records (one per iterate)."""

    def __init__(self):
        super().__init__(logging.DEBUG)
        self.iterations = 0

    def emit(self, record):
        if record.getMessage().startswith("cell newton"):
            self.iterations += 1


def _deep_steps(spec: SimulationSpec) -> np.ndarray:
    """The depth grid with every other depth beyond 1.5 times the fit range, from the deepest."""
    q = spec.fine_mesh().ratio
    k_hi = int(np.floor(np.log(2.0 / spec.fit_range[0]) / np.log(q)))
    k_lo = int(np.ceil(np.log(1.0 / spec.h_max) / np.log(q)))
    k = np.arange(k_lo, k_hi + 1)
    k_deep = int(np.ceil(np.log(1.0 / (1.5 * spec.fit_range[1])) / np.log(q)))
    return q ** -k[(k >= k_deep) | ((k - k_lo) % 2 == 0)].astype(float)


def _unscaled_start(spec, st, depth, fine, say):
    """Converge the transferred (unscaled) crease at its own depth, then pinned at ``depth``."""
    from inner.core.newton import NewtonOptions

    st = fine.solve(st, depth=fine.h(st), options=NewtonOptions(max_iter=40))
    return fine.solve(st, depth=depth, options=NewtonOptions(max_iter=40))


@contextlib.contextmanager
def _variant(name: str):
    """Patch the module for one variant (:data:`VARIANTS`)."""
    saved = (simulation.SimilarityPredictor, SimulationSpec.depth_grid, simulation.transfer,
             simulation._switch_on_bending)
    if name == "plain secant":
        simulation.SimilarityPredictor = lambda cell: (lambda st, prev, h: None)
    elif name == "unscaled transfer":
        simulation.transfer = lambda st, src, dst, depth=None: saved[2](st, src, dst)
        simulation._switch_on_bending = _unscaled_start
    elif name == "q**2 deep steps":
        SimulationSpec.depth_grid = _deep_steps
    try:
        yield
    finally:
        (simulation.SimilarityPredictor, SimulationSpec.depth_grid, simulation.transfer,
         simulation._switch_on_bending) = saved


VARIANTS = ("as is", "plain secant", "unscaled transfer", "q**2 deep steps")


def run(spec: SimulationSpec, name: str) -> dict:
    counter = _counter()
    with _variant(name), single_threaded():
        counter.iterations = 0
        c0, t0 = time.process_time(), time.perf_counter()
        r = simulate(spec)
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
    return {"variant": name, "cpu": cpu, "wall": wall, "points": len(r.points),
            "iterations": counter.iterations, "branch_iterations": int(sum(p.iterations for p in r.points)),
            "alpha_fe": r.fit.alpha, "alpha_fe_energy": r.fit_energy.alpha}


def _counter() -> _Counter:
    log = logging.getLogger("inner.core.newton")
    for h in log.handlers:
        if isinstance(h, _Counter):
            return h
    h = _Counter()
    log.addHandler(h)
    log.setLevel(logging.DEBUG)
    log.propagate = False
    return h


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--support", default="sliding")
    ap.add_argument("--L", type=float, default=2.0)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", default=None, help="write the runs to FILE")
    opts = ap.parse_args(argv)
    spec = SimulationSpec(support=opts.support, L=opts.L, quick=opts.quick)
    names = VARIANTS
    runs = [run(spec, n) for _ in range(2) for n in names]
    base = next(r for r in runs if r["variant"] == "as is")
    cpu0 = statistics.median(r["cpu"] for r in runs if r["variant"] == "as is")
    print(f"{spec.support} L = {spec.L:g} ({'quick' if spec.quick else 'full'}): CPU s (median of 2), "
          "ratio to 'as is', points, Newton iterates (all), steps (kept points), d alpha_fe, d alpha_E")
    for n in names:
        rs = [r for r in runs if r["variant"] == n]
        cpu = statistics.median(r["cpu"] for r in rs)
        r = rs[0]
        print(f"  {n:13s} {cpu:7.1f} {cpu / cpu0:6.2f} {r['points']:4d} {r['iterations']:5d} "
              f"{r['branch_iterations']:5d} {r['alpha_fe'] / base['alpha_fe'] - 1:+.1e} "
              f"{r['alpha_fe_energy'] / base['alpha_fe_energy'] - 1:+.1e}")
    if opts.json:
        import datetime
        import subprocess
        import sys

        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        args = [a if "/" not in a else a.rsplit("/", 2)[-2] + "/" + a.rsplit("/", 1)[-1]
                for a in (argv if argv is not None else sys.argv[1:])]
        with open(opts.json, "w") as f:
            json.dump({"spec": {"support": spec.support, "L": spec.L, "quick": spec.quick}, "runs": runs,
                       "provenance": {"command": " ".join(["python benchmarks/branch_choices.py", *args]),
                                      "commit": commit, "date": datetime.date.today().isoformat(),
                                      "machine": "2 cores, otherwise idle"}}, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Seconds per Newton iteration of the project's nonlinear core on the shared anchor problem.

Scaling: shear modulus 1; the reference block ``(0, 1) x (-1, 0)``.

The anchor problem (the same as the DOLFINx and FElupe anchor scripts): plane-strain
incompressible neo-Hookean, mixed u-p on Q2/P1disc, an ``n x n`` structured quad mesh,
``u1 = 0`` on ``X1 = 0``, ``u1 = -eps`` on ``X1 = 1``, ``u2 = 0`` on ``X2 = -1`` (sliding), top
free; ``eps = 0.1, 0.2, 0.3, 0.4``; initial pressure 1 (the stress-free state). Each pass is
the anchors' loop: assemble the tangent and the residual (Dirichlet increments lifted into the
right-hand side), stop when ``|b|_2 < 1e-9``, else factorise and solve (the project's
:class:`LinearSolver`: PARDISO, symmetric indefinite, residual-checked) and update. Seconds per
iteration = wall time of the loop / number of solves, as in the anchors (and the process's
CPU time per iteration, which a loaded machine distorts less). ``n = 33 / 75 / 135``
gives about 1e4 / 5e4 / 2e5 dofs. Expected runtime: ~5 s at n = 33, ~1 min at n = 135.

The core is imported through two names (the Q2/P1disc space and the neo-Hookean model) and
the linear solver, so the script keeps working when the package's modules move.

Usage::

    python benchmarks/newton_iteration.py --n 75 [--json] [--matching]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np
from skfem import MeshQuad

from outer.fe import LinearSolver, MixedSpace

try:
    from inner.core.neohooke import NeoHookeMixed
except ImportError:  # a tree from before the layout issue (one nonlinear core)
    from inner.neohooke import NeoHookeMixed

STEPS = (0.1, 0.2, 0.3, 0.4)
TOL = 1e-9
MAX_ITER = 30


def run(n: int, matching: bool = False) -> dict:
    """Solve the anchor problem on an ``n x n`` mesh; timings and checks as a dict."""
    t0 = time.perf_counter()
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, n + 1), np.linspace(-1.0, 0.0, n + 1))
    space = MixedSpace(mesh)
    model = NeoHookeMixed(space)
    X = space.node_x
    left, right, bottom = (np.flatnonzero(np.isclose(c, v)) for c, v in ((X[0], 0.0), (X[0], 1.0), (X[1], -1.0)))
    fixed = np.concatenate([2 * left, 2 * right, 2 * bottom + 1])
    z = np.zeros(space.n)
    z[space.n_u :: 3] = 1.0  # p = 1: the constant pressure coefficient of each element
    solver = LinearSolver(matching=True) if matching else LinearSolver()  # older trees: no option
    setup = time.perf_counter() - t0

    t_asm = t_fac = t_sol = 0.0
    its, per_step = 0, []
    T, C = time.perf_counter(), time.process_time()
    for eps in STEPS:
        target = np.zeros(fixed.size)
        target[left.size : left.size + right.size] = -eps
        for it in range(MAX_ITER + 1):
            t = time.perf_counter()
            K = model.tangent(z)
            r = model.residual(z)
            dz_fixed = np.zeros(space.n)
            dz_fixed[fixed] = target - z[fixed]
            b = -r - K @ dz_fixed  # lifting of the Dirichlet increment
            b[fixed] = dz_fixed[fixed]
            Kc = model.pattern.constrain(K, fixed)
            t_asm += time.perf_counter() - t
            rn = float(np.linalg.norm(b))
            if rn < TOL:
                break
            if it == MAX_ITER:
                raise RuntimeError(f"anchor Newton did not converge at eps = {eps} (|b| = {rn:.2e})")
            t = time.perf_counter()
            solver.factorize(Kc)
            t_fac += time.perf_counter() - t
            t = time.perf_counter()
            z += solver.solve(b)
            t_sol += time.perf_counter() - t
            its += 1
        per_step.append(it)
    wall, cpu = time.perf_counter() - T, time.process_time() - C
    p = space.pressure(z)
    lam = 1.0 - STEPS[-1]
    asm, fac, sol = t_asm / its, t_fac / its, t_sol / its
    return {
        "tool": "sulcasym",
        "elem": "q2p1disc",
        "n": n,
        "dofs": int(space.n),
        "iterations": its,
        "iterations_per_step": per_step,
        "wall": round(wall, 4),
        "seconds_per_iteration": round(wall / its, 5),
        "cpu_seconds_per_iteration": round(cpu / its, 5),  # less sensitive to a loaded machine
        "split": {
            "assembly": round(asm, 5),
            "factorisation": round(fac, 5),
            "solve": round(sol, 5),
            "other": round(wall / its - asm - fac - sol, 5),
        },
        "pressure_range": [float(p.min()), float(p.max())],
        "pressure_exact": lam**-2,
        "pardiso_analyses": int(solver.n_analyses),
        "matching": matching,
        "fallbacks": int(solver.n_fallbacks),
        "setup": round(setup, 3),
        "loadavg": os.getloadavg()[0],
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=33, help="elements per side (33 / 75 / 135: ~1e4 / 5e4 / 2e5 dofs)")
    ap.add_argument("--json", action="store_true", help="print one JSON line instead of a summary")
    ap.add_argument("--matching", action="store_true",
                    help="PARDISO weighted matching, as the slab and sulcus solvers use (slower on this block)")
    a = ap.parse_args(argv)
    if a.n < 2:
        print("--n must be an integer >= 2", file=sys.stderr)
        return 2
    res = run(a.n, a.matching)
    if a.json:
        print(json.dumps(res))
    else:
        s = res["split"]
        print(f"sulcasym Q2/P1disc n={a.n} dofs={res['dofs']}: {res['iterations']} iterations "
              f"{res['iterations_per_step']}, {res['seconds_per_iteration']:.4f} s/iteration "
              f"(assembly {s['assembly']:.4f}, factorisation {s['factorisation']:.4f}, solve {s['solve']:.4f}, "
              f"other {s['other']:.4f}); p in [{res['pressure_range'][0]:.6f}, {res['pressure_range'][1]:.6f}] "
              f"vs {res['pressure_exact']:.6f}; load {res['loadavg']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

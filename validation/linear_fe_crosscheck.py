"""Spectral vs finite-element regular surface strain at a unit surface dipole: errors, rates, time.

Scaling: lengths by the slab thickness, stresses by the shear modulus, reference coordinates;
``L`` is the reference period. For each case (support, strain, period) the Q2/P1disc solver of
:mod:`outer.linear_fe` runs on a sequence of cell meshes (``n`` elements across the thickness,
elements 4 times wider than tall); the script prints the extracted and the raw point value, their
relative errors against :func:`outer.layer.regular_surface_strain`, the observed rates (slope
of log error vs log h) and the wall time. It then prints the unstable-mode counts of the
discrete tangent of the flat state (Q2/P1disc on the cell mesh; square elements and Taylor-Hood
P2/P1 for contrast).

Expected runtime: about 20 s on one core. Run: ``python validation/linear_fe_crosscheck.py
[--json docs/data/linear_fe_crosscheck.json]`` (the JSON: each case's meshes, errors and rates,
with provenance; docs/validation.md's table is built from it).
"""

from __future__ import annotations

import time

import numpy as np

from outer.cell_mesh import CellSpec
from outer.cell_stability import q2p1disc_unstable_modes, taylor_hood_unstable_modes
from outer.layer import regular_surface_strain
from outer.linear_fe import solve_regular
from outer.modes import Slab

CASES = (("sliding", 0.354, 2.0), ("bonded", 0.354, 2.0), ("free", 0.354, 2.4),
         ("sliding", 0.2, 4.0))
LEVELS = (24, 32, 48, 64, 96)
PATH = (0.1, 0.2, 0.25, 0.3, 0.36, 0.40)


def _rate(h, e) -> float:
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


def main(argv=None) -> int:
    import argparse
    import json

    from provenance import command, repo_path

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=None, metavar="FILE", help="also write the cases as JSON")
    opts = ap.parse_args(argv)
    record = []
    for bottom, eps, L in CASES:
        ref = regular_surface_strain(Slab(bottom=bottom), eps, L)
        print(f"\n{bottom} bottom, eps = {eps}, L = {L}: spectral u11_reg = {ref:+.12f}")
        print("    n    dofs      h      FE (extracted)   rel.err    point value   rel.err    time")
        h, e, ep = [], [], []
        for n in LEVELS:
            t0 = time.perf_counter()
            r = solve_regular(CellSpec(L, bottom, n), eps)
            dt = time.perf_counter() - t0
            h.append(r.h)
            e.append(abs(r.u11 - ref) / abs(ref))
            ep.append(abs(r.u11_point - ref) / abs(ref))
            print(f"  {n:3d} {r.n_dofs:7d} {r.h:7.4f}  {r.u11:+.12f}  {e[-1]:.2e}  "
                  f"{r.u11_point:+.8f}  {ep[-1]:.2e}  {dt:5.2f} s")
        print(f"  observed rates: extracted {_rate(h, e):.2f}, point value {_rate(h, ep):.2f}")
        record.append({"support": bottom, "eps": eps, "L": L, "spectral": ref, "levels": list(LEVELS),
                       "h": h, "rel_error": e, "rel_error_point": ep,
                       "rate": _rate(h, e), "rate_point": _rate(h, ep)})
    if opts.json:
        import datetime as dt

        import sulcasym

        with open(opts.json, "w") as f:
            json.dump({"cases": record, "provenance": {
                "command": command(__file__, ["--json", repo_path(opts.json)]),
                "version": sulcasym.__version__,
                "date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")}}, f, indent=1)
    print("\nunstable modes of the flat-state tangent, eps =", PATH)
    for label, spec in (("Q2/P1disc aspect 4, n = 48", CellSpec(2.0, "sliding", 48)),
                        ("Q2/P1disc aspect 4, n = 96", CellSpec(2.0, "sliding", 96)),
                        ("Q2/P1disc aspect 1, n = 16", CellSpec(2.0, "sliding", 16, 1.0)),
                        ("Q2/P1disc aspect 1, n = 32", CellSpec(2.0, "sliding", 32, 1.0))):
        t0 = time.perf_counter()
        print(f"  {label}: {q2p1disc_unstable_modes(spec, PATH)} "
              f"({time.perf_counter() - t0:.1f} s)")
    for n in (8, 16):
        t0 = time.perf_counter()
        print(f"  Taylor-Hood P2/P1, n = {n}: {taylor_hood_unstable_modes(2.0, n, PATH)} "
              f"({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

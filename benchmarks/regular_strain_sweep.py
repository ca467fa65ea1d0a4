"""Regular surface strain of a periodic row of surface dipoles on a sliding slab, 200 periods.

Scaling: lengths by the slab thickness, stresses by the shear modulus, reference coordinates;
``L`` is the reference period. The strain ``EPS = 0.354`` is a test value (the literature's
``eps_c``); the computed ``eps_c`` of the inner solver will replace it.

Prints the wall time of the sweep (expected: well under a second on one core) and, when the
finite-element cross-check of the linear problem is available (``outer.fe``, a function
``regular_surface_strain``), the spectral-vs-FE relative error at a few periods; otherwise says
that it is not available yet.

Run: ``python benchmarks/regular_strain_sweep.py``.
"""

from __future__ import annotations

import importlib
import time

import numpy as np

from outer.layer import regular_surface_strain
from outer.modes import Slab

EPS = 0.354  # test value; replace by the computed eps_c
L_VALUES = np.linspace(0.5, 10.0, 200)
FE_CANDIDATES = ("outer.linear_fe", "outer.fe.linear", "outer.fe.layer", "outer.fe.dipole", "outer.fe.regular")


def sweep(slab: Slab, eps: float, L_values: np.ndarray) -> np.ndarray:
    """Regular surface strain ``u1,1`` at a unit-amplitude dipole for each period."""
    return np.array([regular_surface_strain(slab, eps, L) for L in L_values])


def _fe_function():
    """The FE counterpart of :func:`outer.layer.regular_surface_strain`, if one exists."""
    for name in FE_CANDIDATES:
        try:
            mod = importlib.import_module(name)
        except ImportError:
            continue
        fun = getattr(mod, "regular_surface_strain", None)
        if callable(fun):
            return name, fun
    return None, None


def main() -> int:
    slab = Slab("sliding")
    sweep(slab, EPS, L_VALUES[:2])  # warm-up (imports, per-strain caches)
    t0 = time.perf_counter()
    values = sweep(slab, EPS, L_VALUES)
    elapsed = time.perf_counter() - t0
    print(f"sliding slab, eps = {EPS} (test value), {len(L_VALUES)} periods L in "
          f"[{L_VALUES[0]}, {L_VALUES[-1]}]: {elapsed * 1e3:.1f} ms "
          f"({elapsed / len(L_VALUES) * 1e6:.0f} us per period)")
    i_max = int(np.argmax(values))
    print(f"u11_reg: L = 0.5 -> {values[0]:+.10f}, L = 10 -> {values[-1]:+.10f}, "
          f"max {values[i_max]:+.10f} at L = {L_VALUES[i_max]:.3f}")
    print(f"isolated limit: {regular_surface_strain(slab, EPS, None):+.10f}")
    name, fe = _fe_function()
    if fe is None:
        print("spectral-vs-FE error: not available yet (no FE regular_surface_strain in "
              f"{', '.join(FE_CANDIDATES)})")
        return 0
    for L in (1.0, 2.0, 4.0):
        spec = regular_surface_strain(slab, EPS, L)
        t0 = time.perf_counter()
        ref = float(fe(slab, EPS, L))
        print(f"L = {L}: spectral {spec:+.10f}, FE ({name}) {ref:+.10f}, relative error "
              f"{abs(spec - ref) / abs(spec):.2e} ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

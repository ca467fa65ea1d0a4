"""Film on a substrate: FE flip strain of the flat bilayer's unstable-mode count against the
spectral wrinkling strain, and the FE regular surface strain against the spectral one.

Scaling: film thickness 1 and modulus 1; substrate of depth D = 3 on a rigid base.
Run: ``python validation/substrate_fe.py`` (about a minute on an idle core).
"""

import time

from outer.layer import regular_surface_strain
from outer.substrate import Substrate, wrinkling_strain
from outer.substrate_fe import regular_surface_strain_fe, unstable_mode_counts

EPS_C = 0.3525


def flip_strain(s, L, n, lo, hi, tol=1e-6):
    """Bisection on the unstable-mode count (0 at lo, >= 1 at hi)."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if unstable_mode_counts(s, L, [mid], n=n)[0] == 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


if __name__ == "__main__":
    s, L = Substrate(0.5, 3.0), 8.0
    ew = wrinkling_strain(s, L)
    print(f"R = 0.5, D = 3, L = {L}: spectral wrinkling strain {ew:.8f}")
    for n in (4, 8, 16):
        t = time.perf_counter()
        f = flip_strain(s, L, n, ew - 0.01, ew + 0.01)
        print(f"  n = {n:3d}: FE flip strain {f:.8f}, difference {f - ew:+.2e}"
              f" ({time.perf_counter() - t:.1f} s)")
    for R in (0.5, 5.0):
        s = Substrate(R, 3.0)
        ref = regular_surface_strain(s.slab, EPS_C, 2.0)
        for n in (16, 32, 64):
            t = time.perf_counter()
            v = regular_surface_strain_fe(s, EPS_C, 2.0, n=n)
            print(f"R = {R}, L = 2, n = {n:3d}: FE M = {v:.10f}, spectral {ref:.10f}, "
                  f"relative difference {v / ref - 1:+.2e} ({time.perf_counter() - t:.1f} s)")

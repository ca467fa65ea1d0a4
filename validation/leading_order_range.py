"""Where the leading-order law holds on the FE branches: the README's depth-range table.

For every stored full ``simulate`` record (a sweep store's ``*.json``), the energy-route
residual ``(eps_0 - eps_c - h**2/(2 alpha)) / (h**2/|alpha|)`` with the theory's ``alpha`` and
the inner ``eps_c`` (no fitted parameter), and the largest depth up to which it stays within
5% from ``H_LO`` on (below about 0.01 the mesh's own ``eps_c`` error, ~1e-6, dominates the
measure). Seconds.

    python validation/leading_order_range.py runs/sweep-fig1c/results 0.01
"""

import sys

import numpy as np

from fe_branches import arrays, load_runs
from sulcasym.constants import load_cached_constants
from sulcasym.fe.fits import relative_residuals


def main(store: str, h_lo: float) -> int:
    c = load_cached_constants()
    runs = load_runs([store])
    for key in sorted(runs):
        r = runs[key]
        h, _, e0, _ = arrays(r)
        o = np.argsort(h)
        h, e0 = h[o], e0[o]
        res = relative_residuals(h, e0, c.eps_c, r["alpha_theory"], 0.0, "energy")
        ok = h >= h_lo
        hh, rr = h[ok], res[ok]
        bad = np.flatnonzero(np.abs(rr) > 0.05)
        hmax = hh[-1] if not bad.size else (hh[bad[0] - 1] if bad[0] > 0 else float("nan"))
        print(f"{key[0]:8s} {key[1]:5} {'quick' if key[3] else 'full'}: |res| <= 5% for {h_lo:g} <= h <= "
              f"{hmax:.3f} (branch to {h.max():.3f}); worst h<=0.05: {np.abs(rr[hh <= 0.05]).max():.3f}; "
              f"at h_max {rr[-1]:+.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], float(sys.argv[2])))

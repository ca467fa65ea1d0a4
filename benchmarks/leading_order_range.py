"""Where the leading-order law holds on the FE branches: the README's depth-range table (issue 11).

For every stored full ``simulate`` record (a sweep store's ``*.json``), the energy-route
residual ``(eps_0 - eps_c - h**2/(2 alpha)) / (h**2/|alpha|)`` with the theory's ``alpha`` and
the inner ``eps_c`` (no fitted parameter), and the largest depth up to which it stays within
5% from ``H_LO`` on (below about 0.01 the mesh's own ``eps_c`` error, ~1e-6, dominates the
measure). Seconds.

    python benchmarks/leading_order_range.py runs/sweep-fig1c/results 0.01
"""
import json, glob, numpy as np, sys
from sulcasym.theory import alpha as alpha_of
from sulcasym.constants import load_cached_constants
c = load_cached_constants()
recs = {}
for f in glob.glob(sys.argv[1] + '/*.json'):
    d = json.load(open(f)); r = d.get('record')
    if r and r.get('branch'): recs[(r['support'], r['L'], r['faces'], r['quick'])] = r
for key in sorted(recs):
    r = recs[key]; b = r['branch']
    h = np.array([p['h'] for p in b]); e0 = np.array([p['eps_energy_zero'] for p in b])
    o = np.argsort(h); h, e0 = h[o], e0[o]
    al = r['alpha_theory']
    res = (e0 - c.eps_c - h**2 / (2 * al)) / (h**2 / abs(al))
    ok = h >= float(sys.argv[2])
    hh, rr = h[ok], res[ok]
    bad = np.flatnonzero(np.abs(rr) > 0.05)
    hmax = hh[-1] if not bad.size else (hh[bad[0] - 1] if bad[0] > 0 else float('nan'))
    print(f"{key[0]:8s} {key[1]:5} {'quick' if key[3] else 'full'}: |res| <= 5% for {sys.argv[2]} <= h <= {hmax:.3f} (branch to {h.max():.3f}); worst h<=0.05: {np.abs(rr[hh<=0.05]).max():.3f}; at h_max {rr[-1]:+.3f}")

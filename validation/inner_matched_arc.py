"""Finite-domain experiment: the standard Dirichlet arc ``x = A X`` against a *matched* arc
``x = A X + a* h^2 F_-1(X)`` (the dipole's own far field imposed, so its image, including the
degree-0 translation, is removed up to ``(a - a*) h^2``).

Usage: ``python validation/inner_matched_arc.py [a_star=-1.059] [n_theta=4]`` (about a minute on
the coarse mesh); prints one JSON row per (boundary condition, depth) and writes
``matched_<n_theta>.json`` in the current directory. See ``docs/inner_method.md`` (finite-domain
correction of the dipole).
"""
import dataclasses, json, logging, sys, time
import numpy as np
from inner.sulcus.branch import nucleate, relax, transfer, surface_penetration
from inner.sulcus.multipole import reciprocity_coefficients, fit_multipoles, dipole_from_energy_slope
from inner.sulcus.branch import energy_strain_derivative
from inner.sulcus.domain import SulcusDomain
from inner.sulcus.domain_correction import dirichlet_image_coefficients, corrected_dipole
from outer.fe.mesh import QuarterDiscSpec
from outer.halfspace import homogeneous_solution

EREF = 0.3535

class Matched(SulcusDomain):
    amp = 0.0
    def _extra(self):
        s = self.space
        far = self.far_nodes
        F = homogeneous_solution(-1, s.node_x[:, far], EREF).u
        e = np.zeros(s.n)
        e[2 * far], e[2 * far + 1] = F[0], F[1]
        return e[self.dirichlet]
    def constraints(self, load=None):
        c = super().constraints(load)
        ex = self.amp * self._extra_cached
        base = c.values
        return dataclasses.replace(c, values=lambda e: base(e) + ex)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    a_star = float(argv[0]) if len(argv) > 0 else -1.059
    n_theta = int(argv[1]) if len(argv) > 1 else 4
    logging.basicConfig(level=logging.WARNING)
    t0 = time.time()
    seed = SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5))
    st0 = relax(seed, nucleate(seed, 0.36, n_push=15, n_hold=3, n_release=8, n_relax=5))
    print("nucleated", time.time() - t0, flush=True)
    spec = QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=n_theta, aspect=1.5)
    std = SulcusDomain(spec)
    mat = Matched(spec); mat._extra_cached = mat._extra()
    img = dirichlet_image_coefficients(std, EREF)
    depths = [0.04, 0.03, 0.02, 0.01, 0.005]
    out = {"a_star": a_star, "n_theta": n_theta, "d0": img.d0, "rows": []}
    for name, dom in (("dirichlet", std), ("matched", mat)):
        st = relax(dom, transfer(st0, seed, dom))
        for h in depths:
            dom.amp = a_star * h**2 if name == "matched" else 0.0
            st = dom.solve(st, depth=h)
            rc = {ann: reciprocity_coefficients(dom, st, *ann)["a"] for ann in ((4.0, 16.0), (8.0, 32.0), (12.0, 48.0))}
            row = {"bc": name, "h": h, "eps": st.eps, **{f"a_{int(k[0])}-{int(k[1])}": v for k, v in rc.items()}}
            if name == "dirichlet":
                k = -energy_strain_derivative(dom, st) / h**2
                row["a_energy"] = dipole_from_energy_slope(k, st.eps)
                row["a_energy_corr"] = float(corrected_dipole(row["a_energy"], h, img.d0))
                row["a_8-32_corr"] = float(corrected_dipole(row["a_8-32"], h, img.d0))
            f = fit_multipoles(dom, st, r_in=6.0)
            row["lsq_d0"] = f.coefficients[0]
            print(json.dumps(row), round(time.time() - t0), flush=True)
            out["rows"].append(row)
    json.dump(out, open(f"matched_{n_theta}.json", "w"), indent=1)


if __name__ == "__main__":
    main()

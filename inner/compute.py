"""Compute the inner constants ``eps_c``, ``a``, ``b`` and the tip-pressure coefficient ``c``
with error estimates from a sequence of meshes.

Scaling: computational unit = domain radius (``R = 1``); tip depths ``h`` are fractions of it,
so ``R/h`` is the domain size in inner units; multipoles and ``c`` are in inner units.

Procedure (all bounded, all logged):

1. nucleate a crease once on a mildly graded mesh (:func:`inner.isolated.nucleate`);
2. for each mesh: transfer, relax, follow the branch ``eps(h)`` down the list of depths;
3. ``eps_c`` (branch): least-squares ``eps = eps_c + k h^2`` over the depths ``<= h_fit``;
4. ``eps_c`` (energy): zero of the excess energy at fixed ``h`` (tip held), extrapolated
   linearly in ``h^2`` (paper Eq. inner_energy);
5. ``a``, ``b``: reciprocity integrals on several annuli and depths, least-squares fit as a
   cross-check; ``c``: fit of the element pressures against ``ln |Y|`` near the tip.

Error estimates: the finest mesh gives the value; its uncertainty is the largest of (i) the
change from the next-coarser mesh, (ii) the spread over annuli and depths (``a``, ``b``),
(iii) the fit's standard error and the branch-vs-energy difference (``eps_c``).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np

from outer.fe.mesh import QuarterDiscSpec

from .isolated import energy_zero_strain, fit_eps_c, follow_branch, nucleate, relax, transfer
from .multipole import fit_multipoles, reciprocity_coefficients, tip_pressure_log_coefficient
from .sulcus import SulcusDomain

__all__ = ["ComputeSettings", "QUICK", "FULL", "compute_inner_constants"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ComputeSettings:
    """What :func:`compute_inner_constants` runs (meshes from coarse to fine)."""

    meshes: tuple = ((6, 1.5, 1e-5), (8, 1.5, 1e-5), (12, 1.5, 1e-5))  # (n_theta, aspect, r_min)
    depths: tuple = (0.04, 0.03, 0.02, 0.015, 0.01, 0.007, 0.005)
    h_fit: float = 0.02
    energy_depths: tuple = (0.02, 0.01, 0.005)
    multipole_depths: tuple = (0.02, 0.01, 0.005)
    multipole_reference_depth: float = 0.01
    annuli: tuple = ((3.0, 12.0), (4.0, 16.0), (6.0, 24.0), (8.0, 32.0), (12.0, 48.0))
    lsq_inner_radii: tuple = (4.0, 6.0, 10.0)
    tip_range: tuple = (1e-3, 1e-1)
    eps_nucleation: float = 0.36
    nucleation_mesh: tuple = (4, 1.5, 1e-3)


FULL = ComputeSettings()
QUICK = ComputeSettings(
    meshes=((4, 1.5, 1e-4), (6, 1.5, 1e-4)),
    depths=(0.04, 0.03, 0.02, 0.015, 0.01),
    energy_depths=(0.02, 0.01),
    multipole_depths=(0.02, 0.01),
)


def _mesh(m) -> QuarterDiscSpec:
    nt, aspect, r_min = m
    return QuarterDiscSpec(R=1.0, r_min=r_min, n_theta=nt, aspect=aspect)


def _per_mesh(dom: SulcusDomain, seed_state, seed_dom, s: ComputeSettings) -> dict:
    t0 = time.time()
    st = relax(dom, transfer(seed_state, seed_dom, dom))
    pts, states = follow_branch(dom, st, s.depths)
    by_h = dict(zip([p.h for p in pts], states))
    h = np.array([p.h for p in pts])
    eps = np.array([p.eps for p in pts])
    sel = h <= s.h_fit + 1e-12
    ec_b, se_b, coef_b = fit_eps_c(h[sel], eps[sel])
    e_E = []
    for hh in s.energy_depths:
        e_E.append(energy_zero_strain(dom, by_h[hh], hh))
        log.info("energy-zero strain at h=%.3g: %.6f", hh, e_E[-1])
    ec_e, se_e, coef_e = fit_eps_c(np.array(s.energy_depths), np.array(e_E))
    mult = []
    for hh in s.multipole_depths:
        stt = by_h[hh]
        for r1, r2 in s.annuli:
            rc = reciprocity_coefficients(dom, stt, r1, r2)
            mult.append({"h": hh, "R_over_h": 1.0 / hh, "annulus": [r1, r2], "a": rc["a"], "b": rc["b"]})
    lsq = fit_multipoles(dom, by_h[s.multipole_reference_depth])
    lsq_all = []
    for hh in s.multipole_depths:
        for r_in in s.lsq_inner_radii:
            f = fit_multipoles(dom, by_h[hh], r_in=r_in)
            lsq_all.append({"h": hh, "annulus": list(f.annulus), "a": f.a, "b": f.b, "rel_residual": f.rel_residual})
    c, gmax = tip_pressure_log_coefficient(dom, by_h[s.multipole_reference_depth], s.tip_range)
    ref = [m for m in mult if m["h"] == s.multipole_reference_depth]
    out = {
        "mesh": {"n_theta": dom.spec.n_theta, "aspect": dom.spec.aspect, "r_min": dom.spec.r_min,
                 "ratio": dom.spec.ratio, "n_rings": dom.spec.n_rings, "n_dofs": int(dom.space.n),
                 "n_elements": int(dom.mesh.t.shape[1]),
                 "min_element_size": float(dom.space.elem_h.min())},
        "branch": [asdict(p) for p in pts],
        "eps_c_branch": ec_b, "eps_c_branch_stderr": se_b, "h2_slope": float(1.0 / coef_b[1]),
        "energy_depths": list(s.energy_depths), "eps_energy_zero": [float(x) for x in e_E],
        "eps_c_energy": ec_e, "eps_c_energy_stderr": se_e,
        "multipoles": mult,
        "a": float(np.median([m["a"] for m in ref])), "b": float(np.median([m["b"] for m in ref])),
        "a_spread": float(np.ptp([m["a"] for m in mult])), "b_spread": float(np.ptp([m["b"] for m in mult])),
        "lsq_fit": {"a": lsq.a, "b": lsq.b, "annulus": list(lsq.annulus), "rel_residual": lsq.rel_residual},
        "lsq_fits": lsq_all,
        "tip_pressure_log_coefficient": c, "tip_max_grad_u": gmax,
        "max_penetration_over_h": float(max(p.max_penetration / p.h for p in pts)),
        "seconds": time.time() - t0,
    }
    log.info("mesh %s: eps_c %.5f (branch) %.5f (energy), a %.4f, b %.4f, c %.4f, %.0f s",
             out["mesh"]["n_theta"], ec_b, ec_e, out["a"], out["b"], c, out["seconds"])
    return out


def compute_inner_constants(settings: ComputeSettings = FULL) -> dict:
    """Run the whole computation; returns the values, uncertainties and the per-mesh table."""
    t0 = time.time()
    seed_dom = SulcusDomain(_mesh(settings.nucleation_mesh))
    log.info("nucleating on %s", seed_dom.spec)
    seed = relax(seed_dom, nucleate(seed_dom, settings.eps_nucleation, n_push=15, n_hold=3, n_release=8, n_relax=5))
    log.info("nucleated: h = %.4g at eps = %.5f (%.0f s)", seed.h, seed.eps, time.time() - t0)
    rows = []
    for m in settings.meshes:
        dom = SulcusDomain(_mesh(m))
        log.info("mesh %s: %d dofs", m, dom.space.n)
        rows.append(_per_mesh(dom, seed, seed_dom, settings))
    fine = rows[-1]
    prev = rows[-2] if len(rows) > 1 else fine
    unc = {
        "eps_c": float(max(abs(fine["eps_c_branch"] - prev["eps_c_branch"]), fine["eps_c_branch_stderr"],
                           abs(fine["eps_c_branch"] - fine["eps_c_energy"]))),
        "eps_c_energy": float(max(abs(fine["eps_c_energy"] - prev["eps_c_energy"]), fine["eps_c_energy_stderr"])),
        "a": float(max(abs(fine["a"] - prev["a"]), fine["a_spread"])),
        "b": float(max(abs(fine["b"] - prev["b"]), fine["b_spread"])),
        "tip_pressure_log_coefficient": float(abs(fine["tip_pressure_log_coefficient"]
                                                  - prev["tip_pressure_log_coefficient"])),
    }
    return {
        "eps_c": fine["eps_c_branch"],
        "eps_c_energy": fine["eps_c_energy"],
        "a": fine["a"],
        "b": fine["b"],
        "tip_pressure_log_coefficient": fine["tip_pressure_log_coefficient"],
        "uncertainty": unc,
        "convergence": rows,
        "settings": asdict(settings),
        "seconds": time.time() - t0,
    }

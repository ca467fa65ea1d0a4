"""Compute the inner constants ``eps_c``, ``a``, ``b``, the tip-pressure coefficient ``c`` and
the constants of the ``h**4``, ``h**5`` terms, ``kappa_3`` and ``lambda4``, with error estimates
from a sequence of meshes.

Scaling: computational unit = domain radius (``R = 1``); tip depths ``h`` are fractions of it,
so ``R/h`` is the domain size in inner units; multipoles and ``c`` are in inner units.

Procedure (all bounded, all logged):

1. nucleate a crease once on a mildly graded mesh (:func:`inner.sulcus.branch.nucleate`);
2. for each mesh: transfer, relax, follow the branch ``eps(h)`` down the list of depths;
3. ``eps_c`` (branch): least-squares ``eps = eps_c + k h^2`` over the depths ``<= h_fit``;
4. ``eps_c`` (energy): the strain ``eps_E(h)`` at which a crease of depth ``h`` has zero
   excess energy over the flat state (paper Eq. inner_energy), from the branch point by one
   Newton step in ``eps`` with the exact envelope derivative
   (:func:`inner.sulcus.branch.energy_zero_estimate`), extrapolated linearly in ``h^2``;
5. ``a``: the dipole from the energy slope (reciprocity flux through the outer boundary,
   :func:`inner.sulcus.multipole.dipole_from_energy_slope`) at every depth, corrected for the
   image translation of the finite domain (:mod:`inner.sulcus.domain_correction`: normalised by the
   effective depth ``h_eff = h (1 + a d_0 h/R)`` instead of ``h``), which removes its ``O(h/R)``
   drift; the value is the ``h -> 0`` intercept of a linear fit over the depths ``<= h_fit``.
   Reciprocity integrals on several annuli and depths, raw, corrected and (as before)
   extrapolated to ``R/h -> inf`` (:func:`_extrapolate_domain`, key
   ``a_reciprocity_extrapolated``), and least-squares fits are cross-checks;
   ``b``: reciprocity on annuli ``[rho, 4 rho]`` in the domains ``R/h >= 500``, corrected
   for the post-processing leak of the dipole and extrapolated in ``rho``
   (:mod:`inner.sulcus.quadrupole`; the fixed-annulus values are kept as ``b_fixed_annuli``);
   ``c``: fit of the element pressures against ``ln |Y|`` near the tip;
6. ``kappa_3``, ``lambda4``: the crease in a degree-3 and a degree-4 far field, with the values
   of steps 3 and 5 (:mod:`inner.sulcus.higher_order_constants`, its own error estimate).

Error estimates: the finest mesh gives the value; its uncertainty is the largest of (i) the
change from the next-coarser mesh, (ii) the spread over fit choices and the change from the
next-smaller domain (``b``; for ``a``: the spread of the corrected values
over the depths ``<= h_fit``, the extrapolation step to ``h -> 0`` and the difference from the
corrected reciprocity value of the largest annulus in the largest domain),
(iii) the fit's standard error and the branch-vs-energy difference (``eps_c``).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np

from outer.fe.mesh import QuarterDiscSpec

from .branch import energy_strain_derivative, energy_zero_estimate, fit_eps_c, follow_branch, nucleate, relax, transfer
from .domain_correction import corrected_dipole, dirichlet_image_coefficients, effective_depth_ratio, local_strain
from .multipole import dipole_from_energy_slope, fit_multipoles, reciprocity_coefficients, tip_pressure_log_coefficient
from .quadrupole import extrapolate_quadrupole, quadrupole_by_annulus
from .domain import SulcusDomain
from .higher_order_constants import FULL_HIGHER, QUICK_HIGHER, HigherOrderSettings, compute_higher_order_constants

__all__ = ["ComputeSettings", "QUICK", "FULL", "compute_inner_constants"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ComputeSettings:
    """What :func:`compute_inner_constants` runs (meshes from coarse to fine)."""

    meshes: tuple = ((6, 1.5, 1e-5), (8, 1.5, 1e-5), (12, 1.5, 1e-5))  # (n_theta, aspect, r_min)
    depths: tuple = (0.04, 0.03, 0.02, 0.015, 0.01, 0.007, 0.005, 0.0035, 0.0025, 0.002, 0.0014, 0.001)
    h_fit: float = 0.02
    h_min_fit: float = 0.005
    quadrupole_depths: tuple = (0.002, 0.001)
    multipole_depths: tuple = (0.02, 0.01, 0.005)
    multipole_reference_depth: float = 0.01
    annuli: tuple = ((3.0, 12.0), (4.0, 16.0), (6.0, 24.0), (8.0, 32.0), (12.0, 48.0))
    lsq_inner_radii: tuple = (4.0, 6.0, 10.0)
    tip_range: tuple = (1e-3, 1e-1)
    eps_nucleation: float = 0.36
    nucleation_mesh: tuple = (4, 1.5, 1e-3)
    higher_order: HigherOrderSettings = FULL_HIGHER  # kappa_3, lambda4 (inner.sulcus.higher_order_constants)


FULL = ComputeSettings()
QUICK = ComputeSettings(
    meshes=((4, 1.5, 1e-5), (6, 1.5, 1e-5)),
    depths=(0.04, 0.03, 0.02, 0.015, 0.01, 0.007, 0.005, 0.0035, 0.002),
    h_min_fit=0.01,
    multipole_depths=(0.02, 0.01),
    quadrupole_depths=(0.002,),
    higher_order=QUICK_HIGHER,
)


def _mesh(m) -> QuarterDiscSpec:
    nt, aspect, r_min = m
    return QuarterDiscSpec(R=1.0, r_min=r_min, n_theta=nt, aspect=aspect)


def _extrapolate_domain(mult: list, s: ComputeSettings) -> dict:
    """``a``, ``b`` extrapolated to an infinite domain.

    The reciprocity values drift with the domain size roughly linearly in ``h/R`` (measured:
    halving ``h/R`` halves the change), so for each annulus the two largest domains are
    combined as ``x_inf = 2 x(h_min) - x(2 h_min)`` (needs depths ``h_min`` and ``2 h_min``);
    the value is the median over annuli, the spread over annuli and the size of the
    extrapolation step enter the uncertainty.
    """
    hs = sorted({m["h"] for m in mult})
    h1 = hs[0]
    h2 = min(hs[1:], key=lambda x: abs(x - 2 * h1))
    out = {}
    for key in ("a", "b"):
        x1 = {tuple(m["annulus"]): m[key] for m in mult if m["h"] == h1}
        x2 = {tuple(m["annulus"]): m[key] for m in mult if m["h"] == h2}
        r = (h2 / h1 - 1.0)
        xinf = [x1[k] + (x1[k] - x2[k]) / r for k in x1]
        val = float(np.median(xinf))
        out[key] = val
        out[f"{key}_largest_domain"] = float(np.median(list(x1.values())))
        out[f"{key}_spread_annuli"] = float(np.ptp(xinf))
        out[f"{key}_extrapolation_step"] = abs(val - out[f"{key}_largest_domain"])
        out[f"{key}_by_annulus_inf"] = [float(x) for x in xinf]
    return out


def _image_interpolant(dom: SulcusDomain, eps_values):
    """``(d0, d1)`` of the image of ``F_-1`` as functions of ``eps`` (linear between the branch's
    extreme strains; two linear solves on the mesh of the computation)."""
    e_lo, e_hi = float(min(eps_values)), float(max(eps_values))
    if e_hi - e_lo < 1e-6:
        e_hi = e_lo + 1e-3
    c_lo, c_hi = dirichlet_image_coefficients(dom, e_lo), dirichlet_image_coefficients(dom, e_hi)

    def coef(e):
        t = (e - e_lo) / (e_hi - e_lo)
        return c_lo.d0 + t * (c_hi.d0 - c_lo.d0), c_lo.d1 + t * (c_hi.d1 - c_lo.d1)

    return coef, [{"eps": c.eps, "d0": c.d0, "d1": c.d1} for c in (c_lo, c_hi)]


def _corrected_dipole_summary(h, a_cor, mult, s: ComputeSettings) -> dict:
    """Value and error terms of the image-corrected dipole (energy-slope route)."""
    sel = h <= s.h_fit + 1e-12
    slope, a0 = np.polyfit(h[sel], a_cor[sel], 1)
    i_min = int(np.argmin(h))
    h1 = min(m["h"] for m in mult)
    r_big = max(m["annulus"][0] for m in mult)
    a_rec = [m["a_corrected"] for m in mult if m["h"] == h1 and m["annulus"][0] == r_big][0]
    return {
        "a": float(a0),
        "a_corrected_residual_slope": float(slope),
        "a_corrected_spread_depths": float(np.ptp(a_cor[sel])),
        "a_corrected_extrapolation_step": float(abs(a0 - a_cor[i_min])),
        "a_corrected_reciprocity_largest": float(a_rec),
        "a_corrected_annulus_difference": float(abs(a0 - a_rec)),
    }


def _quadrupole_summary(dom: SulcusDomain, by_h: dict, a_energy: dict, image, s: ComputeSettings) -> dict:
    """``b`` extrapolated in the annulus radius (:mod:`inner.sulcus.quadrupole`) in the largest
    domain, with the fit range and the change from the next-smaller domain."""
    R = dom.spec.R
    per = []
    for hh in sorted(s.quadrupole_depths):
        st = by_h[hh]
        ratio = float(effective_depth_ratio(a_energy[hh], hh / R, image(st.eps)[0]))
        rows = quadrupole_by_annulus(dom, st, ratio)
        per.append({"h": hh, "R_over_h": R / hh, "annuli": rows, **extrapolate_quadrupole(rows)})
    big = per[0]
    step = abs(big["b"] - per[1]["b"]) if len(per) > 1 else 0.0
    return {"b": big["b"], "b_fit_range": big["b_fit_range"], "b_domain_step": float(step),
            "quadrupole_extrapolation": per}


def _per_mesh(dom: SulcusDomain, seed_state, seed_dom, s: ComputeSettings) -> dict:
    t0 = time.time()
    st = relax(dom, transfer(seed_state, seed_dom, dom))
    pts, states = follow_branch(dom, st, s.depths)
    by_h = dict(zip([p.h for p in pts], states))
    h = np.array([p.h for p in pts])
    eps = np.array([p.eps for p in pts])
    sel = (h <= s.h_fit + 1e-12) & (h >= s.h_min_fit - 1e-12)
    ec_b, se_b, coef_b = fit_eps_c(h[sel], eps[sel])
    sel2 = (h <= s.h_fit / 1.5 + 1e-12) & (h >= s.h_min_fit - 1e-12)
    ec_b2 = fit_eps_c(h[sel2], eps[sel2])[0] if sel2.sum() >= 3 else ec_b
    e_E = [energy_zero_estimate(dom, stt) for stt in states]
    k_E = [-energy_strain_derivative(dom, stt) / p.h**2 for p, stt in zip(pts, states)]
    ec_e, se_e, coef_e = fit_eps_c(h[sel], np.array(e_E)[sel])
    ec_e2 = fit_eps_c(h[sel2], np.array(e_E)[sel2])[0] if sel2.sum() >= 3 else ec_e
    image, image_table = _image_interpolant(dom, eps)
    R = dom.spec.R
    d0 = np.array([image(e)[0] for e in eps])
    d1 = np.array([image(e)[1] for e in eps])
    a_E = np.array([dipole_from_energy_slope(k, e) for k, e in zip(k_E, eps)])
    a_E_cor = corrected_dipole(a_E, h / R, d0)
    eps_loc = local_strain(eps, a_E, h / R, d1)
    mult = []
    for hh in s.multipole_depths:
        stt = by_h[hh]
        for r1, r2 in s.annuli:
            rc = reciprocity_coefficients(dom, stt, r1, r2)
            a_cor = float(corrected_dipole(rc["a"], hh / R, image(stt.eps)[0]))
            mult.append({"h": hh, "R_over_h": R / hh, "annulus": [r1, r2], "a": rc["a"], "b": rc["b"],
                         "a_corrected": a_cor})
    lsq = fit_multipoles(dom, by_h[s.multipole_reference_depth])
    lsq_all = []
    for hh in s.multipole_depths:
        for r_in in s.lsq_inner_radii:
            f = fit_multipoles(dom, by_h[hh], r_in=r_in)
            lsq_all.append({"h": hh, "annulus": list(f.annulus), "a": f.a, "b": f.b, "rel_residual": f.rel_residual,
                            "d0_fit": f.coefficients[0],
                            "d0_image": float(f.a * image(by_h[hh].eps)[0] * hh / R)})
    c, gmax = tip_pressure_log_coefficient(dom, by_h[s.multipole_reference_depth], s.tip_range)
    mid = float(np.sqrt(s.tip_range[0] * s.tip_range[1]))
    c_lo, _ = tip_pressure_log_coefficient(dom, by_h[s.multipole_reference_depth], (s.tip_range[0], mid))
    c_hi, _ = tip_pressure_log_coefficient(dom, by_h[s.multipole_reference_depth], (mid, s.tip_range[1]))
    ext = _extrapolate_domain(mult, s)
    ext["a_reciprocity_extrapolated"] = ext.pop("a")
    ext["b_fixed_annuli"] = ext.pop("b")
    quad = _quadrupole_summary(dom, by_h, dict(zip(h, a_E)), image, s)
    corr = _corrected_dipole_summary(h[h >= s.h_min_fit - 1e-12], a_E_cor[h >= s.h_min_fit - 1e-12], mult, s)
    out = {
        "mesh": {"n_theta": dom.spec.n_theta, "aspect": dom.spec.aspect, "r_min": dom.spec.r_min,
                 "ratio": dom.spec.ratio, "n_rings": dom.spec.n_rings, "n_dofs": int(dom.space.n),
                 "n_elements": int(dom.mesh.t.shape[1]),
                 "min_element_size": float(dom.space.elem_h.min())},
        "branch": [asdict(p) for p in pts],
        "eps_c_branch": ec_b, "eps_c_branch_stderr": se_b, "eps_c_branch_small_h_fit": ec_b2, "h2_slope": float(1.0 / coef_b[1]),
        "energy_depths": [float(x) for x in h], "eps_energy_zero": [float(x) for x in e_E],
        "energy_slope_over_h2": [float(x) for x in k_E],
        "eps_c_energy": ec_e, "eps_c_energy_stderr": se_e, "eps_c_energy_small_h_fit": ec_e2,
        "multipoles": mult,
        **ext,
        **quad,
        **corr,
        "image_coefficients": image_table,
        "image_d0": [float(x) for x in d0], "image_d1": [float(x) for x in d1],
        "a_energy_raw": [float(x) for x in a_E], "a_energy_corrected": [float(x) for x in a_E_cor],
        "eps_local": [float(x) for x in eps_loc],
        "lsq_fit": {"a": lsq.a, "b": lsq.b, "annulus": list(lsq.annulus), "rel_residual": lsq.rel_residual},
        "lsq_fits": lsq_all,
        "tip_pressure_log_coefficient": c, "tip_pressure_log_coefficient_lower_half": c_lo,
        "tip_pressure_log_coefficient_upper_half": c_hi,
        "tip_max_grad_u": gmax,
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
                           abs(fine["eps_c_branch"] - fine["eps_c_energy"]),
                           abs(fine["eps_c_branch"] - fine["eps_c_branch_small_h_fit"]))),
        "eps_c_energy": float(max(abs(fine["eps_c_energy"] - prev["eps_c_energy"]), fine["eps_c_energy_stderr"],
                                  abs(fine["eps_c_energy"] - fine["eps_c_energy_small_h_fit"]))),
        "a": float(max(abs(fine["a"] - prev["a"]), fine["a_corrected_spread_depths"],
                       fine["a_corrected_extrapolation_step"], fine["a_corrected_annulus_difference"])),
        "b": float(max(abs(fine["b"] - prev["b"]), fine["b_fit_range"], fine["b_domain_step"])),
        "tip_pressure_log_coefficient": float(max(
            abs(fine["tip_pressure_log_coefficient"] - prev["tip_pressure_log_coefficient"]),
            abs(fine["tip_pressure_log_coefficient"] - fine["tip_pressure_log_coefficient_lower_half"]),
            abs(fine["tip_pressure_log_coefficient"] - fine["tip_pressure_log_coefficient_upper_half"]))),
    }
    higher = compute_higher_order_constants(fine["eps_c_branch"], fine["a"], fine["b"], settings.higher_order)
    unc.update(higher["uncertainty"])
    return {
        "eps_c": fine["eps_c_branch"],
        "eps_c_energy": fine["eps_c_energy"],
        "a": fine["a"],
        "b": fine["b"],
        "tip_pressure_log_coefficient": fine["tip_pressure_log_coefficient"],
        "kappa3": higher["kappa3"],
        "lambda4": higher["lambda4"],
        "uncertainty": unc,
        "far_field_response": higher["table"],
        "convergence": rows,
        "settings": asdict(settings),
        "seconds": time.time() - t0,
    }

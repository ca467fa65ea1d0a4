"""Convergence table of the inner constants (mesh, domain size, annulus vs eps_c, a, b).

Usage::

    python validation/inner_convergence.py            # table from the packaged cache
    python validation/inner_convergence.py --recompute [--quick]   # rerun first (minutes)
    python validation/inner_convergence.py --markdown FILE   # also write the tables to FILE

The cache (``inner/data/inner_constants.json``) holds every per-mesh number; this script only
formats it, so the table always matches the committed data.
"""

from __future__ import annotations

import argparse
import logging
import sys


def table(data: dict) -> str:
    rows = data["convergence"]
    out = []
    out.append("## Meshes (quarter disc R = 1, graded toward the tip)\n")
    out.append("| n_theta | aspect | ring ratio q | rings | r_min | min elem | dofs | eps_c (branch fit) | "
               "eps_c (energy zero) | a | b | c (tip p ~ c ln r) | max pen./h | s |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        m = r["mesh"]
        out.append(
            f"| {m['n_theta']} | {m['aspect']} | {m['ratio']:.3f} | {m['n_rings']} | {m['r_min']:.0e} | "
            f"{m['min_element_size']:.1e} | {m['n_dofs']} | {r['eps_c_branch']:.5f} +- {r['eps_c_branch_stderr']:.5f} | "
            f"{r['eps_c_energy']:.5f} +- {r['eps_c_energy_stderr']:.5f} | {r['a']:.4f} | {r['b']:.3f} | "
            f"{r['tip_pressure_log_coefficient']:.4f} | {r['max_penetration_over_h']:.1e} | {r['seconds']:.0f} |")
    out.append("\n## Branch eps(h) (h = tip depth / domain radius; R/h = domain size in inner units)\n")
    hs = [p["h"] for p in rows[0]["branch"]]
    out.append("| n_theta | " + " | ".join(f"h={h:g} (R/h={1/h:.0f})" for h in hs) + " |")
    out.append("|---|" + "---|" * len(hs))
    for r in rows:
        out.append(f"| {r['mesh']['n_theta']} | " + " | ".join(f"{p['eps']:.6f}" for p in r["branch"]) + " |")
    out.append("\n## Energy-zero strain eps_E(h) (tip held at depth h)\n")
    out.append("| n_theta | " + " | ".join(f"h={h:g}" for h in rows[0]["energy_depths"]) + " |")
    out.append("|---|" + "---|" * len(rows[0]["energy_depths"]))
    for r in rows:
        out.append(f"| {r['mesh']['n_theta']} | " + " | ".join(f"{e:.6f}" for e in r["eps_energy_zero"]) + " |")
    from inner.sulcus.multipole import dipole_from_energy_slope

    out.append("\n## Dipole from the energy slope (reciprocity flux at the outer boundary |Y| = R/h)\n")
    out.append("| n_theta | " + " | ".join(f"R/h={1/h:.0f}" for h in hs) + " |")
    out.append("|---|" + "---|" * len(hs))
    for r in rows:
        if "energy_slope_over_h2" in r:
            vals = [dipole_from_energy_slope(k, p["eps"]) for k, p in zip(r["energy_slope_over_h2"], r["branch"])]
            out.append(f"| {r['mesh']['n_theta']} | " + " | ".join(f"{v:.4f}" for v in vals) + " |")
    if "a_energy_corrected" in rows[-1]:
        out.append("\n## Image (finite-domain) correction of the dipole (`inner.sulcus.domain_correction`)\n")
        out.append("a_raw: energy-slope dipole (normalised by h^2); d0: translation of the image of F_-1 "
                   "(unit disc); h_eff/h = 1 + a_raw d0 h/R; a_corrected = a_raw / (h_eff/h)^2; "
                   "eps_local = eps - lam^2 a_raw d1 (h/R)^2 (strain seen by the crease).\n")
        out.append("| n_theta | R/h | eps (branch) | a_raw | d0 | d1 | h_eff/h | a_corrected | eps_local |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            if "a_energy_corrected" not in r:
                continue
            for i, h in enumerate(r["energy_depths"]):
                ratio = 1.0 + r["a_energy_raw"][i] * r["image_d0"][i] * h
                out.append(f"| {r['mesh']['n_theta']} | {1/h:.0f} | {r['branch'][i]['eps']:.6f} | "
                           f"{r['a_energy_raw'][i]:.4f} | {r['image_d0'][i]:.4f} | {r['image_d1'][i]:.3f} | "
                           f"{ratio:.5f} | {r['a_energy_corrected'][i]:.4f} | {r['eps_local'][i]:.6f} |")
    corr = "a_corrected" in rows[-1]["multipoles"][0]
    out.append("\n## Dipole a and quadrupole b (reciprocity integrals) by domain size and annulus\n")
    out.append("| n_theta | R/h | annulus (inner units) | a | b |" + (" a corrected |" if corr else ""))
    out.append("|---|---|---|---|---|" + ("---|" if corr else ""))
    for r in rows:
        for m in r["multipoles"]:
            out.append(f"| {r['mesh']['n_theta']} | {m['R_over_h']:.0f} | {m['annulus'][0]:g}-{m['annulus'][1]:g} | "
                       f"{m['a']:.4f} | {m['b']:.3f} |" + (f" {m['a_corrected']:.4f} |" if corr else ""))
    if "quadrupole_extrapolation" in rows[-1]:
        out.append("\n## Quadrupole b: reciprocity on annuli [rho, 4 rho], extrapolated in rho (`inner.sulcus.quadrupole`)\n")
        out.append("b_corrected = (b - a x dipole leak) / (h_eff/h)^3; b_inf = median of the fits "
                   "b + C/rho (+ D/rho^2) over rho_min 4/6/8 (all annuli or the largest dropped).\n")
        radii = sorted({a["rho"] for r in rows for q in r["quadrupole_extrapolation"] for a in q["annuli"]})
        out.append("| n_theta | R/h | " + " | ".join(f"rho={x:g}" for x in radii) + " | b_inf | fit range |")
        out.append("|---|---|" + "---|" * (len(radii) + 2))
        for r in rows:
            for q in r["quadrupole_extrapolation"]:
                by = {a["rho"]: a["b_corrected"] for a in q["annuli"]}
                cells = " | ".join(f"{by[x]:+.3f}" if x in by else "" for x in radii)
                out.append(f"| {r['mesh']['n_theta']} | {q['R_over_h']:.0f} | {cells} | {q['b']:+.3f} | {q['b_fit_range']:.3f} |")
    lcorr = "d0_fit" in rows[-1].get("lsq_fits", [{}])[0]
    out.append("\n## Least-squares multipole fit (cross-check; degrees -3..3)\n")
    out.append("| n_theta | R/h | annulus | a | b | rel. residual |"
               + (" degree-0 coefficient | image prediction a d0 h/R |" if lcorr else ""))
    out.append("|---|---|---|---|---|---|" + ("---|---|" if lcorr else ""))
    for r in rows:
        for m in r.get("lsq_fits", []):
            out.append(f"| {r['mesh']['n_theta']} | {1/m['h']:.0f} | {m['annulus'][0]:g}-{m['annulus'][1]:g} | "
                       f"{m['a']:.4f} | {m['b']:.3f} | {m['rel_residual']:.1e} |"
                       + (f" {m['d0_fit']:.4f} | {m['d0_image']:.4f} |" if lcorr else ""))
    u = data["uncertainty"]
    out.append("\n## Result\n")
    out.append(f"- eps_c = {data['eps_c']:.5f} +- {u['eps_c']:.5f} (branch); "
               f"energy route {data['eps_c_energy']:.5f} +- {u['eps_c_energy']:.5f}")
    out.append(f"- a = {data['a']:.4f} +- {u['a']:.4f}, b = {data['b']:.3f} +- {u['b']:.3f}")
    if "a_reciprocity_extrapolated" in rows[-1]:
        f = rows[-1]
        out.append(f"- a: image-corrected energy-slope dipole, h -> 0 intercept over h <= h_fit; corrected "
                   f"spread over those depths {f['a_corrected_spread_depths']:.4f}, corrected reciprocity "
                   f"(largest annulus, largest domain) {f['a_corrected_reciprocity_largest']:.4f}; "
                   f"uncorrected reciprocity extrapolated linearly in h/R: {f['a_reciprocity_extrapolated']:.4f}")
    out.append(f"- c = {data['tip_pressure_log_coefficient']:.4f} +- {u['tip_pressure_log_coefficient']:.4f}")
    prov = data.get("provenance", {})
    out.append(f"- made by `{prov.get('command', 'sulcasym inner --recompute')}` ({prov.get('mode')} mode), "
               f"sulcasym {prov.get('version')}")
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--recompute", action="store_true")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", default=None, help="read this JSON instead of the packaged cache")
    ap.add_argument("--markdown", default=None, help="write the table to this file")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    logging.getLogger("skfem").setLevel(logging.WARNING)
    from inner import cache

    data = cache.recompute(quick=a.quick, path=a.json) if a.recompute else cache.load(a.json)
    text = table(data)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("# Inner solver convergence\n\nGenerated by `python validation/inner_convergence.py "
                    "--markdown FILE` from `inner/data/inner_constants.json`.\n\n" + text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

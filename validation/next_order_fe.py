"""FE branches at finite depth against the two-term theory: the table.

Reads stored ``sulcasym simulate --json`` records (any ``*.json`` with a ``branch`` under the
given directories, default ``runs/sweep-fig1c/results``: the store of the Fig. 1c sweep, which
``docs/data/next_order_sweep.toml`` adds the unsupported slab and the quick meshes to), or
launches the missing ones (``--launch``, serially, single-threaded). For each case (support, L, faces) and mesh (full / ``--quick``):

- the worst ``|eps_0 - (eps_c + h^2/(2 alpha) + kappa_E h^3)|`` over the branch points with
  ``h <= 0.05``, in units of ``h^2/|alpha|`` (and the same for the leading-order law alone);
- the FE's cubic coefficients (energy route ``kappa_E``, branch ``kappa``; free cubic fits,
  window spread) against the theory's;
- ``alpha_fe`` with ``eps_c`` and the cubic held at the theory's (one parameter), its error bar
  = the largest deviation over the fit windows and the two meshes;
- the far-surface shift ``(u2 - u_r2)(L/2, 0) / h^2`` against the theory's (depth-gauge check);
- the quadrupole strength ``b`` implied by each case's ``kappa_E`` (``kappa_E = kappa_depth/2 +
  b Mq``), and their weighted mean over the cases with a usable lever arm;
- the *common tip offset* table (:func:`sulcasym.fe.fits.fit_common_offset`): the one-face
  supported branches whose top crease sits in the same tip mesh (the isosceles fan with legs 1:
  ``L = 2`` or ``L/2 > 1.5``, inner/slab/mesh.py) share one ``eps_c`` error, fitted jointly; per
  case ``alpha_fe`` with the cubic free and held at the theory's, and one common ``b``.

    python validation/next_order_fe.py [DIR ...] [--out summary.json] [--markdown table.md] [--launch]

Takes seconds from stored runs; each launched full run is 100-300 s on an idle core. The stored
records and the pooled fits are the modules :mod:`fe_branches` and :mod:`pooled_fits` beside
this script.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

import numpy as np

from fe_branches import arrays, load_runs, mesh_signature, record_fan, record_mesh
from inner.sulcus.multipole import dipole_from_energy_slope
from pooled_fits import (POOL_WINDOWS, common_offset_table, own_offset_tables, print_common, print_resolved,
                         print_sensitivity, resolved_pool)
from provenance import command, markdown_output, repo_path
from sulcasym.constants import load_cached_constants
from sulcasym.fe.fits import constrained_alpha, cubic_fit, fit_b as fit_b_case, relative_residuals, windows
from sulcasym.theory.next_order import next_order
from sulcasym.theory import alpha

CASES = ([("sliding", L, "one") for L in (0.5, 1.0, 2.0, 3.0, 4.29, 8.0)]
         + [("bonded", L, "one") for L in (2.0, 4.0)]
         + [("free", L, f) for L in (1.0, 2.4) for f in ("one", "both")])
H_LO = {False: 0.005, True: 0.012}  # the default fit windows' lower ends (inner.slab.simulation)


def analyse(rec, th, eps_c, energy_theory) -> dict:
    """One run against the two-term theory ``th`` (a NextOrderResult)."""
    h, eps, eps0, far = arrays(rec)
    lo = H_LO[bool(rec["quick"])]
    out = {"file": repo_path(rec["_file"]), "n_dofs": rec.get("n_dofs"), "h_min": float(h.min()), "h_max": float(h.max())}
    for route, y, kap in (("energy", eps0, th.kappa_energy_route), ("direct", eps, th.kappa)):
        for where, m in (("all", h <= 0.05), ("window", (h >= lo) & (h <= 0.05))):
            r2 = relative_residuals(h[m], y[m], eps_c, th.alpha, kap, route)
            r1 = relative_residuals(h[m], y[m], eps_c, th.alpha, 0.0, route)
            fn = th.energy_zero_strain if route == "energy" else th.branch_strain
            r3 = (y[m] - fn(h[m], eps_c, resummed=True)) / (h[m] ** 2 / abs(th.alpha))
            r4 = (y[m] - fn(h[m], eps_c, strain_dependence=True)) / (h[m] ** 2 / abs(th.alpha))
            out[f"{route}_worst_strain_dependent_{where}"] = float(np.max(np.abs(r4)))
            out[f"{route}_worst_two_term_{where}"] = float(np.max(np.abs(r2)))
            out[f"{route}_worst_leading_{where}"] = float(np.max(np.abs(r1)))
            out[f"{route}_worst_resummed_{where}"] = float(np.max(np.abs(r3)))
        fits = [f for f in (cubic_fit(h, y, w, route) for w in windows(lo)) if f]
        main = cubic_fit(h, y, (lo, 0.1), route)
        out[f"{route}_kappa_fe"] = main["kappa"] if main else float("nan")
        out[f"{route}_kappa_fe_spread"] = [min(f["kappa"] for f in fits), max(f["kappa"] for f in fits)]
        out[f"{route}_alpha_cubic"] = main["alpha"] if main else float("nan")
        ac = [constrained_alpha(h, y, eps_c, kap, w, route) for w in windows(lo)]
        out[f"{route}_alpha_constrained"] = constrained_alpha(h, y, eps_c, kap, (lo, 0.1), route)
        out[f"{route}_alpha_constrained_windows"] = [float(a) for a in ac]
        Ap = th.inverse_alpha_strain_derivative
        acs = [constrained_alpha(h, y, eps_c, kap, w, route, Ap) for w in windows(lo)]
        out[f"{route}_alpha_strain_dependent"] = constrained_alpha(h, y, eps_c, kap, (lo, 0.1), route, Ap)
        out[f"{route}_alpha_strain_dependent_windows"] = [float(a) for a in acs]
        # the same with the cubic switched off (how much the kappa term matters to alpha)
        out[f"{route}_alpha_leading_only"] = constrained_alpha(h, y, eps_c, 0.0, (lo, 0.05), route)
    bf = [f for f in (fit_b_case(h, eps0, th, eps_c, w) for w in windows(lo)) if f]
    main_b = fit_b_case(h, eps0, th, eps_c, (lo, 0.1))
    out["b_fit"] = main_b["b"] if main_b else float("nan")
    out["b_fit_windows"] = [f["b"] for f in bf]
    out["b_fit_eps_c_offset"] = main_b["eps_c_offset"] if main_b else float("nan")
    m = (h >= lo) & (h <= 0.1)
    k = np.polyfit(h[m], far[m] / h[m] ** 2, 1)
    out["far_shift_coefficient_fe"] = float(k[1])  # h -> 0 intercept of far_shift / h^2
    # pointwise: far shift = a h_in^2 (far field per unit dipole), h_in = h (1 + a R h): the
    # depth renormalisation seen at the far surface; ratio FE / theory at the smallest depths
    sm = h <= 0.0125
    out["far_shift_ratio_small_h"] = (far[sm] / (th.far_surface_shift_coefficient * th.inner_depth(h[sm]) ** 2)).tolist()
    out["far_shift_ratio_small_h_plain"] = (far[sm] / (th.far_surface_shift_coefficient * h[sm] ** 2)).tolist()
    # the crease's dipole from the energy slope, normalised by the inner depth h_in (the depth
    # renormalisation) instead of h: mean over the window, against the inner a
    slope = np.array([p["energy_slope"] for p in rec["branch"]])
    n_cr = 2 if rec["faces"] == "both" else 1
    for tag, d in (("h", h), ("h_in", th.inner_depth(h))):
        k_ = -slope[m] / (n_cr * d[m] ** 2)
        out[f"a_fe_by_{tag}"] = [dipole_from_energy_slope(float(x), rec["eps_c"]) for x in (k_.min(), k_.max())]
    # reduced energy at finite depth: E / (L delta^2 Delta E~) = 1 + e_1 h (+ c), delta from the
    # inner eps_c; slope and intercept of a line in h over the window
    E = np.array([p["energy_per_period"] for p in rec["branch"]])
    ratio = E[m] / (rec["L"] * (eps[m] - eps_c) ** 2 * energy_theory)
    k = np.polyfit(h[m], ratio - 1.0, 1)
    out["reduced_energy_e1_fe"], out["reduced_energy_ratio_at_0"] = float(k[0]), float(1 + k[1])
    # the same against the depth (no threshold needed): E / (Delta E~ L h^4/alpha^2) = 1 + e_h h
    ratio_h = E[m] / (energy_theory * rec["L"] * h[m] ** 4 / th.alpha**2)
    k = np.polyfit(h[m], ratio_h - 1.0, 1)
    out["energy_depth_e_h_fe"], out["energy_depth_ratio_at_0"] = float(k[0]), float(1 + k[1])
    return out


def table(runs, constants):
    rows = []
    for case in CASES:
        sup, L, faces = case
        th = next_order(L, sup, faces, constants)
        e_th = alpha(L, sup, faces, constants).reduced_energy
        row = {"support": sup, "L": L, "faces": faces, "alpha": th.alpha, "kappa": th.kappa,
               "kappa_E": th.kappa_energy_route, "kappa_depth": th.kappa_depth,
               "kappa_quadrupole": th.kappa_quadrupole, "Mq": th.quadrupole_strain,
               "far_shift_theory": th.far_surface_shift_coefficient,
               "reduced_energy_next_order": th.reduced_energy_coefficient, "reduced_energy": e_th,
               "energy_depth_e_h": th.energy_depth_coefficient,
               "meshes": {}}
        for quick in (False, True):
            rec = runs.get((sup, round(L, 4), faces, quick))
            if rec is not None:
                row["meshes"]["quick" if quick else "full"] = analyse(rec, th, constants.eps_c, e_th)
        ms = row["meshes"]
        if ms:
            best = ms.get("full") or ms["quick"]
            vals = [a for mm in ms.values() for a in mm["energy_alpha_constrained_windows"] if np.isfinite(a)]
            row["alpha_fe"] = best["energy_alpha_constrained"]
            row["alpha_fe_err"] = float(max(abs(v - row["alpha_fe"]) for v in vals))
            row["alpha_fe_mesh"] = "full" if "full" in ms else "quick"
            ks = [k for mm in ms.values() for k in mm["energy_kappa_fe_spread"]] + [best["energy_kappa_fe"]]
            row["kappa_E_fe"] = best["energy_kappa_fe"]
            row["kappa_E_fe_err"] = float(max(abs(k - row["kappa_E_fe"]) for k in ks))
            # b from this case's energy route (strain-dependent two-term law, b and an eps_c
            # offset fitted); error: the largest deviation over windows and meshes
            vals_s = [a for mm in ms.values() for a in mm["energy_alpha_strain_dependent_windows"] if np.isfinite(a)]
            row["alpha_fe_strain_dependent"] = best["energy_alpha_strain_dependent"]
            row["alpha_fe_strain_dependent_err"] = float(max(abs(v - row["alpha_fe_strain_dependent"]) for v in vals_s))
            if abs(th.quadrupole_strain) > 0.1:
                bs = [b for mm in ms.values() for b in mm["b_fit_windows"]]
                row["b_implied"] = best["b_fit"]
                row["b_implied_err"] = float(max(abs(b - best["b_fit"]) for b in bs))
        rows.append(row)
    return rows


def fit_b(rows) -> dict:
    """Weighted mean of the per-case ``b`` (weights 1/err^2; err floored at 0.02) and the
    leave-one-out range."""
    use = [r for r in rows if "b_implied" in r and np.isfinite(r["b_implied"])]
    if not use:
        return {"b": float("nan"), "n": 0}
    b = np.array([r["b_implied"] for r in use])
    e = np.maximum([r["b_implied_err"] for r in use], 0.02)
    w = 1 / e**2
    mean = float(np.sum(w * b) / np.sum(w))
    err = float(1 / np.sqrt(np.sum(w)))
    chi2 = float(np.sum(w * (b - mean) ** 2) / max(1, len(b) - 1))
    loo = [float(np.sum(np.delete(w * b, i)) / np.sum(np.delete(w, i))) for i in range(len(b))] if len(b) > 1 else [mean]
    return {"b": mean, "b_err": err * max(1.0, np.sqrt(chi2)), "chi2_per_dof": chi2,
            "leave_one_out": [min(loo), max(loo)], "n": len(b),
            "cases": [f"{r['support']} L={r['L']:g} {r['faces']}" for r in use]}


def launch(missing, outdir):
    exe = os.path.join(os.path.dirname(sys.executable), "sulcasym")
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    for sup, L, faces, quick in missing:
        name = f"{sup}_L{L:g}_{faces}_{'quick' if quick else 'full'}"
        cmd = [exe, "simulate", "--support", sup, "--L", str(L), "--faces", faces, "--json",
               "--out", os.path.join(outdir, name)] + (["--quick"] if quick else [])
        print("running", " ".join(["sulcasym"] + cmd[1:]), flush=True)
        with open(os.path.join(outdir, name + ".json"), "w") as f:
            subprocess.run(cmd, stdout=f, env=env, check=True)


def print_table(rows, bfit):
    print("| case | alpha theory | kappa_E theory | kappa_E FE (free cubic) | alpha_fe (cubic held) | err | worst "
          "two-term / leading, h<=0.05 (h_lo..0.05) | far shift FE / a h_in^2, h<=0.0125 | alpha_fe with A' "
          "(err); its worst residual | b fitted |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        name = f"{r['support']} L={r['L']:g}" + (f" {r['faces']}" if r["support"] == "free" else "")
        if not r["meshes"]:
            print(f"| {name} | {r['alpha']:.4f} | {r['kappa_E']:.3f} | (no run) |||||")
            continue
        best = r["meshes"][r["alpha_fe_mesh"]]
        rel = (r["alpha_fe"] - r["alpha"]) / r["alpha"]
        b = f"{r['b_implied']:+.2f} +- {r['b_implied_err']:.2f}" if "b_implied" in r else "-"
        fr = best["far_shift_ratio_small_h"]
        fs = f"{min(fr):.3f}-{max(fr):.3f}" if fr else "-"
        rs = (r["alpha_fe_strain_dependent"] - r["alpha"]) / r["alpha"]
        sd = (f"{r['alpha_fe_strain_dependent']:.4f} ({rs:+.1%}) +- {r['alpha_fe_strain_dependent_err'] / abs(r['alpha']):.1%}"
              f"; {best['energy_worst_strain_dependent_all']:.3f}")
        print(f"| {name} ({r['alpha_fe_mesh']}) | {r['alpha']:.4f} | {r['kappa_E']:.3f} | "
              f"{r['kappa_E_fe']:.3f} +- {r['kappa_E_fe_err']:.3f} | {r['alpha_fe']:.4f} ({rel:+.1%}) | "
              f"{r['alpha_fe_err'] / abs(r['alpha']):.1%} | {best['energy_worst_two_term_all']:.3f} / "
              f"{best['energy_worst_leading_all']:.3f} ({best['energy_worst_two_term_window']:.3f} / "
              f"{best['energy_worst_leading_window']:.3f}) | {fs} | {sd} | {b} |")
    print(f"\nb from the FE cubic coefficients: {bfit.get('b', float('nan')):+.3f} +- "
          f"{bfit.get('b_err', float('nan')):.3f} over {bfit['n']} cases "
          f"(leave-one-out {bfit.get('leave_one_out')}, chi2/dof {bfit.get('chi2_per_dof', float('nan')):.2f})")


def smallest_point_offsets(runs, constants, eps_c_energy: float, n: int = 3) -> list:
    """Per one-face branch: the mean of ``eps0 - eps_c - h^2/(2 alpha) - kappa_E h^3`` over its
    ``n`` smallest depths (the tip's ``eps_c`` error plus ``O(h^4)``; against the inner
    ``eps_c`` and ``eps_c_energy``), with its tip-mesh family and mesh."""
    out = []
    for k in sorted(runs):
        if k[2] != "one":
            continue
        th = next_order(k[1], k[0], k[2], constants)
        h, _, eps0, _ = arrays(runs[k])
        o = np.argsort(h)[:n]
        d = eps0[o] - constants.eps_c - h[o] ** 2 / (2 * th.alpha) - th.kappa_energy_route * h[o] ** 3
        out.append({"support": k[0], "L": k[1], "quick": k[3], "fan": record_fan(runs[k]),
                    "mesh": mesh_signature(record_mesh(runs[k])), "h": [float(x) for x in h[o]],
                    "offset_vs_eps_c": float(d.mean()),
                    "offset_vs_eps_c_energy": float(d.mean() + constants.eps_c - eps_c_energy)})
    return out


def write_tip_thresholds(common, constants, path, argv) -> None:
    """The FE's own threshold per tip mesh, ``eps_c + offset`` of the pooled fits (median over
    the three windows, their range as the spread), written with provenance
    (:mod:`inner.slab.tip_threshold`)."""
    import datetime

    from inner.slab.tip_threshold import family_name, write
    from sulcasym import __version__

    fams = {}
    for quick in (False, True):
        tabs = [t for t in common if t["quick"] == quick]
        if not tabs:
            continue
        vals = sorted(t["eps_c"] + t["offset_free"] for t in tabs)
        name = family_name(*tabs[0]["mesh"])  # the mesh the pooled tables were fitted on
        fams[name] = {"eps_c_fe": float(np.median(vals)), "spread": [vals[0], vals[-1]],
                      "n_branches": len(tabs[0]["rows"]),
                      "branches": [f"{r['support']} L={r['L']:g}" for r in tabs[0]["rows"]],
                      "windows": [t["window"] for t in tabs], "eps_c_inner": constants.eps_c}
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    except OSError:
        commit = ""
    write({"families": fams, "provenance": {
        "command": command(__file__, argv), "version": __version__,
        "commit": commit, "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "method": "sulcasym.fe.fits.fit_common_offset over the stored energy-route branches of each "
                  "family (cubic free), windows as listed"}}, path)
    print(f"wrote {repo_path(path)}: " + ", ".join(f"{k}: {v['eps_c_fe']:.8f}" for k, v in fams.items()))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="*", default=["runs/sweep-fig1c/results"])
    p.add_argument("--out", default=None, help="write the summary JSON here")
    p.add_argument("--launch", action="store_true", help="run the missing cases first (serially)")
    p.add_argument("--launch-dir", default="runs/nextorder")
    p.add_argument("--write-tip-thresholds", default=None, metavar="FILE",
                   help="write the pooled FE thresholds per tip mesh (inner/data/slab_tip_thresholds.json)")
    p.add_argument("--markdown", default=None, metavar="FILE",
                   help="also write the printed tables to FILE, headed by the command that made them")
    args = p.parse_args(argv)
    with markdown_output(args.markdown, __file__, argv, __doc__.splitlines()[0]):
        return report(args, argv)


def report(args, argv=None):
    """Print the tables of ``args`` (parsed by :func:`main`); write ``--out`` and
    ``--write-tip-thresholds``."""
    c = load_cached_constants()
    runs = load_runs(args.dirs)
    if args.launch:
        missing = [(s, L, f, q) for s, L, f in CASES for q in (False, True) if (s, round(L, 4), f, q) not in runs]
        os.makedirs(args.launch_dir, exist_ok=True)
        launch(missing, args.launch_dir)
        runs = load_runs(args.dirs + [args.launch_dir])
    rows = table(runs, c)
    bfit = fit_b(rows)
    print_table(rows, bfit)
    print("\nThe tip's eps_c error seen by each branch's three smallest depths (eps0 - eps_c - h^2/(2 alpha) "
          "- kappa_E h^3; against eps_c and eps_c_energy of the inner cache):")
    from inner.cache import load as load_inner_cache

    sp = smallest_point_offsets(runs, c, load_inner_cache()["eps_c_energy"])
    for r in sp:
        print(f"  {r['support']:8s} L={r['L']:<5g} {'quick' if r['quick'] else 'full '} fan {r['fan']:7s} mesh {r['mesh']}: "
              f"{r['offset_vs_eps_c']:+.2e} / {r['offset_vs_eps_c_energy']:+.2e}")
    common = []
    for quick in (False, True):
        for window, powers in POOL_WINDOWS:
            try:
                common.append(common_offset_table(runs, c, quick, window, powers))
            except ValueError as exc:
                print(f"common tip offset ({'quick' if quick else 'full'}, {window}): {exc}")
                continue
            print_common(common[-1])
    resolved, pooled = [], set()
    for quick in (False, True):
        try:
            resolved.append(resolved_pool(runs, c, quick, sensitivity=not quick))
        except ValueError as exc:
            print(f"resolved fits ({'quick' if quick else 'full'}): {exc}")
            continue
        pooled.update(tuple(k) for k in resolved[-1]["keys"])
        print_resolved(f"Resolved fits, common tip offset, {'quick' if quick else 'full'} meshes (unit fan)",
                       resolved[-1:])
        if "sensitivity" in resolved[-1]:
            print_sensitivity("The pooled b and held alpha under other fit choices (same branches)",
                              resolved[-1]["sensitivity"])
    own = own_offset_tables(runs, c, exclude=pooled)
    print_resolved("Resolved fits, each branch with its own offset (the cells with tip fans of their own, "
                   "the unsupported slab)", own)
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"rows": rows, "b_fit": bfit, "b_inner": c.b, "eps_c": c.eps_c, "a": c.a,
                       "common_tip_offset": common, "smallest_point_offsets": sp,
                       "resolved_common_offset": resolved, "resolved_own_offset": own}, f, indent=1)
    if args.write_tip_thresholds:
        write_tip_thresholds(common, c, args.write_tip_thresholds, argv if argv is not None else sys.argv[1:])
    return rows, bfit


if __name__ == "__main__":
    main()

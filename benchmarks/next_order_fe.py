"""FE branches at finite depth against the two-term theory (issue 11, item 3-4): the table.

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
- the *common tip offset* table (:func:`sulcasym.finite_depth.fit_common_offset`): the one-face
  supported branches whose top crease sits in the same tip mesh (the isosceles fan with legs 1:
  ``L = 2`` or ``L/2 > 1.5``, inner/slab/mesh.py) share one ``eps_c`` error, fitted jointly; per
  case ``alpha_fe`` with the cubic free and held at the theory's, and one common ``b``.

    python benchmarks/next_order_fe.py [DIR ...] [--out summary.json] [--launch]

Takes seconds from stored runs; each launched full run is 100-300 s on an idle core.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys

import numpy as np

from inner.sulcus.multipole import dipole_from_energy_slope
from sulcasym.constants import load_cached_constants
from outer.errors import ParameterError
from sulcasym.finite_depth import (TIP_WINDOWS, constrained_alpha, cubic_fit, fit_b as fit_b_case,
                                   fit_common_offset, relative_residuals, resolved_fits, windows)
from sulcasym.next_order import next_order
from sulcasym.theory import alpha

CASES = ([("sliding", L, "one") for L in (0.5, 1.0, 2.0, 3.0, 4.29, 8.0)]
         + [("bonded", L, "one") for L in (2.0, 4.0)]
         + [("free", L, f) for L in (1.0, 2.4) for f in ("one", "both")])
H_LO = {False: 0.005, True: 0.012}  # the default fit windows' lower ends (inner.slab.simulation)


def stored_records(dirs):
    """Every stored branch record (``*.json`` with a ``branch``, no bending length) under
    ``dirs``, oldest file first, with its path in ``_file``; sweep cache entries unwrapped."""
    files = sorted({f for d in dirs for f in glob.glob(os.path.join(d, "**", "*.json"), recursive=True)},
                   key=os.path.getmtime)
    for f in files:
        try:
            rec = json.load(open(f))
        except (json.JSONDecodeError, UnicodeDecodeError, OSError):
            continue
        if isinstance(rec, dict) and isinstance(rec.get("record"), dict):  # sweep cache entries
            rec = rec["record"]
        if not isinstance(rec, dict) or "branch" not in rec or rec.get("l_r", 0) != 0:
            continue
        rec["_file"] = f
        yield rec


def load_runs(dirs) -> dict:
    """``{(support, L, faces, quick): record}``; the newest file wins on duplicates."""
    runs = {}
    for rec in stored_records(dirs):
        f = rec["_file"]
        key = (rec["support"], round(float(rec["L"]), 4), rec["faces"], bool(rec["quick"]))
        old = runs.get(key)
        if old is not None and record_mesh(old) != record_mesh(rec):
            # another mesh of the same case (a refinement or unit-fan store beside the sweep's):
            # the default mesh keeps the key, so a mixed listing cannot thin the pooled family
            if _is_default_mesh(old) and not _is_default_mesh(rec):
                print(f"note: {f} ({mesh_signature(record_mesh(rec))}, fan {record_fan(rec)}) left out: the case has "
                      f"a default-mesh record ({old['_file']})")
                continue
        runs[key] = rec
    return runs


def record_mesh(rec):
    """The fine mesh of a stored record, as a :class:`inner.slab.mesh.SlabMeshSpec`."""
    from inner.slab.mesh import SlabMeshSpec

    return SlabMeshSpec(**rec["mesh"])


def _is_default_mesh(rec) -> bool:
    """True if a record's fine mesh is the default of its resolution."""
    from inner.slab.simulation import SimulationSpec

    spec = SimulationSpec(support=rec["support"], L=float(rec["L"]), faces=rec["faces"], quick=bool(rec["quick"]))
    return record_mesh(rec) == spec.fine_mesh()


def arrays(rec):
    b = rec["branch"]
    return tuple(np.array([p[k] for p in b]) for k in ("h", "eps", "eps_energy_zero", "far_shift"))


def analyse(rec, th, eps_c, energy_theory) -> dict:
    """One run against the two-term theory ``th`` (a NextOrderResult)."""
    h, eps, eps0, far = arrays(rec)
    lo = H_LO[bool(rec["quick"])]
    out = {"file": rec["_file"], "n_dofs": rec.get("n_dofs"), "h_min": float(h.min()), "h_max": float(h.max())}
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


def run_specs(store: str, items, extra: dict | None = None) -> None:
    """Compute and store the branches of ``items`` (``(spec, file name)``) not yet in
    ``store``: serially, one thread each, the record of :func:`sulcasym.sweep.simulate_task`
    with its wall time (and the fields of ``extra``), written atomically. A branch that fails to
    converge leaves ``NAME.failed.json`` (its Newton histories) and stops the run."""
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(k, "1")
    import time

    from inner.cache import write_text_atomic
    from outer.errors import ConvergenceError, convergence_chain
    from sulcasym.cli_common import json_safe
    from sulcasym.sweep import simulate_task

    c = load_cached_constants()
    os.makedirs(store, exist_ok=True)
    for spec, name in items:
        path = os.path.join(store, name)
        if os.path.exists(path):
            continue
        t0 = time.perf_counter()
        try:
            rec = simulate_task(spec, c)
        except ConvergenceError as exc:  # keep the diagnosis of a long run beside the store
            write_text_atomic(path + ".failed.json", json.dumps(
                {"spec": json_safe(vars(spec)), "error": str(exc), "seconds": time.perf_counter() - t0,
                 "convergence": convergence_chain(exc)}))
            raise
        rec["task_seconds"] = time.perf_counter() - t0
        rec.update(extra or {})
        write_text_atomic(path, json.dumps(json_safe(rec)))
        print(f"{spec.support} L={spec.L:g}: {rec['task_seconds']:.0f} s, {rec['n_dofs']} dofs, alpha_fe_energy "
              f"{rec['alpha_fe_energy']:.4f} (theory {rec['alpha_theory']:.4f})", flush=True)


def store_script_args(doc: str, default_store: str, what: str, run_missing, argv=None):
    """The command line shared by the scripts that add branches to the pooled fit:
    ``[--sweep-store DIR] [--store DIR] [--run]``; runs ``run_missing(store)`` with ``--run``.
    Returns ``(args, inner constants)``."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--sweep-store", default="runs/sweep-fig1c/results",
                   help="the Fig. 1c sweep's store (docs/sweep.md): the default-mesh branches")
    p.add_argument("--store", default=default_store, help=f"where the {what} branch records are kept")
    p.add_argument("--run", action="store_true", help=f"compute the missing {what} branches first")
    args = p.parse_args(argv)
    if args.run:
        run_missing(args.store)
    return args, load_cached_constants()


def launch(missing, outdir):
    exe = os.path.join(os.path.dirname(sys.executable), "sulcasym")
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    for sup, L, faces, quick in missing:
        name = f"{sup}_L{L:g}_{faces}_{'quick' if quick else 'full'}"
        cmd = [exe, "simulate", "--support", sup, "--L", str(L), "--faces", faces, "--json",
               "--out", os.path.join(outdir, name)] + (["--quick"] if quick else [])
        print("running", " ".join(cmd), flush=True)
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


def record_fan(rec: dict) -> str:
    """The top crease's fan of a stored record: ``"unit"`` (the isosceles fan with legs 1,
    :attr:`inner.slab.mesh.SlabMeshSpec.unit_fan`: the same mesh about the tip for every such
    cell), else ``"L=..."`` (a fan of the cell's own)."""
    return "unit" if record_mesh(rec).unit_fan else f"L={float(rec['L']):g}"


# TIP_WINDOWS' powers are of h; the pooled fit's extra powers multiply h^2/(2 alpha)
POOL_WINDOWS = tuple((w, tuple(k - 2 for k in ks)) for w, ks in TIP_WINDOWS)


def mesh_signature(m) -> tuple:
    """``(n_seg, r_min, aspect)`` of a :class:`inner.slab.mesh.SlabMeshSpec`: what the tip mesh
    of a unit-fan cell depends on (the tip-threshold family)."""
    return (m.n_seg, float(m.r_min), float(m.aspect))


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


def unit_fan_branches(runs, constants, quick=False, mesh=None):
    """The one-face supported branches whose top crease sits in the unit fan of the mesh ``mesh``
    (default: the ``quick`` or full default): ``(mesh signature, keys, theories, branches)``,
    each branch ``(h, eps0, alpha, kappa_E)`` as :func:`sulcasym.finite_depth.fit_common_offset`
    takes it."""
    from inner.slab.simulation import SimulationSpec

    want = mesh_signature(mesh if mesh is not None else SimulationSpec(quick=quick).fine_mesh())
    keys = sorted(k for k in runs if k[3] == quick and k[2] == "one" and record_fan(runs[k]) == "unit"
                  and k[0] in ("sliding", "bonded") and mesh_signature(record_mesh(runs[k])) == want)
    if len(keys) < 2:
        raise ValueError(f"fewer than two branches on the tip mesh {want}")
    ths = [next_order(k[1], k[0], k[2], constants) for k in keys]
    br = []
    for k, th in zip(keys, ths):
        h, _, eps0, _ = arrays(runs[k])
        br.append((h, eps0, th.alpha, th.kappa_energy_route))
    return want, keys, ths, br


def b_parts(ths) -> list:
    """``(kappa_depth_E, Mq)`` per theory: what :func:`fit_common_offset` needs for one ``b``."""
    return [(th.kappa_depth / 2, th.quadrupole_strain) for th in ths]


def pooled_fitter(br, eps_c: float, kind: str, parts):
    """``fit(window, n_extra)`` for :func:`resolved_fits`: :func:`fit_common_offset` of ``br``
    with ``n_extra`` powers beyond the cubic."""
    return lambda w, n: fit_common_offset(br, eps_c, w, tuple(range(2, 2 + n)), kind, b_parts=parts)


def resolved_table(keys, ths, br, eps_c: float) -> dict:
    """The resolved fits (:func:`sulcasym.finite_depth.resolved_fits`) of branches that share
    one ``eps_c`` offset (a single branch: its own offset): per case ``alpha_fe`` with the cubic
    held at the theory's and free, ``kappa_E`` free and the held fits' first extra coefficient
    ``h4_held`` (of ``h**2`` relative to ``h**2/(2 alpha)``), all as ``[median, min, max]`` over
    the windows, and the worst residuals for ``h <= 0.05`` (two-term, leading order, two-term
    with the depth relation resummed) with the median offset removed; with several branches
    also one common ``b`` per window."""
    kinds = {"held": "theory", "free": "free"}
    parts = b_parts(ths)
    if len(br) > 1:
        kinds["b"] = "b"
    res = {name: resolved_fits(pooled_fitter(br, eps_c, kind, parts)) for name, kind in kinds.items()}
    if not res["held"] or not res["free"]:
        raise ValueError("too few branch points for the resolved fits")
    stat = lambda v: [float(np.median(v)), float(np.min(v)), float(np.max(v))]
    offset = float(np.median([r["fit"]["offset"] for r in res["held"]]))
    rows = []
    for i, (k, th) in enumerate(zip(keys, ths)):
        h, eps0 = br[i][0], br[i][1]
        m = h <= 0.05
        y = eps0[m] - offset
        rows.append({
            "support": k[0], "L": k[1], "faces": k[2], "quick": k[3], "alpha": th.alpha, "kappa_E": th.kappa_energy_route,
            "alpha_fe_held": stat([r["fit"]["alpha_fe"][i] for r in res["held"]]),
            "alpha_fe_free": stat([r["fit"]["alpha_fe"][i] for r in res["free"]]),
            "kappa_E_fe": stat([r["fit"]["kappa_fe"][i] for r in res["free"]]),
            "h4_held": stat([r["fit"]["extra"][i][0] for r in res["held"] if r["n_extra"] >= 1] or [np.nan]),
            "worst_two_term": float(np.max(np.abs(relative_residuals(h[m], y, eps_c, th.alpha, th.kappa_energy_route)))),
            "worst_leading": float(np.max(np.abs(relative_residuals(h[m], y, eps_c, th.alpha, 0.0)))),
            "worst_resummed": float(np.max(np.abs((y - th.energy_zero_strain(h[m], eps_c, resummed=True))
                                                  / (h[m] ** 2 / abs(th.alpha)))))})
    out = {"rows": rows, "offset": offset, "eps_c": eps_c,
           "fits": {name: [{"window": r["window"], "n_extra": r["n_extra"], "rms": r["fit"]["rms"],
                            "offset": r["fit"]["offset"], **({"b": r["fit"]["b"]} if name == "b" else {})}
                           for r in v] for name, v in res.items()}}
    if "b" in res:
        out["b"] = stat([r["fit"]["b"] for r in res["b"]])
    return out


#: The fit choices of :func:`fit_choice_sensitivity`: ``(label, h_lo, h_his, max_extra,
#: fixed number of extra powers or None for AICc)``.
FIT_CHOICES = (
    ("as reported: AICc, 0-4 extra powers, h_hi 0.04-0.1", 0.003, (0.04, 0.05, 0.08, 0.1), 4, None),
    ("AICc, at most 2 extra powers", 0.003, (0.04, 0.05, 0.08, 0.1), 2, None),
    ("AICc, wide windows h_hi 0.1-0.2", 0.003, (0.1, 0.15, 0.2), 4, None),
    ("AICc, narrow windows h_hi 0.02-0.04", 0.003, (0.02, 0.03, 0.04), 4, None),
    ("AICc, h_lo = 0.006", 0.006, (0.04, 0.05, 0.08, 0.1), 4, None),
    ("exactly 1 extra power", 0.003, (0.04, 0.05, 0.08, 0.1), 1, 1),
    ("exactly 2 extra powers", 0.003, (0.04, 0.05, 0.08, 0.1), 2, 2),
    ("exactly 3 extra powers", 0.003, (0.05, 0.08, 0.1), 3, 3),
)


def fit_choice_sensitivity(keys, ths, br, eps_c: float) -> list:
    """One ``b`` and the held ``alpha_fe / alpha - 1`` (range over cases and windows) for each of
    :data:`FIT_CHOICES`: how much the pooled numbers depend on choices a reader might equally
    make (the residuals share one mesh pattern across branches, so AICc's independent-noise
    assumption is not exact and the choice of powers matters)."""
    parts = b_parts(ths)
    out = []
    for label, h_lo, his, max_extra, fixed in FIT_CHOICES:
        def pick(kind, fixed=fixed):
            f = pooled_fitter(br, eps_c, kind, parts)
            if fixed is None:
                return [r["fit"] for r in resolved_fits(f, his, h_lo, max_extra)]
            got = []
            for hi in his:
                try:
                    got.append(f((h_lo, hi), fixed))
                except ValueError:
                    pass
            return got
        bs, held = [f["b"] for f in pick("b")], pick("theory")
        rel = [a / th.alpha - 1 for f in held for a, th in zip(f["alpha_fe"], ths)]
        out.append({"choice": label, "b": [float(np.median(bs)), float(min(bs)), float(max(bs))] if bs else None,
                    "alpha_held": [float(min(rel)), float(max(rel))] if rel else None})
    return out


def print_sensitivity(title: str, rows: list) -> None:
    print(f"\n{title}")
    print("| fit choice | one b: median (min .. max over windows) | alpha_fe / alpha - 1, cubic held (all cases, windows) |")
    print("|---|---|---|")
    for r in rows:
        b = f"{r['b'][0]:+.2f} ({r['b'][1]:+.2f} .. {r['b'][2]:+.2f})" if r["b"] else "-"
        a = f"{r['alpha_held'][0]:+.2%} .. {r['alpha_held'][1]:+.2%}" if r["alpha_held"] else "-"
        print(f"| {r['choice']} | {b} | {a} |")


def resolved_pool(runs, constants, quick=False, mesh=None, sensitivity=False) -> dict:
    """:func:`resolved_table` of the unit-fan family (:func:`unit_fan_branches`), with its keys."""
    _, keys, ths, br = unit_fan_branches(runs, constants, quick, mesh)
    out = resolved_table(keys, ths, br, constants.eps_c) | {"keys": [list(k) for k in keys]}
    if sensitivity:
        out["sensitivity"] = fit_choice_sensitivity(keys, ths, br, constants.eps_c)
    return out


def own_offset_tables(runs, constants, exclude=()) -> list:
    """:func:`resolved_table` of every branch not in ``exclude``, each with its own offset."""
    out = []
    for k in sorted(runs):
        if k in exclude:
            continue
        try:
            th = next_order(k[1], k[0], k[2], constants)
            h, _, eps0, _ = arrays(runs[k])
            t = resolved_table([k], [th], [(h, eps0, th.alpha, th.kappa_energy_route)], constants.eps_c)
        except (ValueError, ParameterError) as exc:
            print(f"own offset, {k}: {exc}")
            continue
        t["fan"] = record_fan(runs[k])
        out.append(t)
    return out


def print_resolved(title: str, tables: list) -> None:
    """One markdown table of :func:`resolved_table` results (``[median, min, max]`` columns)."""
    def pct(v, a):
        lo, hi = sorted((v[1] / a - 1, v[2] / a - 1))  # a < 0 (subcritical) reverses the order
        return f"{v[0] / a - 1:+.1%} ({lo:+.1%} .. {hi:+.1%})"
    print(f"\n{title}")
    print("| case | offset vs inner eps_c | alpha theory | alpha_fe, cubic held | alpha_fe, cubic free | "
          "kappa_E FE / theory | extra powers | h^4, held | worst two-term / leading / resummed, h <= 0.05 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for t in tables:
        n_extra = "/".join(str(r["n_extra"]) for r in t["fits"]["held"])
        for r in t["rows"]:
            a, kf = r["alpha"], r["kappa_E_fe"]
            print(f"| {r['support']} L={r['L']:g} {r['faces']}{' (quick)' if r['quick'] else ''} | {t['offset']:+.2e} | "
                  f"{a:.4f} | {pct(r['alpha_fe_held'], a)} | {pct(r['alpha_fe_free'], a)} | "
                  f"{kf[0]:.3g} ({kf[1]:.3g} .. {kf[2]:.3g}) / {r['kappa_E']:.3g} | {n_extra} | "
                  f"{r['h4_held'][0]:.3g} ({r['h4_held'][1]:.3g} .. {r['h4_held'][2]:.3g}) | "
                  f"{r['worst_two_term']:.3f} / {r['worst_leading']:.3f} / {r['worst_resummed']:.3f} |")
        if "b" in t:
            fb = t["fits"]["b"]
            print(f"one b for all, per window (h_hi: b, extra powers, rms): "
                  + "; ".join(f"{f['window'][1]:g}: {f['b']:+.2f}, {f['n_extra']}, {f['rms']:.1e}" for f in fb)
                  + f" -> b = {t['b'][0]:+.2f} ({t['b'][1]:+.2f} .. {t['b'][2]:+.2f})")


def common_offset_table(runs, constants, quick=False, window=(0.003, 0.15), powers=(2,), mesh=None):
    """The pooled fits of the one-face supported branches whose tip mesh is the unit fan with
    the mesh ``mesh`` (default: the ``quick`` or full default; the same mesh about the tip, so
    the same discretisation error of ``eps_c``; other fans need other offsets, see
    :func:`smallest_point_offsets`)."""
    want, keys, ths, br = unit_fan_branches(runs, constants, quick, mesh)
    ec = constants.eps_c
    free = fit_common_offset(br, ec, window, powers, "free")
    held = fit_common_offset(br, ec, window, powers, "theory")
    bfit = fit_common_offset(br, ec, window, powers, "b",
                             b_parts=b_parts(ths))
    rows = []
    for i, (k, th) in enumerate(zip(keys, ths)):
        h, eps0 = br[i][0], br[i][1]
        m = h <= 0.05  # the measure: every branch point to h = 0.05, the offset removed
        y = eps0[m] - free["offset"]
        two = relative_residuals(h[m], y, ec, th.alpha, th.kappa_energy_route, "energy")
        one = relative_residuals(h[m], y, ec, th.alpha, 0.0, "energy")
        rows.append({"worst_two_term": float(np.max(np.abs(two))), "worst_leading": float(np.max(np.abs(one))),
                     "support": k[0], "L": k[1], "faces": k[2], "alpha": th.alpha, "kappa_E": th.kappa_energy_route,
                     "alpha_fe_free": free["alpha_fe"][i], "kappa_E_fe": free["kappa_fe"][i],
                     "alpha_fe_held": held["alpha_fe"][i], "rms_free": free["rms_per_branch"][i],
                     "rms_held": held["rms_per_branch"][i], "alpha_fe_b": bfit["alpha_fe"][i],
                     "kappa_E_b": bfit["kappa_fe"][i], "n": free["n_points"][i]})
    return {"quick": quick, "mesh": list(want), "window": list(window), "powers": list(powers), "eps_c": ec, "rows": rows,
            "offset_free": free["offset"], "offset_held": held["offset"], "offset_b": bfit["offset"],
            "rms_free": free["rms"], "rms_held": held["rms"], "rms_b": bfit["rms"], "b": bfit["b"]}


def print_common(t):
    print(f"\nCommon tip offset, {'quick' if t['quick'] else 'full'} meshes (n_seg, r_min, aspect = {tuple(t['mesh'])}), "
          f"h in {t['window']}, extra powers {t['powers']}: offset against the inner eps_c = {t['eps_c']:.8f}: "
          f"{t['offset_free']:+.2e} (cubic free) / {t['offset_held']:+.2e} (held); "
          f"rms {t['rms_free']:.1e} / {t['rms_held']:.1e} / {t['rms_b']:.1e} (one b) of h^2/(2 alpha)")
    print("| case | alpha theory | alpha_fe, cubic free | kappa_E FE / theory | alpha_fe, cubic held | "
          "rms free / held | alpha_fe, one b | kappa_E, one b | worst two-term / leading, h <= 0.05 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in t["rows"]:
        a = r["alpha"]
        print(f"| {r['support']} L={r['L']:g} | {a:.4f} | {r['alpha_fe_free'] / a - 1:+.2%} | "
              f"{r['kappa_E_fe']:.3f} / {r['kappa_E']:.3f} | {r['alpha_fe_held'] / a - 1:+.2%} | "
              f"{r['rms_free']:.1e} / {r['rms_held']:.1e} | {r['alpha_fe_b'] / a - 1:+.2%} | {r['kappa_E_b']:.3f} | "
              f"{r['worst_two_term']:.3f} / {r['worst_leading']:.3f} |")
    print(f"one b for all: b = {t['b']:+.3f}")


def write_tip_thresholds(common, constants, path, argv) -> None:
    """The FE's own threshold per tip mesh, ``eps_c + offset`` of the pooled fits (median over
    the three windows, their range as the spread), written with provenance
    (:mod:`inner.slab.tip_threshold`)."""
    import datetime
    import subprocess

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
        "command": "python benchmarks/next_order_fe.py " + " ".join(argv), "version": __version__,
        "commit": commit, "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "method": "sulcasym.finite_depth.fit_common_offset over the stored energy-route branches of each "
                  "family (cubic free), windows as listed"}}, path)
    print(f"wrote {path}: " + ", ".join(f"{k}: {v['eps_c_fe']:.8f}" for k, v in fams.items()))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="*", default=["runs/sweep-fig1c/results"])
    p.add_argument("--out", default=None, help="write the summary JSON here")
    p.add_argument("--launch", action="store_true", help="run the missing cases first (serially)")
    p.add_argument("--launch-dir", default="runs/nextorder")
    p.add_argument("--write-tip-thresholds", default=None, metavar="FILE",
                   help="write the pooled FE thresholds per tip mesh (inner/data/slab_tip_thresholds.json)")
    args = p.parse_args(argv)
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

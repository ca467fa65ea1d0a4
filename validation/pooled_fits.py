"""Pooled fits of FE branches that share one tip mesh: the common ``eps_c`` offset, resolved fits, their tables.

Scaling: lengths by the slab thickness (``h`` the crease depth), strains nominal; ``alpha``,
``kappa_E`` and ``b`` as in :mod:`sulcasym.theory.next_order`.

The one-face supported cells whose top crease sits in the unit fan (the isosceles fan with
legs 1: ``L = 2`` or ``L/2 > 1.5``, or ``SlabMeshSpec(fan="unit")``) have the same mesh about
the tip, so the same discretisation error of ``eps_c``; their energy-route branches are fitted
jointly with one offset (:func:`sulcasym.fe.fits.fit_common_offset`). A branch with a fan
of its own is fitted with its own offset. Per case the tables give ``alpha_fe`` with the cubic
held at the theory's and free, ``kappa_E`` and, pooled, one quadrupole strength ``b``.
"""

from __future__ import annotations

import numpy as np

from fe_branches import arrays, mesh_signature, record_fan, record_mesh
from outer.errors import ParameterError
from sulcasym.fe.fits import TIP_WINDOWS, fit_common_offset, relative_residuals, resolved_fits
from sulcasym.theory.next_order import next_order

# TIP_WINDOWS' powers are of h; the pooled fit's extra powers multiply h^2/(2 alpha)
POOL_WINDOWS = tuple((w, tuple(k - 2 for k in ks)) for w, ks in TIP_WINDOWS)


def unit_fan_branches(runs, constants, quick=False, mesh=None):
    """The one-face supported branches whose top crease sits in the unit fan of the mesh ``mesh``
    (default: the ``quick`` or full default): ``(mesh signature, keys, theories, branches)``,
    each branch ``(h, eps0, alpha, kappa_E)`` as :func:`sulcasym.fe.fits.fit_common_offset`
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
    """The resolved fits (:func:`sulcasym.fe.fits.resolved_fits`) of branches that share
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
            print("one b for all, per window (h_hi: b, extra powers, rms): "
                  + "; ".join(f"{f['window'][1]:g}: {f['b']:+.2f}, {f['n_extra']}, {f['rms']:.1e}" for f in fb)
                  + f" -> b = {t['b'][0]:+.2f} ({t['b'][1]:+.2f} .. {t['b'][2]:+.2f})")


def common_offset_table(runs, constants, quick=False, window=(0.003, 0.15), powers=(2,), mesh=None):
    """The pooled fits of the one-face supported branches whose tip mesh is the unit fan with
    the mesh ``mesh`` (default: the ``quick`` or full default; the same mesh about the tip, so
    the same discretisation error of ``eps_c``; other fans need other offsets: the
    smallest-point offsets of ``validation/next_order_fe.py``)."""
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

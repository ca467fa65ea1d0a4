"""FE branches at finite depth against the two-term theory of :mod:`sulcasym.next_order`.

Scaling: lengths by the reference slab thickness, strains nominal; ``h`` the FE's tip depth
below ``x_r`` (the gauge of :data:`sulcasym.next_order.DEPTH_GAUGE`).

Notes
-----
Two FE curves per branch, each with its two-term law:

- the branch (``direct``): ``eps = eps_c + h**2/alpha + kappa h**3``;
- the energy route (``energy``): ``eps_0 = eps_c + h**2/(2 alpha) + kappa_E h**3``, ``eps_0``
  the strain at which the depth-controlled crease costs no energy (docs/slab_simulations.md).

Fits (uniform weights in strain, over a window ``h_lo <= h <= h_hi``):

- *cubic*: ``(eps_c, alpha, kappa)`` free -- the FE's own cubic coefficient;
- *constrained*: ``eps_c`` at the inner value and the cubic held at the theory's ``kappa``
  (``kappa_E``), one parameter ``alpha`` (closed-form least squares).

- *common tip offset* (:func:`fit_common_offset`): several branches computed with the same crease
  tip mesh share one discretisation error of ``eps_c`` (the crease's own, local to the tip fan;
  on a geometrically graded fan it does not depend on ``h``); fitting it jointly, instead of an
  ``eps_c`` per branch, separates it from ``alpha`` and the cubic, which a per-branch fit trades
  against each other (docs/next_order.md, "The tip offset").

The spread of a fit is its range over :func:`windows`; the residual of a branch point against
a law is reported in units of the leading term's scale ``h**2/|alpha|`` (the issue's measure).
"""

from __future__ import annotations

import numpy as np

__all__ = ["windows", "cubic_fit", "constrained_alpha", "fit_b", "relative_residuals", "finite_depth_record",
           "simulation_keys", "fit_common_offset", "fit_with_threshold", "tip_mesh_keys", "TIP_WINDOWS"]

ROUTES = ("energy", "direct")
_FACTOR = {"energy": 0.5, "direct": 1.0}  # leading coefficient is FACTOR / alpha


def windows(h_lo: float) -> list[tuple[float, float]]:
    """The fit windows a reader might equally choose: ``h_lo`` or ``2 h_lo`` up to 0.05-0.1."""
    return [(lo, hi) for lo in (h_lo, 2 * h_lo) for hi in (0.05, 0.07, 0.1)]


def _sel(h, window, n_min):
    m = (h >= window[0] * (1 - 1e-9)) & (h <= window[1] * (1 + 1e-9))
    return m if m.sum() >= n_min else None


def cubic_fit(h, y, window, route: str = "energy") -> dict | None:
    """``y = eps_c + F h**2 / alpha + kappa h**3`` by least squares (``None``: < 5 points)."""
    h, y = np.asarray(h, float), np.asarray(y, float)
    m = _sel(h, window, 5)
    if m is None:
        return None
    V = np.column_stack([np.ones(m.sum()), h[m] ** 2, h[m] ** 3])
    c, *_ = np.linalg.lstsq(V, y[m], rcond=None)
    return {"eps_c": float(c[0]), "alpha": float(_FACTOR[route] / c[1]), "kappa": float(c[2]),
            "window": list(window), "n": int(m.sum())}


def constrained_alpha(h, y, eps_c: float, kappa: float, window, route: str = "energy",
                      A_prime: float = 0.0) -> float:
    """``alpha`` of ``y = eps_c + F h**2/alpha + kappa h**3`` with ``eps_c``, ``kappa`` held;
    with ``A_prime`` the right side's ``delta`` is divided by ``1 - F A' h**2`` (the strain
    dependence of the outer problem, :mod:`sulcasym.next_order`)."""
    h, y = np.asarray(h, float), np.asarray(y, float)
    m = _sel(h, window, 2)
    if m is None:
        return float("nan")
    r = (y[m] - eps_c) * (1.0 - _FACTOR[route] * A_prime * h[m] ** 2) - kappa * h[m] ** 3
    c = float(np.sum(h[m] ** 2 * r) / np.sum(h[m] ** 4))
    return _FACTOR[route] / c


def fit_b(h, eps0, theory, eps_c: float, window) -> dict | None:
    """The quadrupole ``b`` (and a threshold offset) that best fit the energy route ``eps_0`` with
    the law ``eps_c + (h**2/(2 alpha) + (kappa_depth/2 + b Mq) h**3) / (1 - A' h**2/2)``;
    residuals weighted by ``|alpha|/h**2`` (the issue's measure). ``None``: < 4 points."""
    h, y = np.asarray(h, float), np.asarray(eps0, float)
    m = _sel(h, window, 4)
    if m is None:
        return None
    h = h[m]
    den = 1.0 - 0.5 * theory.inverse_alpha_strain_derivative * h**2
    base = eps_c + (h**2 / (2 * theory.alpha) + 0.5 * theory.kappa_depth * h**3) / den
    w = abs(theory.alpha) / h**2
    V = np.column_stack([np.ones_like(h), theory.quadrupole_strain * h**3 / den]) * w[:, None]
    c, *_ = np.linalg.lstsq(V, (y[m] - base) * w, rcond=None)
    return {"b": float(c[1]), "eps_c_offset": float(c[0]), "window": list(window), "n": int(m.sum())}


def relative_residuals(h, y, eps_c, alpha, kappa, route: str = "energy") -> np.ndarray:
    """``(y - law) / (h**2/|alpha|)`` for the two-term law (``kappa = 0``: the leading one)."""
    h, y = np.asarray(h, float), np.asarray(y, float)
    law = eps_c + _FACTOR[route] * h**2 / alpha + kappa * h**3
    return (y - law) / (h**2 / abs(alpha))


def finite_depth_record(h, eps, eps0, theory, eps_c: float, h_lo: float, h_check: float = 0.05) -> dict:
    """The finite-depth comparison of one branch (keys merged into ``sulcasym simulate --json``).

    ``theory`` is a :class:`sulcasym.next_order.NextOrderResult`; ``h_lo`` the lower end of the
    default fit window. Values are for the window ``[h_lo, 0.1]``; ``*_spread`` is
    ``[min, max]`` over :func:`windows`. ``worst_residual_*`` is the largest ``|residual|`` (in
    units of ``h**2/|alpha|``) over the points with ``h <= h_check``; ``*_in_window`` over those
    with ``h_lo <= h <= h_check`` (below ``h_lo`` the mesh does not resolve the crease).
    """
    h, curves = np.asarray(h, float), {"energy": np.asarray(eps0, float), "direct": np.asarray(eps, float)}
    kap = {"energy": theory.kappa_energy_route, "direct": theory.kappa}
    out = {"kappa_theory": theory.kappa, "kappa_energy_route_theory": theory.kappa_energy_route,
           "kappa_theory_depth": theory.kappa_depth, "kappa_theory_quadrupole": theory.kappa_quadrupole,
           "b_theory": theory.b, "reduced_energy_next_order_theory": theory.reduced_energy_coefficient,
           "far_surface_shift_theory": theory.far_surface_shift_coefficient, "depth_gauge": theory.gauge}
    main = (h_lo, 0.1)
    for route in ROUTES:
        y, tag = curves[route], "" if route == "direct" else "_energy"
        fits = [f for f in (cubic_fit(h, y, w, route) for w in windows(h_lo)) if f]
        f0 = cubic_fit(h, y, main, route)
        out[f"kappa_fe{tag}"] = f0["kappa"] if f0 else float("nan")
        out[f"kappa_fe{tag}_spread"] = ([min(f["kappa"] for f in fits), max(f["kappa"] for f in fits)]
                                        if fits else [float("nan")] * 2)
        ac = [constrained_alpha(h, y, eps_c, kap[route], w, route) for w in windows(h_lo)]
        ac = [a for a in ac if np.isfinite(a)]
        out[f"alpha_fe_constrained{tag}"] = constrained_alpha(h, y, eps_c, kap[route], main, route)
        out[f"alpha_fe_constrained{tag}_spread"] = [min(ac), max(ac)] if ac else [float("nan")] * 2
        out[f"alpha_fe_constrained{tag}_strain_dependent"] = constrained_alpha(
            h, y, eps_c, kap[route], main, route, theory.inverse_alpha_strain_derivative)
        for where, m in (("", h <= h_check), ("_in_window", (h >= h_lo * (1 - 1e-9)) & (h <= h_check))):
            for name, k in (("two_term", kap[route]), ("leading", 0.0)):
                r = relative_residuals(h[m], y[m], eps_c, theory.alpha, k, route)
                out[f"worst_residual_{name}{tag}{where}"] = float(np.max(np.abs(r))) if r.size else float("nan")
    out["residual_h_max"] = h_check
    return out


#: The windows (``h`` range, extra powers beyond the cubic) of the pooled and tip-mesh fits;
#: the second is the one reported, the three give the spread.
TIP_WINDOWS = (((0.003, 0.1), ()), ((0.003, 0.15), (4,)), ((0.003, 0.2), (4, 5)))


def fit_with_threshold(h, eps0, eps_c_fe: float, window, powers=()) -> dict | None:
    """Energy route with the threshold held at ``eps_c_fe``: ``eps0 - eps_c_fe = h**2/(2 alpha)
    + kappa_E h**3 + sum_k c_k h**k`` (``k`` in ``powers``) over the window, least squares
    relative to ``h**2`` (the weighting of :func:`fit_common_offset`: on the same points and
    with its offset this gives its per-branch values); ``None`` with fewer than ``3 +
    len(powers)`` points."""
    h, y = np.asarray(h, float), np.asarray(eps0, float) - eps_c_fe
    m = (h >= window[0]) & (h <= window[1])
    if m.sum() < 3 + len(powers):
        return None
    hm = h[m]
    X = np.column_stack([np.ones(hm.size), hm] + [hm ** (k - 2) for k in powers])
    c, *_ = np.linalg.lstsq(X, y[m] / hm**2, rcond=None)
    return {"alpha": float(0.5 / c[0]), "kappa": float(c[1]), "n": int(m.sum())}


def tip_mesh_keys(spec, h, eps0, path=None) -> dict:
    """One run's energy route with the threshold held at the FE's own value for its tip mesh
    (:mod:`inner.slab.tip_threshold`, pooled over the stored branches of the family): keys
    ``tip_mesh_family``, ``eps_c_fe_tip_mesh``, ``alpha_fe_energy_tip_mesh`` and
    ``kappa_fe_energy_tip_mesh`` (window ``TIP_WINDOWS[1]``) with ``*_spread`` over
    :data:`TIP_WINDOWS`, and ``tip_mesh_note`` (empty, or why there is no such fit)."""
    from inner.slab.tip_threshold import lookup

    entry, note = lookup(spec, path)
    nan2 = [float("nan")] * 2
    out = {"tip_mesh_family": entry["family"] if entry else None, "eps_c_fe_tip_mesh": float("nan"),
           "alpha_fe_energy_tip_mesh": float("nan"), "alpha_fe_energy_tip_mesh_spread": nan2,
           "kappa_fe_energy_tip_mesh": float("nan"), "kappa_fe_energy_tip_mesh_spread": nan2, "tip_mesh_note": note}
    if entry is None:
        return out
    fits = [fit_with_threshold(h, eps0, entry["eps_c_fe"], w, p) for w, p in TIP_WINDOWS]
    if any(f is None for f in fits):
        return out | {"tip_mesh_note": "too few branch points in the tip-mesh fit windows"}
    return out | {"eps_c_fe_tip_mesh": entry["eps_c_fe"], "alpha_fe_energy_tip_mesh": fits[1]["alpha"],
                  "alpha_fe_energy_tip_mesh_spread": [min(f["alpha"] for f in fits), max(f["alpha"] for f in fits)],
                  "kappa_fe_energy_tip_mesh": fits[1]["kappa"],
                  "kappa_fe_energy_tip_mesh_spread": [min(f["kappa"] for f in fits), max(f["kappa"] for f in fits)]}


def simulation_keys(spec, constants, h, eps, eps0) -> dict:
    """:func:`finite_depth_record` for a :class:`inner.slab.simulation.SimulationSpec` (its default fit
    window's lower end); ``{"finite_depth_note": why}`` if the theory refuses the pattern."""
    from outer.errors import ParameterError

    from .next_order import next_order

    tip = tip_mesh_keys(spec, h, eps0)
    try:
        theory = next_order(spec.L, spec.support, spec.faces, constants)
    except ParameterError as exc:
        return {"finite_depth_note": str(exc)} | tip
    return finite_depth_record(h, eps, eps0, theory, constants.eps_c, spec.fit_range[0]) | {
        "finite_depth_note": ""} | tip


def fit_common_offset(branches, eps_c: float, window, powers=(2,), kappa="free", b_parts=None) -> dict:
    """Joint least-squares fit of energy-route branches sharing one ``eps_c`` offset ``Delta``.

    Each branch ``j`` is ``(h, eps0, alpha_j, kappa_E_j)`` (the theory's ``alpha`` and
    ``kappa_E``); its model, in units of the leading term ``s_j = h**2/(2 alpha_j)``, is

        (eps0 - eps_c - s_j) / s_j = Delta / s_j + r0_j + r1_j h + sum_k c_jk h**k  (k in powers)

    so ``alpha_fe,j = alpha_j / (1 + r0_j)`` and ``kappa_E,fe,j = r1_j / (2 alpha_j)``. With
    ``kappa="theory"`` the cubic is held at ``kappa_E_j`` (``r1_j = 2 alpha_j kappa_E_j``); with
    ``kappa="b"`` it is ``kappa_depth_E,j + b Mq_j`` with one ``b`` common to all branches
    (``b_parts[j] = (kappa_depth_E_j, Mq_j)``). Points with ``window[0] <= h <= window[1]``.

    Returns ``offset``, the overall relative rms residual ``rms`` (units of ``s_j``), and per
    branch ``alpha_fe``, ``kappa_fe``, ``rms_per_branch`` and ``n_points``; and ``b`` (with
    ``kappa="b"``).
    """
    if kappa not in ("free", "theory", "b"):
        raise ValueError("kappa must be 'free', 'theory' or 'b'")
    lo, hi = window
    cols_per = 1 + (kappa == "free") + len(powers)
    ys, blocks = [], []
    for j, (h, e0, al, kE) in enumerate(branches):
        h, e0 = np.asarray(h, float), np.asarray(e0, float)
        m = (h >= lo) & (h <= hi)
        hm, s2 = h[m], h[m] ** 2 / (2 * al)
        y = (e0[m] - eps_c - s2) / s2
        if kappa == "theory":
            y = y - 2 * al * kE * hm
        elif kappa == "b":
            y = y - 2 * al * b_parts[j][0] * hm
        blocks.append((hm, s2, al))
        ys.append(y)
    n, k = sum(len(y) for y in ys), len(blocks)
    n_par = 1 + k * cols_per + (kappa == "b")
    if n <= n_par:
        raise ValueError(f"{n} points cannot fix {n_par} parameters")
    X = np.zeros((n, n_par))
    i = 0
    for j, (hm, s2, al) in enumerate(blocks):
        sl = slice(i, i + hm.size)
        X[sl, 0] = 1.0 / s2
        c0 = 1 + j * cols_per
        X[sl, c0] = 1.0
        nxt = c0 + 1
        if kappa == "free":
            X[sl, nxt] = hm
            nxt += 1
        for q, pw in enumerate(powers):
            X[sl, nxt + q] = hm**pw
        if kappa == "b":
            X[sl, -1] = 2 * al * b_parts[j][1] * hm
        i += hm.size
    Y = np.concatenate(ys)
    c, *_ = np.linalg.lstsq(X, Y, rcond=None)
    res = X @ c - Y
    out = {"offset": float(c[0]), "rms": float(np.sqrt(np.mean(res**2))), "alpha_fe": [], "kappa_fe": [],
           "rms_per_branch": [], "n_points": []}
    i = 0
    for j, (hm, s2, al) in enumerate(blocks):
        c0 = 1 + j * cols_per
        r0 = c[c0]
        if kappa == "free":
            r1 = c[c0 + 1]
        elif kappa == "theory":
            r1 = 2 * al * branches[j][3]
        else:
            r1 = 2 * al * (b_parts[j][0] + c[-1] * b_parts[j][1])
        out["alpha_fe"].append(float(al / (1 + r0)))
        out["kappa_fe"].append(float(r1 / (2 * al)))
        out["rms_per_branch"].append(float(np.sqrt(np.mean(res[i:i + hm.size] ** 2))))
        out["n_points"].append(int(hm.size))
        i += hm.size
    if kappa == "b":
        out["b"] = float(c[-1])
    return out

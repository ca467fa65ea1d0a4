"""FE branches at finite depth against the two-term theory of :mod:`sulcasym.theory.next_order`.

Scaling: lengths by the reference slab thickness, strains nominal; ``h`` the FE's tip depth
below ``x_r`` (the gauge of :data:`sulcasym.theory.next_order.DEPTH_GAUGE`).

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

- *resolved* (:func:`resolved_fits`): the fits above leave out the ``h**4, h**5, ...`` terms,
  which at ``h ~ 0.03-0.1`` are as large as the cubic (the FE's residuals say so: with them
  left out the rms is 3-30 times the point-to-point scatter of the branch). Left out, they are
  folded into the fitted cubic and bias it and ``alpha``. So for each window ``[h_lo, h_hi]``
  the number of free extra powers is chosen by the corrected Akaike criterion (:func:`aicc`):
  enough to resolve the higher-order terms instead of absorbing them into the cubic, no more
  than the points support. The spread is over the windows.
- *common tip offset* (:func:`fit_common_offset`): several branches computed with the same crease
  tip mesh share one discretisation error of ``eps_c`` (the crease's own, local to the tip fan;
  on a geometrically graded fan it does not depend on ``h``); fitting it jointly, instead of an
  ``eps_c`` per branch, separates it from ``alpha`` and the cubic, which a per-branch fit trades
  against each other (docs/next_order.md, "The tip offset").
- *branch differences* (:func:`shared_depth_difference`, :func:`difference_fit`): two branches
  on the same tip mesh, traced through the same depths, differ at each depth by the difference
  of their laws alone; the tip's ``eps_c`` error cancels to the extent that it is the same in
  both cells, so no offset is fitted (a free constant checks it; on the FE's branches it is
  below 6e-8, but 2e-7 .. 6e-7 for some pairs: docs/next_order.md, "Both faces against one
  face"). This isolates what the two patterns do
  differently (the other face's creases, for one face against both faces of the same slab)
  from everything they share.

The spread of a fit is its range over :func:`windows`; the residual of a branch point against
a law is reported in units of the leading term's scale ``h**2/|alpha|`` (the issue's measure).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["windows", "cubic_fit", "constrained_alpha", "fit_b", "relative_residuals", "finite_depth_record",
           "simulation_keys", "fit_common_offset", "fit_with_threshold", "tip_mesh_keys", "TIP_WINDOWS",
           "resolved_fits", "RESOLVED_H_HI", "shared_depth_difference", "difference_fit"]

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
    dependence of the outer problem, :mod:`sulcasym.theory.next_order`)."""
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

    ``theory`` is a :class:`sulcasym.theory.next_order.NextOrderResult`; ``h_lo`` the lower end of the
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


#: The windows (``h`` range, extra powers beyond the cubic) of the pooled fits that fix the
#: stored tip thresholds (:mod:`inner.slab.tip_threshold`); the offset they give agrees with
#: that of :func:`resolved_fits` to 2e-8 (full meshes) and 7e-8 (quick; docs/next_order.md).
TIP_WINDOWS = (((0.003, 0.1), ()), ((0.003, 0.15), (4,)), ((0.003, 0.2), (4, 5)))


#: Upper ends of the windows of :func:`resolved_fits` (lower end 0.003: below it the FE's
#: branches have no points).
RESOLVED_H_HI = (0.04, 0.05, 0.08, 0.1)


def aicc(fit: dict) -> float:
    """The corrected Akaike criterion of a least-squares fit with ``n`` points, ``n_par``
    parameters and residual ``rms``: ``n ln(rms**2) + 2 k + 2 k (k + 1) / (n - k - 1)``."""
    n, k = fit["n"], fit["n_par"]
    if n - k - 1 <= 0:
        return float("inf")
    if fit["rms"] <= 0:  # an exact fit: no log; :func:`resolved_fits` skips it (not finite)
        return float("-inf")
    return n * math.log(fit["rms"] ** 2) + 2 * k + 2 * k * (k + 1) / (n - k - 1)


def resolved_fits(fit, h_his=RESOLVED_H_HI, h_lo: float = 0.003, max_extra: int = 4) -> list:
    """For each window ``[h_lo, h_hi]``, the fit whose number of extra powers (``0 ..
    max_extra``) has the smallest :func:`aicc`: enough terms to resolve the higher orders, no
    more than the points support.

    ``fit(window, n_extra)`` returns a dict with ``rms``, ``n`` and ``n_par`` (or ``None`` or
    raises ``ValueError`` when there are too few points). Returns ``[{"window", "n_extra",
    "fit"}]`` for the windows where at least one fit exists (module notes).
    """
    out = []
    for hi in h_his:
        tried = []
        for n in range(max_extra + 1):
            try:
                f = fit((h_lo, hi), n)
            except ValueError:
                f = None
            score = aicc(f) if f is not None else float("nan")
            if np.isfinite(score):
                tried.append((score, n, f))
        if tried:
            _, n, f = min(tried, key=lambda t: t[0])
            out.append({"window": [h_lo, hi], "n_extra": n, "fit": f})
    return out


def fit_with_threshold(h, eps0, eps_c_fe: float, window, powers=(), kappa: float | None = None) -> dict | None:
    """Energy route with the threshold held at ``eps_c_fe``: ``eps0 - eps_c_fe = h**2/(2 alpha)
    + kappa_E h**3 + sum_k c_k h**k`` (``k`` in ``powers``) over the window, least squares
    relative to ``h**2`` (the weighting of :func:`fit_common_offset`: on the same points and
    with its offset this gives its per-branch values); ``kappa`` given: the cubic held at it.
    Also ``rms`` (units of ``h**2/(2 alpha)``), ``n`` and ``n_par`` (for :func:`aicc`). ``None``
    with fewer than ``3 + len(powers)`` points."""
    h, y = np.asarray(h, float), np.asarray(eps0, float) - eps_c_fe
    m = (h >= window[0]) & (h <= window[1])
    if m.sum() < 3 + len(powers):
        return None
    hm = h[m]
    Y = y[m] / hm**2 - (0.0 if kappa is None else kappa * hm)
    X = np.column_stack([np.ones(hm.size)] + ([hm] if kappa is None else []) + [hm ** (k - 2) for k in powers])
    c, *_ = np.linalg.lstsq(X, Y, rcond=None)
    rms = float(np.sqrt(np.mean((X @ c - Y) ** 2)) / abs(c[0]))  # units of h^2/(2 alpha)
    return {"alpha": float(0.5 / c[0]), "kappa": float(c[1]) if kappa is None else float(kappa), "n": int(m.sum()),
            "rms": rms, "n_par": X.shape[1]}


def _resolved_stats(fits: list, key: str) -> tuple[float, list]:
    """Median and ``[min, max]`` of ``fit[key]`` over :func:`resolved_fits` results."""
    v = [f["fit"][key] for f in fits]
    return (float(np.median(v)), [float(min(v)), float(max(v))]) if v else (float("nan"), [float("nan")] * 2)


def tip_mesh_keys(spec, h, eps0, path=None, kappa_theory: float | None = None) -> dict:
    """One run's energy route with the threshold held at the FE's own value for its tip mesh
    (:mod:`inner.slab.tip_threshold`, pooled over the stored branches of the family), by the
    resolved fits (:func:`resolved_fits`: extra powers by AICc, median over the windows
    :data:`RESOLVED_H_HI`, ``*_spread`` their range): keys ``tip_mesh_family``,
    ``eps_c_fe_tip_mesh``, ``alpha_fe_energy_tip_mesh`` and ``kappa_fe_energy_tip_mesh`` (cubic
    free); with ``kappa_theory`` also ``alpha_fe_constrained_energy_tip_mesh`` (cubic held at
    the theory's ``kappa_E``); and ``tip_mesh_note`` (empty, or why there is no such fit)."""
    from inner.slab.tip_threshold import lookup

    entry, note = lookup(spec, path)
    nan2 = [float("nan")] * 2
    out = {"tip_mesh_family": entry["family"] if entry else None, "eps_c_fe_tip_mesh": float("nan"),
           "alpha_fe_energy_tip_mesh": float("nan"), "alpha_fe_energy_tip_mesh_spread": nan2,
           "kappa_fe_energy_tip_mesh": float("nan"), "kappa_fe_energy_tip_mesh_spread": nan2,
           "alpha_fe_constrained_energy_tip_mesh": float("nan"),
           "alpha_fe_constrained_energy_tip_mesh_spread": nan2, "tip_mesh_note": note}
    if entry is None:
        return out
    thr = entry["eps_c_fe"]
    fits = lambda kappa: resolved_fits(lambda w, n: fit_with_threshold(h, eps0, thr, w, tuple(range(4, 4 + n)), kappa))
    free = fits(None)
    if not free:
        return out | {"tip_mesh_note": "too few branch points in the tip-mesh fit windows"}
    out = out | {"eps_c_fe_tip_mesh": thr}
    (out["alpha_fe_energy_tip_mesh"], out["alpha_fe_energy_tip_mesh_spread"]) = _resolved_stats(free, "alpha")
    (out["kappa_fe_energy_tip_mesh"], out["kappa_fe_energy_tip_mesh_spread"]) = _resolved_stats(free, "kappa")
    if kappa_theory is not None and np.isfinite(kappa_theory):
        held = fits(kappa_theory)
        (out["alpha_fe_constrained_energy_tip_mesh"],
         out["alpha_fe_constrained_energy_tip_mesh_spread"]) = _resolved_stats(held, "alpha")
    return out


def simulation_keys(spec, constants, h, eps, eps0) -> dict:
    """:func:`finite_depth_record` for a :class:`inner.slab.simulation.SimulationSpec` (its default fit
    window's lower end) and :func:`tip_mesh_keys`; ``{"finite_depth_note": why}`` if the theory
    refuses the pattern."""
    from outer.errors import ParameterError

    from ..theory.next_order import next_order
    from .spec import spec_problem

    p = spec_problem(spec)
    try:
        theory = next_order(spec.L, p.support, p.faces, constants, loading=p.loading)
    except ParameterError as exc:
        return {"finite_depth_note": str(exc)} | tip_mesh_keys(spec, h, eps0)
    return finite_depth_record(h, eps, eps0, theory, constants.eps_c, spec.fit_range[0]) | {
        "finite_depth_note": ""} | tip_mesh_keys(spec, h, eps0, kappa_theory=theory.kappa_energy_route)


def fit_common_offset(branches, eps_c: float, window, powers=(2,), kappa="free", b_parts=None) -> dict:
    """Joint least-squares fit of energy-route branches sharing one ``eps_c`` offset ``Delta``.

    Each branch ``j`` is ``(h, eps0, alpha_j, kappa_E_j)`` (the theory's ``alpha`` and
    ``kappa_E``); its model, in units of the leading term ``s_j = h**2/(2 alpha_j)``, is

        (eps0 - eps_c - s_j) / s_j = Delta / s_j + r0_j + r1_j h + sum_k c_jk h**k  (k in powers)

    so ``alpha_fe,j = alpha_j / (1 + r0_j)`` and ``kappa_E,fe,j = r1_j / (2 alpha_j)``. With
    ``kappa="theory"`` the cubic is held at ``kappa_E_j`` (``r1_j = 2 alpha_j kappa_E_j``); with
    ``kappa="b"`` it is ``kappa_depth_E,j + b Mq_j`` with one ``b`` common to all branches
    (``b_parts[j] = (kappa_depth_E_j, Mq_j)``). Points with ``window[0] <= h <= window[1]``.

    Returns ``offset``, the overall relative rms residual ``rms`` (units of ``s_j``), ``n`` and
    ``n_par``, and per branch ``alpha_fe``, ``kappa_fe``, ``rms_per_branch``, ``n_points`` and
    ``extra`` (the ``c_jk``); and ``b`` (with ``kappa="b"``).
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
    thin = [j for j, (hm, _, _) in enumerate(blocks) if hm.size < cols_per + 2]
    if thin:
        raise ValueError(f"branches {thin} have fewer than {cols_per + 2} points in {window} for {cols_per} "
                         "parameters each")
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
           "rms_per_branch": [], "n_points": [], "extra": [], "n": int(n), "n_par": int(n_par)}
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
        first = c0 + 1 + (kappa == "free")
        out["extra"].append([float(v) for v in c[first:first + len(powers)]])
        out["alpha_fe"].append(float(al / (1 + r0)))
        out["kappa_fe"].append(float(r1 / (2 * al)))
        out["rms_per_branch"].append(float(np.sqrt(np.mean(res[i:i + hm.size] ** 2))))
        out["n_points"].append(int(hm.size))
        i += hm.size
    if kappa == "b":
        out["b"] = float(c[-1])
    return out


def shared_depth_difference(h_a, y_a, h_b, y_b, rtol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """``(h, y_a - y_b)`` at the depths both branches visited (to ``rtol``): the continuation's
    depth grid is the same for branches of one mesh family, so most points pair up. Raises
    ``ValueError`` if fewer than four do."""
    h_a, y_a, h_b, y_b = (np.asarray(v, float) for v in (h_a, y_a, h_b, y_b))
    if h_b.size == 0:
        raise ValueError("the second branch has no points")
    j = np.abs(h_a[:, None] - h_b[None, :]).argmin(axis=1)
    m = np.abs(h_b[j] - h_a) <= rtol * np.abs(h_a)
    if m.sum() < 4:
        raise ValueError(f"only {int(m.sum())} depths are shared by the two branches (need 4)")
    return h_a[m], y_a[m] - y_b[j[m]]


def difference_fit(h, d, window, n_extra: int = 0, constant: bool = False) -> dict | None:
    """``d = D h**2 + K h**3 + sum_k c_k h**(4 + k)`` (``k < n_extra``) over the window, no
    constant (:func:`shared_depth_difference` of two branches on one tip mesh: the tip's
    ``eps_c`` error cancels), least squares relative to ``h**2``; ``constant=True`` adds one
    (``offset``), to check that it does cancel. For energy routes ``D`` is the difference of
    ``1/(2 alpha)`` and ``K`` that of ``kappa_E``. Returns ``D``, ``K``, ``extra``, ``offset``,
    ``rms`` (of ``d/h**2``), ``n`` and ``n_par`` (for :func:`aicc`), or ``None`` with fewer
    than ``n_par + 2`` points."""
    h, d = np.asarray(h, float), np.asarray(d, float)
    m = (h >= window[0]) & (h <= window[1])
    n_par = 2 + n_extra + constant
    if m.sum() < n_par + 2:
        return None
    hm = h[m]
    X = np.column_stack(([hm**-2.0] if constant else []) + [hm**k for k in range(2 + n_extra)])
    Y = d[m] / hm**2
    c, *_ = np.linalg.lstsq(X, Y, rcond=None)
    off, c = (float(c[0]), c[1:]) if constant else (0.0, c)
    return {"D": float(c[0]), "K": float(c[1]), "extra": [float(v) for v in c[2:]], "offset": off,
            "rms": float(np.sqrt(np.mean((X @ np.r_[[off] if constant else [], c] - Y) ** 2))),
            "n": int(m.sum()), "n_par": n_par}

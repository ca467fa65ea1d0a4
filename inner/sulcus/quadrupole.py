"""The quadrupole strength ``b`` of the isolated sulcus: reciprocity on growing annuli,
extrapolated in the annulus radius.

Scaling: inner units (lengths by the tip depth ``h``); computational unit = domain radius.

Notes
-----
The reciprocity integral with ``F_2`` (:func:`inner.sulcus.multipole.reciprocity_coefficients`) picks
out the ``r^-2`` coefficient of a *linear* field exactly. The sulcus' far field is not linear:
the dipole's own stress, quadratic in ``a``, acts as a body force ``~ a^2 r^-5`` whose pairing
with ``F_2 ~ r^2`` contributes ``~ a^2 / rho`` to the integral over an annulus at radius
``rho`` (and the ``a b`` cross term ``~ 1 / rho^2``). On annuli ``[rho, 4 rho]`` this is the
whole drift of ``b`` with ``rho`` (measured in ``docs/inner_method.md``, "The quadrupole b").
So

    b(rho) = b + C / rho + D / rho^2,

fitted over the annuli that fit well inside the domain (``4 rho <= 0.3 R/h``, so that domains
``R/h >= 500`` are needed), gives ``b``. Two post-processing corrections are applied first:
the quadrature leak of the dipole into the ``F_2`` integral on this mesh (measured by
evaluating the integral on the exact ``F_-1`` field interpolated onto the mesh, no solve;
it is a few 0.01 per unit ``a`` at ``rho >= 32`` and changes sign with the ring positions),
and the effective-depth normalisation ``(h_eff / h)^-3`` of :mod:`inner.sulcus.domain_correction`
(0.3% at ``R/h >= 500``). The value is the median over fit choices (``rho_min`` 4, 6, 8; all
annuli or the largest dropped; with and without ``D``), the uncertainty their range.
A least-squares fit of the annulus (the paper's route, presumably) has no plateau in ``rho``
(``docs/inner_method.md``), because the nonlinear ``r^-3`` field is not among its columns.
"""

from __future__ import annotations

import numpy as np

from outer.errors import ParameterError
from outer.halfspace import homogeneous_solution

from .multipole import reciprocity_coefficients
from .domain import SulcusDomain, SulcusState

__all__ = ["ANNULUS_RADII", "dipole_state", "quadrupole_by_annulus", "extrapolate_quadrupole"]

ANNULUS_RADII = (3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0)


def dipole_state(dom: SulcusDomain, h: float, eps: float, amplitude: float = 1e-5) -> SulcusState:
    """The exact half-space dipole field ``amplitude * h * F_-1(Y)`` (inner units) added to the
    homogeneous state: nodal displacements and element ``L2``-projected pressures, no solve.
    Points with ``|Y| < 1/2`` (never inside an annulus) are given the field at ``(0, -1/2)``."""
    s = dom.space
    z = dom.reference_field(eps)
    Y = s.node_x / h
    Y[:, np.hypot(*Y) < 0.5] = np.array([[0.0], [-0.5]])
    z[: s.n_u] += (amplitude * h * homogeneous_solution(-1, Y, eps).u).T.ravel()
    Yq = s.xq / h
    bad = np.hypot(*Yq) < 0.5
    Yq[0][bad], Yq[1][bad] = 0.0, -0.5
    q = amplitude * homogeneous_solution(-1, Yq, eps).q
    M = np.einsum("ekq,elq,eq->ekl", s.psi, s.psi, s.dx)
    f = np.einsum("ekq,eq,eq->ek", s.psi, q, s.dx)
    z[s.p_dofs] += np.linalg.solve(M, f[..., None])[..., 0]
    z[1] = -h
    return SulcusState(z, eps, np.zeros(dom.contact_nodes.size, bool))


def quadrupole_by_annulus(dom: SulcusDomain, st: SulcusState, depth_ratio: float,
                          radii=ANNULUS_RADII, reach: float = 0.3) -> list[dict]:
    """Reciprocity ``a, b`` on ``[rho, 4 rho]`` for the radii with ``4 rho <= reach R/h``,
    with ``b_corrected = (b - a * leak) / depth_ratio**3`` (module notes)."""
    h, R = st.h, dom.spec.R
    amp = 1e-5
    probe = dipole_state(dom, h, st.eps, amp)
    rows = []
    for rho in radii:
        if 4 * rho > reach * R / h:
            continue
        rc = reciprocity_coefficients(dom, st, rho, 4 * rho)
        leak = reciprocity_coefficients(dom, probe, rho, 4 * rho)["b"] / amp
        rows.append({"rho": float(rho), "a": rc["a"], "b": rc["b"], "dipole_leak": float(leak),
                     "b_corrected": float((rc["b"] - rc["a"] * leak) / depth_ratio**3)})
    return rows


def _fit(rho, b, with_d: bool):
    cols = [np.ones_like(rho), 1 / rho] + ([1 / rho**2] if with_d else [])
    V = np.column_stack(cols)
    if len(rho) <= V.shape[1]:
        return None
    c, *_ = np.linalg.lstsq(V, b, rcond=None)
    return float(c[0]), float(c[1])


def extrapolate_quadrupole(rows: list[dict], rho_mins=(4.0, 6.0, 8.0)) -> dict:
    """``b = lim b_corrected(rho)`` from :func:`quadrupole_by_annulus` rows (module notes);
    raises ``ValueError`` if no fit has more points than unknowns."""
    rho = np.array([r["rho"] for r in rows])
    b = np.array([r["b_corrected"] for r in rows])
    fits = []
    for r0 in rho_mins:
        sel = np.flatnonzero(rho >= r0)
        for drop in (0, 1):
            idx = sel[: len(sel) - drop]
            for with_d in (False, True):
                f = _fit(rho[idx], b[idx], with_d)
                if f is not None:
                    fits.append({"rho_range": [float(rho[idx][0]), float(rho[idx][-1])], "model": "C+D" if with_d else "C",
                                 "b": f[0], "C": f[1]})
    if not fits:
        raise ParameterError(f"too few annuli ({len(rows)}) to extrapolate b: the domain R/h is too small")
    vals = np.array([f["b"] for f in fits])
    return {"b": float(np.median(vals)), "b_fit_range": float(np.ptp(vals)), "fits": fits}

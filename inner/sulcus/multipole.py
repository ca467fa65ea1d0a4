"""Multipole fit of the far field of the isolated sulcus, and the tip behaviour.

Scaling: inner units ``Y = X / h`` (tip depth 1); ``v_s(Y) = (x(hY) - A X) / h`` with ``A`` the
far-field prestrain of the computed state.

Notes
-----
Between the core (``|Y| ~ 1``) and the domain boundary (``|Y| = R/h``) the sulcus field is
a sum of mirror-symmetric traction-free homogeneous solutions of the half-space linearised
about ``A`` (:func:`outer.halfspace.homogeneous_solution`):

    v_s(Y) = a F_{-1}(Y) + b F_{-2}(Y) + sum_{m<=-3} c_m F_m + sum_{m>=0} d_m F_m(Y),

``F_m`` of degree ``m`` with ``F_m(0, -1) = e2``, so ``F_{-1} = f1(theta)/|Y|`` and
``F_{-2} = f2(theta)/|Y|^2``. The regular terms (``m >= 0``) are what the finite domain
induces. The fit is weighted least squares on the nodal displacements in an annulus
``r_in < |Y| < r_out``, each point weighted by ``|Y|`` (uniform relative accuracy of a 1/r
field). Linear-theory residuals (nonlinear corrections decay like ``|Y|^-2`` relative to the
dipole) are what limits the inner radius; the regular terms limit the outer one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from outer.betti import betti_constant
from outer.halfspace import homogeneous_solution
from outer.incremental import incremental_stress, nominal_stress

from .domain import SulcusDomain, SulcusState

__all__ = [
    "MultipoleFit", "fit_multipoles", "reciprocity_coefficients", "tip_pressure_log_coefficient",
    "dipole_from_energy_slope",
]


@dataclass(frozen=True)
class MultipoleFit:
    """Result of :func:`fit_multipoles`: ``a``, ``b``, all coefficients and the fit quality."""

    a: float
    b: float
    coefficients: dict
    annulus: tuple
    n_points: int
    rel_residual: float


def fit_multipoles(
    dom: SulcusDomain,
    st: SulcusState,
    r_in: float = 6.0,
    r_out_frac: float = 0.3,
    singular_degrees=(-1, -2, -3),
    regular_degrees=(0, 1, 2, 3),
) -> MultipoleFit:
    """Fit ``v_s`` on the nodes with ``r_in < |Y| < r_out_frac * R/h`` (inner units)."""
    h = st.h
    X = dom.space.node_x
    w = dom.space.u_of(st.z - dom.reference_field(st.eps))
    Y = X / h
    r = np.hypot(Y[0], Y[1])
    r_out = r_out_frac * dom.spec.R / h
    sel = (r > r_in) & (r < r_out)
    Ys, vs = Y[:, sel], w[:, sel] / h
    degrees = list(singular_degrees) + list(regular_degrees)
    cols = [homogeneous_solution(m, Ys, st.eps).u for m in degrees]
    wt = r[sel]
    A = np.stack([np.concatenate([c[0] * wt, c[1] * wt]) for c in cols], axis=1)
    rhs = np.concatenate([vs[0] * wt, vs[1] * wt])
    coef, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    res = np.linalg.norm(A @ coef - rhs) / np.linalg.norm(rhs)
    c = dict(zip(degrees, map(float, coef)))
    return MultipoleFit(a=c[-1], b=c[-2], coefficients=c, annulus=(r_in, r_out), n_points=int(sel.sum()),
                        rel_residual=float(res))


def tip_pressure_log_coefficient(dom: SulcusDomain, st: SulcusState, r_range=(1e-3, 1e-1)):
    """Fit ``p = c ln|Y| + p1`` to element-mean pressures with ``|Y|`` in ``r_range``.

    Returns ``(c, grad_max)``: the log coefficient and the largest ``|grad u|`` (Frobenius) over
    the quadrature points with ``|Y| < r_range[1]`` (bounded if the tip is a crease).
    """
    s = dom.space
    h = st.h
    xq = s.xq / h
    rq = np.hypot(xq[0], xq[1])
    p = s.pressure(st.z)
    pm = (p * s.dx).sum(axis=1) / s.elem_area
    rm = (rq * s.dx).sum(axis=1) / s.elem_area
    sel = (rm > r_range[0]) & (rm < r_range[1])
    c, p1 = np.polyfit(np.log(rm[sel]), pm[sel], 1)
    G = s.grad_u(st.z)
    gn = np.sqrt(np.einsum("ijeq,ijeq->eq", G, G))
    return float(c), float(gn[rq < r_range[1]].max())


def reciprocity_coefficients(dom: SulcusDomain, st: SulcusState, r1: float, r2: float) -> dict:
    """Dipole and quadrupole strengths from the reciprocal (Betti) integral.

    Notes
    -----
    For two solutions ``u, w`` of the incremental equations (major-symmetric moduli, both
    incompressible), ``J = dS(u)^T w - dS(w)^T u`` is divergence-free; its flux through an arc
    around the tip is path independent (the traction-free surface and the mirror contribute
    nothing for mirror-symmetric fields). For homogeneous fields of degrees ``m`` and ``n``
    the flux scales like ``r^(m+n)``, so it vanishes unless ``n = -m``: pairing ``v_s`` with
    ``F_1`` picks out the dipole alone and with ``F_2`` the quadrupole alone, whatever
    regular terms the finite domain adds. The flux is evaluated as a domain integral over the
    annulus ``r1 < |Y| < r2`` with the weight ``q = ln(r2/r)/ln(r2/r1)``:
    ``I(u, w) = -int grad q . J dY``; ``a = I(v_s, F_1) / I(F_-1, F_1)`` and
    ``b = I(v_s, F_2) / I(F_-2, F_2)``. ``dS(v_s)`` is the full nonlinear stress difference
    ``S(F) - S(A)`` (its quadratic part decays fast enough not to matter in the annulus).
    """
    s = dom.space
    h = st.h
    eps = st.eps
    Y = s.xq / h
    r = np.hypot(Y[0], Y[1])
    sel = (r > r1) & (r < r2)
    dY = s.dx / h**2
    lam = 1.0 - eps
    F, p = dom.model.fields(st.z)
    S = nominal_stress(F, p)
    S[0, 0] -= lam - lam**-3  # S(A) = A - p0 cof A, p0 = lam^-2
    S[1, 1] -= 1.0 / lam - lam**-1
    zref = dom.reference_field(eps)
    v = np.einsum("eai,eaq->ieq", (st.z - zref)[s.u_dofs].reshape(-1, 9, 2), _phi(s)) / h
    Ys, rs = Y[:, sel], r[sel]
    gq = -Ys / (rs**2 * np.log(r2 / r1))  # grad q
    Sv, vv, w = S[:, :, sel], v[:, sel], dY[sel]

    def flux(Su, u, fld):
        Sw = incremental_stress(fld.grad, fld.q, eps)
        J = np.einsum("ijk,ik->jk", Su, fld.u) - np.einsum("ijk,ik->jk", Sw, u)
        return -float(np.sum(np.einsum("jk,jk->k", gq, J) * w))

    out = {}
    for m, name in ((1, "a"), (2, "b")):
        Fp = homogeneous_solution(m, Ys, eps)
        Fm = homogeneous_solution(-m, Ys, eps)
        num = flux(Sv, vv, Fp)
        den = flux(incremental_stress(Fm.grad, Fm.q, eps), Fm.u, Fp)
        out[name] = num / den
    return out


def _phi(space) -> np.ndarray:
    """Scalar Q2 shape-function values at quadrature points, (nel, 9, nq)."""
    b = space.basis
    return np.stack([np.asarray(b.basis[a][0]) for a in range(b.Nbfun)], axis=1)


def dipole_from_energy_slope(k: float, eps: float) -> float:
    """Dipole strength from the energy slope ``k = -(d dE/d eps) / h^2`` of a crease in a
    displacement-controlled domain.

    Notes
    -----
    ``dE/d eps`` is the work of the far-boundary reactions against ``dx_r/d eps = -F_1/lam^2``
    (envelope theorem); on the Dirichlet boundary ``v = 0``, so it equals the reciprocity flux
    ``-(h^2/lam^2) Phi(v_s, F_1)`` through ``|Y| = R/h``: ``a = k lam^2 / Phi(F_-1, F_1)``, with
    ``Phi(F_-1, F_1)`` the outward flux through any arc about the tip, the constant
    :func:`outer.betti.betti_constant` of the linear theory.
    This measures the dipole at the outer boundary, the annulus integrals at ``|Y| ~ 3-50``.
    """
    lam = 1.0 - eps
    return float(k * lam**2 / betti_constant(eps))

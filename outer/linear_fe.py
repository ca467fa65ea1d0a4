"""Mixed Q2/P1disc finite elements for the linear incremental slab problem about ``A(eps)``.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; reference
coordinates of the uniformly compressed state, top face ``X2 = 0``; ``L`` is the reference
period. This is the finite-element cross-check of the spectral solver :mod:`outer.layer`.

Notes
-----
**Problem.** About ``x_r = A X`` (``lam = 1 - eps``, ``p0 = lam**-2``) the increment ``(u, q)``
has ``dS = C : grad u - q cof A`` with ``C(B) = B - p0 cof B`` (:mod:`outer.incremental`),
``div dS = 0`` and ``cof A : grad u = 0``. The cell is ``0 <= X1 <= L/2``, ``-1 <= X2 <= 0``
with mirror planes ``u1 = 0`` (zero shear) on ``X1 = 0`` and ``X1 = L/2``, so the fields are
those of an even ``L``-periodic pattern with the mean strain held fixed. The top face carries a
unit-amplitude surface dipole at the origin (the load whose half-space field is ``f1/r``,
:func:`outer.halfspace.dipole_field`) and is otherwise free; the bottom is ``sliding``
(``u2 = 0``, no shear), ``bonded`` (``u = 0``) or ``free``.

**Singular-part subtraction.** Let ``(u_h, q_h)`` be the half-space dipole field and ``chi`` a
radial cutoff, ``chi = 1`` for ``r < r0`` and ``0`` for ``r > r1`` with ``r1 < min(1, L/2)``.
Write ``u = chi u_h + w``, ``q = chi q_h + s``. Then ``dS[u, q] = chi dS_h + M + dS[w, s]``
with ``M = C : (u_h (x) grad chi)``. Take the weak form ``int dS[u] : grad v = int_top t . v``
(``t`` the dipole traction, ``v`` admissible). Because ``u_h`` is the half-space response to
``t`` and ``chi = 1`` near the origin, testing the half-space problem with ``chi v`` gives::

    int chi dS_h : grad v = int_top t . v - int dS_h,ij chi_,j v_i,

so the concentrated load and the non-integrable ``1/r**2`` stresses cancel *exactly*, and::

    B(w, s; v) = int dS_h,ij chi_,j v_i - M : grad v  dX                     (volume form)
               = int (dS_h,ij chi_,j + (div M)_i) v_i dX - int_top (M e2) . v ds
                                                                        (divergence form),
    cof A : grad w = -cof A : (u_h (x) grad chi).

Every integrand is smooth and supported in the annulus ``r0 < r < r1`` (the boundary term on
the top face lives there too; on ``X1 = 0`` the shear of ``chi dS_h`` and of ``M`` vanishes by
symmetry, and on the other faces ``chi = 0``). With ``(div M)_i = u_i,j chi_,j + u_i Lap chi -
p0 d_j cof(u (x) grad chi)_ij``, ``d_j cof_1j = u2,1 chi,2 - u2,2 chi,1`` and
``d_j cof_2j = -u1,1 chi,2 + u1,2 chi,1``. The two forms are equal by integration by parts;
both are implemented and the tests compare them. ``w`` satisfies the mirror and bottom
conditions of ``u`` (``u_h1`` is odd in ``X1``, ``chi`` vanishes on the other faces), and
because ``chi = 1`` at the origin, ``w1,1(0, 0)`` *is* the regular surface strain: the field
of the periodic row of dipoles minus the source's own isolated half-space field, the quantity
:func:`outer.layer.regular_at_source` computes spectrally.

**Extraction of the strain**: a Betti domain integral (:mod:`outer.betti`).

**Smoothness and rates.** ``w`` is smooth in the closed cell: the mirror and sliding faces are
reflection planes, and reflecting across a mirror turns each corner into a straight piece of
face. Q2/P1disc converges like ``h**2`` in the energy norm; the extracted strain like ``h**4``
(measured 4-6), the point value like ``h**2``. The cutoffs are C-infinity (:class:`Cutoff`).

**Discrete system.** ``[[K, Bp], [Bp^T, 0]] [w; s] = [F; G]`` with ``K = int C : grad phi :
grad phi``, ``Bp = -int psi cof A : grad phi`` (symmetric saddle point; it is also the tangent
of the homogeneous state used by :mod:`outer.cell_stability`). Dirichlet dofs are eliminated
in place (:meth:`outer.fe.FixedPattern.constrain`); for a ``free`` bottom the vertical
translation is removed by pinning ``w2`` at the corner ``(L/2, -1)`` (the exact load has no net
vertical force, so this only absorbs the quadrature error of that balance). The mesh
(:mod:`outer.cell_mesh`) uses elements 4 times wider than tall: on square reference elements
this tangent has spurious unstable surface modes from ``eps ~ 0.22``, which make the solution
erratic near ``eps_c``.

Expected runtime (``L = 2``): 0.3 s at ``n = 48`` (6.6e3 dofs, relative error ~4e-4), 0.7 s at
``n = 64`` (1.2e4 dofs, ~1e-5), 3-6 s at ``n = 96`` (2.6e4 dofs, ~2e-6).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
from skfem import CellBasis, ElementQuad2, FacetBasis

from .betti import betti_constant, betti_flux, extract_surface_strain
from .cell_mesh import CellSpec, cell_mesh
from .cutoff import Cutoff, default_cutoffs
from .errors import ParameterError
from .fe import FixedPattern, LinearSolver, MixedSpace
from .fe.supports import support_dofs
from .halfspace import dipole_field
from .incremental import incremental_moduli, incremental_stress
from .modes import Slab
from .prestress import HomogeneousState

__all__ = [
    "Cutoff",
    "RegularFEResult",
    "betti_constant",
    "betti_flux",
    "default_cutoffs",
    "extract_surface_strain",
    "dirichlet_dofs",
    "regular_load",
    "regular_surface_strain",
    "saddle_matrix",
    "solve_regular",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RegularFEResult:
    """Regular surface strain at the load point from one FE solve.

    Attributes
    ----------
    spec, eps, cutoff, eta, load_form
        What produced it.
    u11
        The regular surface-parallel strain ``w1,1(0, 0)`` at the unit dipole, extracted by
        the Betti domain integral with weight ``eta`` (superconvergent).
    u11_point, u22_point, q_point
        ``w1,1``, ``w2,2`` and the regular pressure ``s`` read off the FE solution at the
        origin (corner element); ``u11_point`` converges like ``h**2`` only, with a large
        constant.
    h, n_dofs
        Largest element edge, number of unknowns.
    residual
        Scaled relative residual of the linear solve.
    error_estimate
        ``|u11(h) - u11(2h)|`` from a companion solve with ``n // 2`` (bounds the error of
        the coarse solve, hence of this one), or ``nan`` if not requested.
    seconds
        Wall time of assembly and solve.
    """

    spec: CellSpec
    eps: float
    cutoff: Cutoff
    eta: Cutoff
    load_form: str
    u11: float
    u11_point: float
    u22_point: float
    q_point: float
    h: float
    n_dofs: int
    residual: float
    error_estimate: float
    seconds: float


# ----------------------------------------------------------------------------- assembly
def saddle_matrix(space: MixedSpace, pattern: FixedPattern, eps: float,
                  modulus: np.ndarray | None = None) -> sp.csr_matrix:
    """``[[K, Bp], [Bp^T, 0]]`` of the incremental problem (see the module notes).

    ``modulus``: optional shear modulus per element (layers of different materials, each with
    its own base pressure ``mu lam**-2``): ``K`` scales with it, ``Bp`` does not (the pressure
    unknown is then ``mu q``).
    """
    lam = HomogeneousState(eps).lam
    C = incremental_moduli(eps)
    cofA = np.array([1.0 / lam, lam])
    dphi, dx, psi = space.dphi, space.dx, space.psi
    nel = dx.shape[0]
    dx_k = dx if modulus is None else dx * np.asarray(modulus, dtype=float)[:, None]
    K = np.einsum("ijkl,eajq,eblq,eq->eaibk", C, dphi, dphi, dx_k, optimize=True)
    Bp = -np.einsum("i,eaiq,emq,eq->eaim", cofA, dphi, psi, dx, optimize=True)
    ke = np.zeros((nel, 21, 21))
    ke[:, :18, :18] = K.reshape(nel, 18, 18)
    ke[:, :18, 18:] = Bp.reshape(nel, 18, 3)
    ke[:, 18:, :18] = np.transpose(ke[:, :18, 18:], (0, 2, 1))
    return pattern.assemble(ke)


def dirichlet_dofs(space: MixedSpace, spec: CellSpec) -> np.ndarray:
    """Mirror planes (``u1 = 0``) and the bottom support (:func:`outer.fe.supports.support_dofs`);
    a free bottom has ``u2`` pinned at the corner ``(L/2, -1)``."""
    x = space.node_x
    corner = int(np.argmin(np.hypot(x[0] - 0.5 * spec.L, x[1] + 1.0)))
    return support_dofs(space, spec.bottom, corner)


def _annulus_fields(X: np.ndarray, eps: float, cutoff: Cutoff):
    """Half-space dipole field and cutoff derivatives at points ``X`` (2, N) of the annulus."""
    f = dipole_field(X, eps)
    gchi, lap = cutoff.gradient(X)
    return f, gchi, lap


def _annulus_elements(space: MixedSpace, ring: Cutoff) -> np.ndarray:
    """Elements that meet the annulus ``ring.r0 < r < ring.r1`` (vertex-radius test)."""
    rv = np.hypot(*space.mesh.p)[space.mesh.t]  # (4, nel)
    hk = space.elem_h
    return np.flatnonzero((rv.min(axis=0) < ring.r1 + 2 * hk) & (rv.max(axis=0) > ring.r0 - 2 * hk))


def _fine_quadrature(space: MixedSpace, elements: np.ndarray, intorder: int):
    """Points, weights and Q2 / P1disc shape functions on a finer quadrature of ``elements``.

    Returns ``X (2, ne, nq)``, ``dx (ne, nq)``, ``phi (ne, 9, nq)``, ``dphi (ne, 9, 2, nq)``,
    ``psi (ne, 3, nq)`` (the unmapped pressure basis of :class:`outer.fe.MixedSpace`).
    """
    cb = CellBasis(space.mesh, ElementQuad2(), elements=elements, intorder=intorder)
    X = cb.mapping.F(cb.X, tind=elements)
    phi = np.stack([np.asarray(cb.basis[a][0]) for a in range(9)], axis=1)
    dphi = np.stack([cb.basis[a][0].grad for a in range(9)], axis=0).transpose(2, 0, 1, 3)
    cent = np.einsum("ieq,eq->ie", space.xq, space.dx)[:, elements] / space.elem_area[elements]
    h = space.elem_h[elements][:, None]
    psi = np.stack([np.ones_like(cb.dx), (X[0] - cent[0][:, None]) / h,
                    (X[1] - cent[1][:, None]) / h], axis=1)
    return X, cb.dx, phi, dphi, psi


def regular_load(space: MixedSpace, eps: float, cutoff: Cutoff, form: str = "volume",
                 top_facets: np.ndarray | None = None, intorder: int = 14) -> np.ndarray:
    """Right-hand side ``[F; G]`` of the regular-part problem (module notes).

    Parameters
    ----------
    space
        The Q2/P1disc space of the cell.
    eps, cutoff
        Base strain and the cutoff of the subtracted half-space field.
    form
        ``'volume'`` (``int f . v - M : grad v``) or ``'divergence'`` (``int (f + div M) . v -
        int_top (M e2) . v``); equal up to quadrature error.
    top_facets
        Facets of the top face (needed for ``'divergence'``).
    intorder
        Quadrature order on the elements that meet the annulus. The load varies on the scale
        ``lam**2 r`` near the top face; with the stiffness quadrature (order 6) its
        quadrature error dominated the FE error at ``n <= 48``.
    """
    if form not in ("volume", "divergence"):
        raise ParameterError(f"form = {form!r} is not 'volume' or 'divergence'")
    lam = HomogeneousState(eps).lam
    p0 = lam**-2
    C = incremental_moduli(eps)
    elements = _annulus_elements(space, cutoff)
    xq, dx, phi, dphi, psi = _fine_quadrature(space, elements, intorder)
    ne, nq = dx.shape
    r = np.hypot(xq[0], xq[1])
    act = (r > cutoff.r0) & (r < cutoff.r1)
    f, gchi, lap = _annulus_fields(xq[:, act], eps, cutoff)
    u, G = f.u, f.grad
    body = np.einsum("ijn,jn->in", incremental_stress(G, f.q, eps), gchi)
    uxg = u[:, None, :] * gchi[None, :, :]  # (u (x) grad chi)_ij
    M = np.einsum("ijkl,kln->ijn", C, uxg)
    con = uxg[0, 0] / lam + lam * uxg[1, 1]  # cof A : (u (x) grad chi)

    def on_qp(v: np.ndarray) -> np.ndarray:
        out = np.zeros(v.shape[:-1] + (ne, nq))
        out[..., act] = v
        return out

    if form == "volume":
        Fe = np.einsum("ieq,eaq,eq->eai", on_qp(body), phi, dx) - np.einsum(
            "ijeq,eajq,eq->eai", on_qp(M), dphi, dx)
    else:
        divM = np.einsum("ijn,jn->in", G, gchi) + u * lap
        divM[0] -= p0 * (G[1, 0] * gchi[1] - G[1, 1] * gchi[0])
        divM[1] -= p0 * (-G[0, 0] * gchi[1] + G[0, 1] * gchi[0])
        Fe = np.einsum("ieq,eaq,eq->eai", on_qp(body + divM), phi, dx)
    Ge = np.einsum("eq,emq,eq->em", on_qp(con), psi, dx)
    rhs = np.zeros(space.n)
    np.add.at(rhs, space.u_dofs[elements], Fe.reshape(ne, 18))
    np.add.at(rhs, space.p_dofs[elements], Ge)
    if form == "divergence":
        if top_facets is None:
            raise ParameterError("the divergence form needs the top facets")
        rhs[: space.n_u] -= _top_term(space, eps, cutoff, top_facets, intorder)
    return rhs


def _top_term(space: MixedSpace, eps: float, cutoff: Cutoff, facets: np.ndarray,
              intorder: int) -> np.ndarray:
    """``int_top (M e2) . v ds`` on the displacement dofs (interleaved)."""
    C = incremental_moduli(eps)
    fb = FacetBasis(space.mesh, ElementQuad2(), facets=facets, intorder=intorder)
    xs = np.asarray(fb.global_coordinates())  # (2, nf, nq)
    Me2 = np.zeros_like(xs)
    r = np.hypot(xs[0], xs[1])
    act = (r > cutoff.r0) & (r < cutoff.r1)
    f, gchi, _ = _annulus_fields(xs[:, act], eps, cutoff)
    uxg = f.u[:, None, :] * gchi[None, :, :]
    Me2[:, act] = np.einsum("ijkl,kln->ijn", C, uxg)[:, 1]
    out = np.zeros(space.n_u)
    dofs = fb.element_dofs  # (9, nf) scalar dofs
    for a in range(dofs.shape[0]):
        val = np.asarray(fb.basis[a][0])  # (nf, nq)
        for i in range(2):
            np.add.at(out, 2 * dofs[a] + i, np.sum(Me2[i] * val * fb.dx, axis=1))
    return out


def _gradient_at_origin(space: MixedSpace, z: np.ndarray) -> tuple[np.ndarray, float]:
    """``grad w`` and ``s`` at ``(0, 0)``, from the element that has the origin as a vertex."""
    mesh = space.mesh
    node = int(np.argmin(np.hypot(mesh.p[0], mesh.p[1])))
    elem = int(np.flatnonzero(np.any(mesh.t == node, axis=0))[0])
    corners = np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]])  # reference square
    cb = CellBasis(mesh, ElementQuad2(), elements=np.array([elem]),
                   quadrature=(corners, np.ones(4)))
    x = mesh.mapping().F(corners, tind=np.array([elem]))[:, 0, :]  # images of the corners
    k = int(np.argmin(np.hypot(x[0], x[1])))
    if np.hypot(*x[:, k]) > 1e-12:
        raise RuntimeError(f"origin lookup failed: nearest reference corner maps to {x[:, k]}")
    ue = z[space.u_dofs[elem]].reshape(9, 2)
    grad = sum(np.outer(ue[a], cb.basis[a][0].grad[:, 0, k]) for a in range(9))
    pe = z[space.p_dofs[elem]]
    psi0 = space.psi[elem]  # psi is linear: evaluate from its quadrature values by fitting
    A = np.column_stack([np.ones(space.xq.shape[2]), space.xq[0, elem], space.xq[1, elem]])
    coef = np.linalg.lstsq(A, psi0.T, rcond=None)[0]  # (3 monomials, 3 basis fns)
    return grad, float(pe @ coef[0])


# ----------------------------------------------------------------------------- solver
def _extraction_field(space: MixedSpace, z: np.ndarray, eta: Cutoff, intorder: int):
    """FE ``w, grad w, s`` on a fine quadrature of the elements that meet the ``eta`` annulus."""
    sel = _annulus_elements(space, eta)
    X, dx, phi, dphi, psi = _fine_quadrature(space, sel, intorder)
    ue = space.element_u(z)[sel]  # (ne, 9, 2)
    u = np.einsum("eac,eaq->ceq", ue, phi)
    grad = np.einsum("eac,eajq->cjeq", ue, dphi)
    q = np.einsum("em,emq->eq", z[space.p_dofs[sel]], psi)
    flat = lambda a: a.reshape(a.shape[: a.ndim - 2] + (-1,))  # noqa: E731
    return flat(X), dx.ravel(), flat(u), flat(grad), q.ravel()


def _solve_once(spec: CellSpec, eps: float, cutoff: Cutoff, eta: Cutoff, form: str,
                intorder: int, backend: str, load_order: int = 14, mesh=None, modulus=None):
    t0 = time.perf_counter()
    mesh = cell_mesh(spec) if mesh is None else mesh
    space = MixedSpace(mesh, intorder=intorder)
    pattern = FixedPattern(space.dofs, space.n)
    A = saddle_matrix(space, pattern, eps, modulus)
    b = regular_load(space, eps, cutoff, form, mesh.boundaries["top"], load_order)
    fixed = dirichlet_dofs(space, spec)
    b[fixed] = 0.0
    solver = LinearSolver(backend=backend)
    solver.factorize(pattern.constrain(A, fixed))
    z = solver.solve(b)
    grad, s = _gradient_at_origin(space, z)
    u11 = extract_surface_strain(*_extraction_field(space, z, eta, load_order), eps, eta)
    seconds = time.perf_counter() - t0
    log.info("linear FE n=%d: %d dofs, u11=%.12g (point %.8g), residual %.1e (%s), %.2f s",
             spec.n, space.n, u11, grad[0, 0], solver.last["residual"],
             solver.last["backend"], seconds)
    return u11, grad, s, space.n, solver.last["residual"], seconds


def solve_regular(spec: CellSpec, eps: float, cutoff: Cutoff | None = None,
                  eta: Cutoff | None = None, *, load_form: str = "volume", intorder: int = 5,
                  estimate_error: bool = False, backend: str = "superlu", mesh=None,
                  modulus: np.ndarray | None = None) -> RegularFEResult:
    """Regular surface strain at a unit surface dipole on the top face of a periodic cell.

    Parameters
    ----------
    spec
        Cell (period, bottom support) and mesh.
    eps
        Base compressive strain, ``0 < eps < eps_B``.
    cutoff, eta
        Cutoff of the subtracted half-space field and the extraction weight; defaults from
        :func:`default_cutoffs`. Need ``eta.r1 <= cutoff.r0`` and ``cutoff.r1 < min(1, L/2)``.
    load_form
        ``'volume'`` or ``'divergence'`` (module notes).
    intorder
        Quadrature order of the stiffness (5: 3x3 Gauss, exact on rectangles). The load and
        the extraction integral use order 14 on the elements that meet their annuli.
    estimate_error
        Also solve with ``n // 2`` and report ``|u11(h) - u11(2h)|`` as the error estimate of
        the coarse solve (an upper bound for the fine one: the extraction converges like
        ``h**4`` or faster).
    backend
        Linear solver (:class:`outer.fe.LinearSolver`). ``'superlu'`` by default: on this
        saddle-point matrix (zero pressure block) PARDISO's perturbed pivots need the shared
        solver's refinement or fallback, and SuperLU is as fast at these sizes (3e4 dofs).
    mesh, modulus
        Optional: a mesh of the cell other than :func:`outer.cell_mesh.cell_mesh` of ``spec``
        (same boundary names; e.g. a film on a substrate, :mod:`outer.substrate_fe`) and a
        shear modulus per element (:func:`saddle_matrix`). The dipole and the annuli must
        lie in material of modulus 1. Not with ``estimate_error``.

    Returns
    -------
    RegularFEResult

    Examples
    --------
    >>> res = solve_regular(CellSpec(L=2.0, bottom="sliding", n=64), 0.354)
    >>> round(res.u11, 3)
    -0.415
    """
    HomogeneousState(eps)
    dc, de = default_cutoffs(spec.L)
    cutoff = dc if cutoff is None else cutoff
    eta = de if eta is None else eta
    if not cutoff.r1 < min(1.0, 0.5 * spec.L) - 1e-12:
        raise ParameterError(f"cutoff radius r1 = {cutoff.r1} must be < min(1, L/2) = "
                             f"{min(1.0, 0.5 * spec.L)} so that chi vanishes on the other faces")
    if not eta.r1 <= cutoff.r0 + 1e-12:
        raise ParameterError(f"extraction radius eta.r1 = {eta.r1} must be <= cutoff.r0 = "
                             f"{cutoff.r0}: the regular field is source-free only inside r0")
    if mesh is not None and estimate_error:
        raise ParameterError("estimate_error needs the mesh of spec (no custom mesh)")
    u11, grad, s, n_dofs, res, sec = _solve_once(spec, eps, cutoff, eta, load_form, intorder,
                                                 backend, mesh=mesh, modulus=modulus)
    est = math.nan
    if estimate_error:
        coarse = replace(spec, n=max(2, spec.n // 2))
        u2h, *_, sec2 = _solve_once(coarse, eps, cutoff, eta, load_form, intorder, backend)
        est = abs(u11 - u2h)
        sec += sec2
    return RegularFEResult(spec, float(eps), cutoff, eta, load_form, u11, float(grad[0, 0]),
                           float(grad[1, 1]), s, spec.h, n_dofs, res, est, sec)


def regular_surface_strain(slab: Slab, eps: float, L: float | None, n: int = 64,
                           grading: float = 1.0) -> float:
    """FE counterpart of :func:`outer.layer.regular_surface_strain` (top-face unit dipole).

    Only single-layer slabs of thickness 1 with a free top face and a finite period.
    """
    if len(slab.layers) != 1 or slab.top != "free" or slab.layers[0].thickness != 1.0:
        raise ParameterError("the FE cross-check supports one layer of thickness 1 with a free "
                             "top face")
    if L is None or not math.isfinite(float(L)):
        raise ParameterError("the FE cross-check needs a finite period L")
    return solve_regular(CellSpec(float(L), slab.bottom, n, grading), eps).u11

"""The slab cell machinery: mesh, exact homogeneous state, closed-form energy, linear buckling
of the free slab seen by the nonlinear tangent, and the near-threshold fit."""

import numpy as np
import pytest

from inner.slab.cell import SlabCell
from inner.slab.branch import fit_alpha
from inner.slab.mesh import SlabMeshSpec, slab_cell_mesh
from outer.errors import ParameterError
from outer.fe.space import MixedSpace
from outer.modes import Slab
from outer.thresholds import buckling_strain


@pytest.mark.parametrize("L, both", [(2.0, False), (2.4, True), (1.2, False)])
def test_mesh_covers_cell_and_is_graded(L, both):
    # reason: the two fans must tile the cell exactly (area L/2, every boundary facet on one of
    # the four named sides, i.e. no hanging nodes on the diagonal) and be graded to ~r_min
    spec = SlabMeshSpec(L=L, r_min=1e-4, r_min_bottom=1e-4 if both else 0.05, n_seg=4)
    m = slab_cell_mesh(spec)
    s = MixedSpace(m)
    assert s.elem_area.sum() == pytest.approx(L / 2, rel=1e-12)
    named = np.concatenate([m.boundaries[k] for k in ("mirror0", "mirror1", "top", "bottom")])
    assert np.array_equal(np.sort(named), np.sort(m.boundary_facets()))
    assert np.all(s.elem_area > 0)
    # smallest elements sit at a crease point, ~r_min in size (within the ring ratio)
    i = np.argmin(s.elem_h)
    c = s.xq[:, i].mean(axis=1)
    d = min(np.hypot(*c), np.hypot(c[0] - L / 2, c[1] + 1) if both else np.inf)
    assert d < 3e-4
    assert 1e-6 < s.elem_h.min() < 1e-4


def test_unit_fan_gives_every_wide_cell_the_same_tip_mesh():
    # reason: the pooled tip offset needs the same mesh about the top crease; with fan="unit" a
    # cell with L/2 = 1.5 (by default cut by its diagonal) gets the nodes of L = 8 within 0.5 of
    # the tip exactly (1e-12), still tiles its cell, and other fan values are refused
    def near(spec):
        p = slab_cell_mesh(spec).p
        return set(map(tuple, np.round(p[:, np.hypot(p[0], p[1]) < 0.5].T, 12)))

    unit3, wide = SlabMeshSpec(L=3.0, r_min=1e-4, n_seg=4, fan="unit"), SlabMeshSpec(L=8.0, r_min=1e-4, n_seg=4)
    assert near(unit3) == near(wide)
    assert near(SlabMeshSpec(L=3.0, r_min=1e-4, n_seg=4)) != near(wide)
    s = MixedSpace(slab_cell_mesh(unit3))
    assert s.elem_area.sum() == pytest.approx(1.5, rel=1e-12) and np.all(s.elem_area > 0)
    with pytest.raises(ParameterError, match="fan"):
        SlabMeshSpec(L=3.0, fan="diagonal")


@pytest.mark.parametrize("support, faces", [("sliding", "one"), ("bonded", "one"), ("free", "one"), ("free", "both")])
def test_homogeneous_state_is_exact(support, faces):
    # reason: x_r = A X, p = lam^-2 solves every variant exactly (Q2 reproduces linear fields):
    # the scaled residual on free dofs is round-off, and the energy equals the closed form
    # (L/2) W(A) = (L/4) (lam^2 + lam^-2 - 2) per cell
    L, eps = 2.4, 0.3
    cell = SlabCell(support, SlabMeshSpec(L=L, r_min=1e-2, r_min_bottom=1e-2, n_seg=4), faces)
    st = cell.homogeneous(eps)
    r = cell.model.residual(st.z)
    r[cell.dirichlet] = 0.0
    assert np.max(np.abs(r) / cell.space.dof_scale()) < 1e-9
    lam = 1 - eps
    assert cell.model.energy(st.z) == pytest.approx(0.25 * L * (lam**2 + lam**-2 - 2), rel=1e-12)
    assert cell.energy_excess(st) == 0.0
    assert cell.h(st) == 0.0


def test_free_slab_buckles_at_linear_threshold():
    # reason: the unstable-mode count of the flat free slab's nonlinear tangent must flip from 0
    # to 1 at the flexural buckling strain of the linear theory (spectral, outer/thresholds):
    # an independent, sharp check of the cell's BCs (mirrors, pin) and tangent. Tolerance 1.5e-3
    # in eps: the coarse mesh's discretisation error (measured flip 0.386-0.387 vs 0.38645)
    L = 2.4
    eb = buckling_strain(Slab("free"), L).eps
    cell = SlabCell("free", SlabMeshSpec(L=L, r_min=1e-2, n_seg=4))
    assert cell.unstable_modes(cell.homogeneous(eb - 1.5e-3)) == 0
    assert cell.unstable_modes(cell.homogeneous(eb + 1.5e-3)) == 1


def test_supported_slab_is_stable_near_eps_c():
    # reason: a sliding slab has no linear threshold below Biot's (~0.456): no unstable mode
    cell = SlabCell("sliding", SlabMeshSpec(L=2.0, r_min=1e-2, n_seg=4))
    assert cell.unstable_modes(cell.homogeneous(0.40)) == 0


def test_fit_alpha_recovers_synthetic_branch():
    # reason: the fit must return the exact alpha and eps_c of eps = eps_c + h^2/alpha + c h^3
    h = np.geomspace(0.005, 0.1, 12)
    eps = 0.35 + h**2 / 2.0 + 0.3 * h**3
    f1 = fit_alpha(h, eps, 0.0, 0.1, order=2)
    assert f1.alpha == pytest.approx(2.0, rel=1e-9) and f1.eps_c == pytest.approx(0.35, abs=1e-12)
    f2 = fit_alpha(h, eps, 0.0, 0.02, order=1)
    assert f2.alpha == pytest.approx(2.0, rel=0.02)


def test_fit_alpha_energy_recovers_synthetic_energy_zero_strains():
    # reason: with Pi = h^2 (G' delta + K h^2) the energy-zero strain is eps_c + h^2/(2 alpha):
    # the energy route must return that alpha and eps_c exactly (cubic model, exact data)
    from inner.slab.branch import fit_alpha_energy

    h = np.geomspace(0.005, 0.1, 12)
    f = fit_alpha_energy(h, 0.35 + h**2 / (2 * 2.0) + 0.2 * h**3, 0.0, 0.1, order=2)
    assert f.alpha == pytest.approx(2.0, rel=1e-9) and f.eps_c == pytest.approx(0.35, abs=1e-12)


def test_window_spread_is_zero_on_an_exact_parabola_and_sees_curvature():
    # reason: on eps = eps_c + h^2/alpha every window gives alpha (spread < 1e-9 relative); a
    # cubic term makes the linear-model window deviate, by about 3 c alpha h_hi / 2 ~ 7 % here
    from sulcasym.fe.comparison import window_spread

    h = np.geomspace(0.005, 0.1, 20)
    lo, hi = window_spread(h, 0.35 + h**2 / 2.0, (0.005, 0.1))
    assert lo == pytest.approx(2.0, rel=1e-9) and hi == pytest.approx(2.0, rel=1e-9)
    lo, hi = window_spread(h, 0.35 + h**2 / 2.0 - 0.5 * h**3, (0.005, 0.1))
    assert hi > 2.0 * 1.03 and lo == pytest.approx(2.0, rel=1e-6)


@pytest.mark.parametrize("faces", ["one", "both"])
def test_transfer_is_exact_for_quadratic_fields(faces):
    # reason: mesh transfer interpolates with the source's Q2 basis, so a quadratic
    # displacement perturbation must arrive exactly (round-off) on the finer mesh, including
    # the nodes at the bottom crease corner (probed relative to that corner)
    from inner.slab.branch import transfer

    c = SlabCell("free", SlabMeshSpec(L=2.4, r_min=3e-3, r_min_bottom=3e-3 if faces == "both" else 0.05, n_seg=4), faces)
    f = SlabCell("free", SlabMeshSpec(L=2.4, r_min=1e-4, r_min_bottom=1e-4 if faces == "both" else 0.05, n_seg=6), faces)

    def perturbed(cell):
        st = cell.homogeneous(0.3)
        X = cell.space.node_x
        st.z[0: cell.space.n_u: 2] += 0.01 * X[0] * X[1]
        st.z[1: cell.space.n_u: 2] += 0.02 * X[0] ** 2
        return st

    t = transfer(perturbed(c), c, f)
    n = f.space.n_u
    assert np.max(np.abs(t.z[:n] - perturbed(f).z[:n])) < 1e-14

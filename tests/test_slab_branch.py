"""Nonlinear slab branches against the matching theory (sulcus nucleation, tip-depth control).

The theory needs the inner constants (``eps_c``, ``a``) of the package cache; comparisons with
it are skipped until ``sulcasym inner --recompute`` has written the cache.
"""

import numpy as np
import pytest

from inner.slab_run import SimulationSpec, simulate
from outer.errors import SulcasymError
from sulcasym.constants import load_cached_constants
from sulcasym.simulation import compare

LITERATURE_EPS_C = 0.354  # independent check of the FE threshold (Hohlfeld & Mahadevan 2011)


def _constants():
    try:
        return load_cached_constants()
    except SulcasymError:
        return None


@pytest.fixture(scope="module")
def coarse_branch():
    # the quick mesh with a coarser tip (r_min 1e-3, 2.4e4 dofs) and the branch up to h = 0.07
    spec = SimulationSpec("sliding", 2.0, quick=True, r_min=1e-3, h_max=0.07)
    return simulate(spec)


def test_coarse_branch_is_a_supercritical_parabola(coarse_branch):
    # reason: near threshold eps = eps_c + h^2/alpha + c h^3: on the mesh-commensurate depths the
    # fit residual must be tiny against the strain range it spans (< 2 %), alpha > 0 for the
    # sliding slab, and eps_c within 0.003 of the literature value even on this coarse mesh
    r = coarse_branch
    h = np.array([p.h for p in r.points])
    eps = np.array([p.eps for p in r.points])
    f = r.fit
    on_grid = np.min(np.abs(np.log(h[:, None] / r.grid[None, :])), axis=1) < 1e-9
    m = on_grid & (h >= f.h_range[0]) & (h <= f.h_range[1])
    V = np.column_stack([np.ones(m.sum()), h[m] ** 2, h[m] ** 3])
    resid = eps[m] - V @ np.linalg.lstsq(V, eps[m], rcond=None)[0]
    assert np.max(np.abs(resid)) < 0.02 * np.ptp(eps[m])
    assert f.alpha > 0
    assert abs(f.eps_c - LITERATURE_EPS_C) < 0.003
    # contact is enforced exactly (active set): no penetration at the nodes
    assert max(p.max_penetration for p in r.points) < 1e-10
    # energy below the flat state on the supercritical branch
    assert all(p.energy_excess < 0 for p in r.points if p.h > 0.02)


def test_coarse_branch_against_theory(coarse_branch):
    # reason: alpha_fe within 10 % of alpha(L) and eps_c_fe within 0.002 of the inner eps_c
    # (issue 5) already on this coarse mesh (measured: -4 %, 1e-5 with the cache of 2026-12-13)
    c = _constants()
    if c is None:
        pytest.skip("no cached inner constants (run `sulcasym inner --recompute`)")
    rec = compare(coarse_branch, c)
    assert abs(rec["alpha_fe"] / rec["alpha_theory"] - 1) < 0.10, rec["alpha_fe"]
    assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 0.002


@pytest.mark.slow
def test_quick_sliding_L2_within_10_percent():
    # reason: the CI setting of `sulcasym simulate --quick` (~2-3 min): issue 5's 10 % / 0.002
    c = _constants()
    if c is None:
        pytest.skip("no cached inner constants (run `sulcasym inner --recompute`)")
    rec = compare(simulate(SimulationSpec("sliding", 2.0, quick=True)), c)
    assert abs(rec["alpha_fe"] / rec["alpha_theory"] - 1) < 0.10
    assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 0.002
    # the energy per period follows Delta E~ L delta^2 (points up to h = 0.15, delta <~ 0.01)
    assert abs(rec["reduced_energy_fe"] / rec["reduced_energy_theory"] - 1) < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("faces", ["one", "both"])
def test_unsupported_slab_L24_is_subcritical(faces):
    # reason: the paper's Fig. 2: both patterns of the free slab at L = 2.4 are subcritical
    r = simulate(SimulationSpec("free", 2.4, faces=faces, quick=True))
    assert r.fit.alpha < 0
    if faces == "both":  # the bottom crease mirrors the top one (point symmetry of the cell)
        for p in r.points:
            assert p.h_bottom == pytest.approx(p.h, rel=1e-3, abs=1e-6)


def test_outputs_of_a_branch(coarse_branch, tmp_path):
    # reason: the files `sulcasym simulate` writes must carry the documented keys and be
    # readable back (CSV rows = branch points; VTU round-trips through meshio)
    import json

    import meshio

    from sulcasym import sim_plots
    from sulcasym.constants import InnerConstants

    rec = compare(coarse_branch, InnerConstants(eps_c=coarse_branch.fit.eps_c, a=-1.0))
    for key in ("alpha_fe", "alpha_theory", "eps_c_fe", "eps_c", "a", "branch"):
        assert key in rec
    (tmp_path / "r.json").write_text(json.dumps(rec))
    sim_plots.write_branch_csv(rec, tmp_path / "b.csv")
    assert len((tmp_path / "b.csv").read_text().splitlines()) == len(rec["branch"]) + 1
    sim_plots.plot_bifurcation(rec, tmp_path / "b.png")
    sim_plots.plot_deformed(coarse_branch.cell, coarse_branch.states, tmp_path / "d.png")
    st = coarse_branch.states[max(coarse_branch.states)]
    sim_plots.write_vtu(coarse_branch.cell, st, tmp_path / "s.vtu")
    m = meshio.read(tmp_path / "s.vtu")
    assert m.points.shape[0] == coarse_branch.cell.fe_mesh.p.shape[1]
    assert (tmp_path / "b.png").stat().st_size > 1000 and (tmp_path / "d.png").stat().st_size > 1000


def test_cli_refuses_both_faces_on_a_supported_slab(tmp_path):
    # reason: the both-faces pattern needs a free bottom; refused before any computation
    import argparse

    from outer.errors import ParameterError
    from sulcasym import cli_simulate

    p = argparse.ArgumentParser()
    cli_simulate.add_args(p)
    args = p.parse_args(["--support", "sliding", "--L", "2", "--faces", "both", "--out", str(tmp_path),
                         "--eps-c", "0.35", "--a", "-1.1"])
    with pytest.raises(ParameterError):
        cli_simulate.run(args)

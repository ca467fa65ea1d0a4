"""Nonlinear slab branches against the matching theory (sulcus nucleation, tip-depth control),
through the CLI in its --quick CI setting; the theory uses the package's cached inner constants."""

import numpy as np
import pytest

from inner.slab.simulation import SimulationSpec, simulate

LITERATURE_EPS_C = 0.354  # independent check of the FE threshold (Hohlfeld & Mahadevan 2011)


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """``sulcasym simulate --support sliding --L 2 --quick --json`` (the CI setting, ~2 min)."""
    import contextlib
    import io
    import json

    from sulcasym.cli import main

    out = tmp_path_factory.mktemp("quick_sliding_L2")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["simulate", "--support", "sliding", "--L", "2", "--quick", "--out", str(out), "--json"]) == 0
    return json.loads(buf.getvalue()), out


def test_quick_branch_is_a_supercritical_parabola(quick_run):
    # reason: near threshold eps = eps_c + h^2/alpha + c h^3: on the fit window the residual of
    # that fit must be tiny against the strain range it spans (< 2 %), alpha > 0 for the sliding
    # slab, eps_c within 0.003 of the literature value, contact exact (active set: no nodal
    # penetration) and the energy below the flat state on the supercritical branch
    rec, _ = quick_run
    h = np.array([p["h"] for p in rec["branch"]])
    eps = np.array([p["eps"] for p in rec["branch"]])
    lo, hi = rec["fit_h_range"]
    m = (h >= lo * (1 - 1e-9)) & (h <= hi * (1 + 1e-9))
    V = np.column_stack([np.ones(m.sum()), h[m] ** 2, h[m] ** 3])
    resid = eps[m] - V @ np.linalg.lstsq(V, eps[m], rcond=None)[0]
    assert np.max(np.abs(resid)) < 0.02 * np.ptp(eps[m])
    assert rec["alpha_fe"] > 0
    assert abs(rec["eps_c_fe"] - LITERATURE_EPS_C) < 0.003
    assert max(p["max_penetration"] for p in rec["branch"]) < 1e-10
    assert all(p["energy_excess"] < 0 for p in rec["branch"] if p["h"] > 0.02)


def test_quick_sliding_L2_within_10_percent(quick_run):
    # reason: issue 5: with --quick alpha_fe within 10 % of alpha(L = 2) and eps_c_fe within
    # 0.002 of the inner eps_c (measured -7.5 % and 1e-5); the energy per period
    # follows Delta E~ L delta^2 within 5 % (points up to h = 0.07, delta <~ 0.002 from the
    # energy route's threshold; measured -0.7 %)
    rec, _ = quick_run
    assert abs(rec["alpha_fe"] / rec["alpha_theory"] - 1) < 0.10
    assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 0.002
    assert abs(rec["reduced_energy_fe"] / rec["reduced_energy_theory"] - 1) < 0.05


def test_energy_route_on_the_quick_branch(quick_run):
    # reason: (1) envelope theorem: along a branch of equilibria d(Delta E)/d eps equals the
    # reactions' work (energy_slope); where the strain steps (>= 1e-3) dwarf the FE's strain
    # noise (~3e-5, docs/slab_simulations.md), h >= 0.09 (the quick grid's two deepest steps,
    # 5e-3 and 1.1e-2 in strain), finite differences of the recorded energies match the
    # trapezoidal mean of the slopes within 2 % (measured 0.5 % and 0.1 %).
    # (2) The slab crease's dipole strength from that slope, extrapolated to h = 0, is the
    # inner a (cache) within 1 % (measured -0.26 %): the same crease, seen from a periodic cell.
    # (3) The energy-route alpha lies within 5 % of alpha(L = 2) (measured +0.9 %) and its
    # threshold within 2e-5 of the inner eps_c (measured 3e-6).
    rec, _ = quick_run
    b = rec["branch"]
    h = np.array([p["h"] for p in b])
    eps = np.array([p["eps"] for p in b])
    E = np.array([p["energy_excess"] for p in b])
    S = np.array([p["energy_slope"] for p in b])
    fd = np.diff(E) / np.diff(eps)
    mean = 0.5 * (S[1:] + S[:-1])
    big = h[:-1] >= 0.09
    assert big.sum() >= 2
    assert np.max(np.abs(fd[big] / mean[big] - 1)) < 0.02
    assert abs(rec["a_fe_energy"] / rec["a"] - 1) < 0.01
    assert abs(rec["alpha_fe_energy"] / rec["alpha_theory"] - 1) < 0.05
    assert abs(rec["eps_c_fe_energy"] - rec["eps_c"]) < 2e-5


@pytest.mark.slow
def test_full_resolution_sliding_L2_within_3_percent():
    # reason: issue 5: at full resolution alpha within 3 % of alpha(L = 2) and eps_c_fe within
    # 0.002 of the inner eps_c. The energy route is the full-resolution estimate because the
    # direct slope fit carries the contact front's strain steps (~3e-5, docs/slab_simulations.md):
    # measured: energy route +2.1 % (this default mesh, n_seg = 8) and +1.3 %
    # (n_seg = 12), thresholds within 5e-5 / 2e-6 of eps_c; 95 s single-threaded
    from sulcasym.constants import load_cached_constants
    from sulcasym.fe.comparison import run_comparison

    _, rec = run_comparison(SimulationSpec("sliding", 2.0), load_cached_constants())
    assert abs(rec["alpha_fe_energy"] / rec["alpha_theory"] - 1) < 0.03
    assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 0.002
    assert abs(rec["eps_c_fe_energy"] - rec["eps_c"]) < 2e-5


@pytest.mark.slow
@pytest.mark.parametrize("faces", ["one", "both"])
def test_unsupported_slab_L24_is_subcritical(faces):
    # reason: the paper's Fig. 2: both patterns of the free slab at L = 2.4 are subcritical
    r = simulate(SimulationSpec("free", 2.4, faces=faces, quick=True))
    assert r.fit.alpha < 0
    if faces == "both":  # the bottom crease mirrors the top one (point symmetry of the cell)
        for p in r.points:
            assert p.h_bottom == pytest.approx(p.h, rel=1e-3, abs=1e-6)


def test_outputs_of_a_branch(quick_run):
    # reason: the files `sulcasym simulate` writes must carry the documented keys and be
    # readable back (JSON equal to what --json printed, CSV rows = branch points, VTU
    # round-trips through meshio with one point per mesh vertex, PNGs not empty)
    import json

    import meshio

    rec, out = quick_run
    for key in ("alpha_fe", "alpha_theory", "eps_c_fe", "eps_c", "a", "branch", "l_r", "seconds",
                "alpha_fe_energy", "eps_c_fe_energy", "a_fe_energy"):
        assert key in rec
    assert json.loads((out / "result.json").read_text())["alpha_fe"] == rec["alpha_fe"]
    assert len((out / "branch.csv").read_text().splitlines()) == len(rec["branch"]) + 1
    m = meshio.read(out / "sulcus.vtu")
    assert m.points.shape[0] > 1000 and "energy_excess" in m.cell_data
    for png in ("bifurcation.png", "deformed.png"):
        assert (out / png).stat().st_size > 10_000


def test_cli_refuses_both_faces_on_a_supported_slab(tmp_path):
    # reason: the both-faces pattern needs a free bottom; refused before any computation
    import argparse

    from outer.errors import ParameterError
    from sulcasym.cli import simulate as cli_simulate

    p = argparse.ArgumentParser()
    cli_simulate.add_args(p)
    args = p.parse_args(["--support", "sliding", "--L", "2", "--faces", "both", "--out", str(tmp_path),
                         "--eps-c", "0.35", "--a", "-1.1"])
    with pytest.raises(ParameterError):
        cli_simulate.run(args)


def test_quick_branch_follows_the_two_term_law(quick_run):
    # reason: issue 11: at finite depth the energy route's threshold strains follow
    # eps_c + h^2/(2 alpha) + kappa_E h^3 (sulcasym.theory.next_order, no fitted parameter) over the
    # whole fitted range h_lo..0.19, to 4 % of h^2/|alpha| (measured 3.1 %, worst at h_lo, where
    # the mesh's eps_c error of 2e-6 is 3 % of h^2/|alpha|), while the leading-order law alone
    # is off by more than 10 % there (measured 17 % at h = 0.19): the cubic term is needed and
    # is right. The one-parameter alpha (eps_c and kappa_E held) is within 2 % (measured +0.4 %).
    # The far surface moves by the depth-gauge field: (u2 - u_r2)(L/2, 0)/h^2 -> the theory's
    # coefficient within 5 % (measured +2.5 %, h -> 0 intercept on the fit window).
    from sulcasym.fe.fits import relative_residuals
    from sulcasym.theory.next_order import next_order

    rec, _ = quick_run
    th = next_order(rec["L"], rec["support"], rec["faces"])
    h = np.array([p["h"] for p in rec["branch"]])
    eps0 = np.array([p["eps_energy_zero"] for p in rec["branch"]])
    m = h >= rec["fit_h_range"][0] * (1 - 1e-9)
    two = relative_residuals(h[m], eps0[m], rec["eps_c"], th.alpha, th.kappa_energy_route)
    one = relative_residuals(h[m], eps0[m], rec["eps_c"], th.alpha, 0.0)
    assert np.max(np.abs(two)) < 0.04
    assert np.max(np.abs(one)) > 0.10
    assert abs(rec["alpha_fe_constrained_energy"] / th.alpha - 1) < 0.02
    far = np.array([p["far_shift"] for p in rec["branch"]])
    w = m & (h <= 0.1)
    intercept = np.polyfit(h[w], far[w] / h[w] ** 2, 1)[1]
    assert intercept == pytest.approx(th.far_surface_shift_coefficient, rel=0.05)

"""The notebooks that reproduce the paper's figures run end to end in quick mode, write their
figures, and their numbers agree with the theory within the coarse meshes' accuracy."""

import pathlib
import runpy

import matplotlib
import pytest

matplotlib.use("Agg")

NOTEBOOKS = pathlib.Path(__file__).resolve().parents[2] / "notebooks"


def _run(name, tmp_path):
    import matplotlib.pyplot as plt

    try:
        return runpy.run_path(str(NOTEBOOKS / name), init_globals={"QUICK": True, "OUT": tmp_path}, run_name="__main__")
    finally:
        plt.close("all")


# The docs build executes both notebooks once per CI run (.ci/run), with these checks as a hidden
# last cell (docs/_ext/notebook_pages.py, CHECKS), so the default run does not execute them again.
@pytest.mark.slow  # ~40 s; executed and checked by the docs build in CI
def test_fig1_notebook(tmp_path):
    # reason: Fig. 1 a-c must be produced from the package's runs; on the coarse quick meshes
    # (tip ring 1e-3, branch to h = 0.07) the fitted alpha of the sliding slab agrees with the
    # theory within 12 % (measured: -11.7 % at L = 2, -6.5 % at L = 3: the short
    # branch's window sits on the contact front's strain step), the energy-route alpha within
    # 8 % (measured -0.9 %, -5.9 %; the full-resolution 3 % is a benchmark) and eps_c_fe within
    # 0.002 of the inner eps_c (issue 5)
    ns = _run("fig1_sliding_slab.py", tmp_path)
    for f in ("fig1a.png", "fig1b.png", "fig1c.png"):
        assert (tmp_path / f).stat().st_size > 10_000
    for L, rec in ns["records"].items():
        assert rec["alpha_fe"] == pytest.approx(rec["alpha_theory"], rel=0.12), L
        assert rec["alpha_fe_energy"] == pytest.approx(rec["alpha_theory"], rel=0.08), L
        assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 2e-3, L


@pytest.mark.slow  # ~100 s (two free-slab branches and the buckled branch); executed and checked by the docs build
def test_fig2_notebook(tmp_path):
    # reason: Fig. 2 must show both sulcus patterns of the free slab L = 2.4 subcritical
    # (alpha_fe < 0, as the theory and the paper say), and the buckled branch starting at the
    # linear flexural threshold (its first point, at h = 2e-3, lies within 1e-3 of eps_b: the
    # coarse-mesh error of the threshold measured in test_slab_cell is below 1.5e-3) and
    # subcritical too (eps falls as the amplitude grows)
    ns = _run("fig2_unsupported_slab.py", tmp_path)
    assert (tmp_path / "fig2.png").stat().st_size > 10_000
    for faces, rec in ns["records"].items():
        assert rec["alpha_fe"] < 0 and rec["alpha_theory"] < 0, faces
    b = ns["buckled"]
    assert abs(b.points[0].eps - b.eps_buckling) < 1e-3
    assert b.points[-1].eps < b.points[0].eps - 1e-3


@pytest.mark.slow  # ~7 s; executed and checked by the docs build (once per CI run)
def test_growing_cortex_notebook(tmp_path):
    # reason: the grown cortex's diagram must be consistent with its own R*: rows crease first
    # exactly above it and wrinkle first below it, and the minimal wrinkling strain rises with
    # R (to round-off, 1e-12); the figure is drawn
    ns = _run("growing_cortex.py", tmp_path)
    assert (tmp_path / "growing_cortex.png").stat().st_size > 10_000
    for d in ns["diagrams"].values():
        for r in d.rows:
            assert (r.first_instability == "crease") == (r.R > d.R_star), r.R
        e = [r.eps_wrinkle for r in d.rows]
        assert all(b >= a - 1e-12 for a, b in zip(e, e[1:]))
    # the FE records (docs/data/growth_fe) cover both sides; issue 27's limits: alpha within
    # 5 % on the crease side, the growth ratio of the first wrinkle within 1 %
    assert {c[0] for c in ns["checks"]} == {"crease", "wrinkle"}
    for kind, R, L, err in ns["checks"]:
        assert abs(err) < (0.05 if kind == "crease" else 0.01), (kind, R, L, err)

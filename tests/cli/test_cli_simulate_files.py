"""``sulcasym simulate`` loses nothing: the branch is written as it grows, an interrupted or
failed run leaves a readable partial result, and nothing stale from an earlier run survives.

The fast tests replace the FE (``inner.slab.simulation.simulate``) by a stand-in that reports three
branch points through the same per-point callback and then is interrupted or fails, so they
test the files, not the physics; the slow test interrupts a real ``--quick`` run after three
points.
"""

import json

import pytest

from inner import cache as cache_module
from inner.slab import simulation as slab_run
from inner.slab.branch import SlabBranchPoint
from outer.errors import ConvergenceError
from sulcasym.cli import main
from sulcasym.fe.run_files import RunFiles, load_run

HS = (0.05, 0.036, 0.026)


@pytest.fixture
def constants(tmp_path, monkeypatch):
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"eps_c": 0.354, "a": -1.0}))
    monkeypatch.setattr(cache_module, "default_path", lambda: p)


def _point(h):
    return SlabBranchPoint(h=h, eps=0.352 + h**2 / 2.27, energy_excess=-1e-6 * h, energy_slope=-1e-4,
                           eps_energy_zero=0.352, h_bottom=0.0, far_shift=1e-5, n_active=40,
                           max_penetration=0.0, iterations=6, unstable_modes=-1, seconds=4.0)


def _stand_in(then):
    def simulate(spec, progress=None, on_point=None):
        for h in HS:
            on_point(_point(h))
        raise then
    return simulate


def _stale(out):
    out.mkdir()
    (out / "result.json").write_text(json.dumps({"status": "complete", "stale": True}))
    (out / "bifurcation.png").write_bytes(b"old")


SUPPORTS = {"slab": ["--support", "sliding"],
            "film": ["--support", "substrate", "--substrate-modulus", "2", "--substrate-depth", "3"]}


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("then, status, code", [(KeyboardInterrupt(), "interrupted", 130),
                                                (ConvergenceError("no convergence"), "failed", 2)])
def test_interrupted_or_failed_run_leaves_the_partial_branch(then, status, code, support, tmp_path,
                                                             monkeypatch, capsys, constants):
    # reason: one implementation of simulate for every support, a film's run included
    out = tmp_path / "run"
    _stale(out)
    monkeypatch.setattr(slab_run, "simulate", _stand_in(then))
    argv = ["simulate", *SUPPORTS[support], "--L", "2", "--quick", "--out", str(out)]
    assert main(argv) == code
    err = [ln for ln in capsys.readouterr().err.splitlines() if not ln.startswith("[simulate")]
    assert len(err) == 1  # reason: one line, no traceback
    run = load_run(out)
    # reason: every point reported before the interrupt is on disk, in the order traced
    assert run["status"] == status and [p["h"] for p in run["branch"]] == list(HS)
    assert json.loads((out / "result.json").read_text())["n_points"] == len(HS)
    assert "stale" not in run and not (out / "bifurcation.png").exists()  # nothing stale
    assert run["input"]["L"] == 2.0 and run["sulcasym_version"]


def test_branch_csv_is_flushed_point_by_point(tmp_path):
    # reason: a run killed without a chance to clean up (SIGKILL) keeps every point found:
    # the CSV is readable after each point, while result.json still says "running"
    files = RunFiles(tmp_path / "r", {"input": {}})
    files.start()
    for k, h in enumerate(HS, 1):
        files.point(_point(h).__dict__ | {"energy_per_period": -2e-6 * h})
        run = load_run(tmp_path / "r")
        assert run["status"] == "running" and len(run["branch"]) == k
        assert run["branch"][-1]["h"] == h  # the value written is the value read (repr round trip)


@pytest.mark.slow
def test_real_quick_run_interrupted_after_three_points(tmp_path, monkeypatch, capsys):
    # reason: the same with the real FE (about a minute): Ctrl-C arrives after the third point
    original = RunFiles.point

    def point(self, row):
        original(self, row)
        if len(self.points) == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(RunFiles, "point", point)
    out = tmp_path / "run"
    assert main(["simulate", "--support", "sliding", "--L", "2", "--quick", "--out", str(out)]) == 130
    run = load_run(out)
    assert run["status"] == "interrupted" and len(run["branch"]) == 3
    # reason: the points are converged branch points near threshold (eps within 0.01 of eps_c)
    assert all(0 < p["h"] < 0.1 and abs(p["eps"] - 0.3525) < 0.01 for p in run["branch"])

"""The sweep engine (:mod:`sulcasym.sweep`) on a LocalCluster of two workers: results stored
under their content address, resume computes nothing, failures and dead workers become rows,
and one real coarse FE task agrees with the theory."""

import json
import os
import signal
import sys
import time

import cloudpickle
import dask
import distributed  # noqa: F401  (loads its config before dask.config.set below)
import pytest

from sulcasym import sweep
from sulcasym.sweep import run as sweep_run
from sulcasym.constants import InnerConstants, load_cached_constants
from inner.slab.simulation import SimulationSpec

# the workers are separate processes: ship this module's task functions by value
cloudpickle.register_pickle_by_value(sys.modules[__name__])

CONSTANTS = InnerConstants(eps_c=0.3525, a=-1.058, source="test")


def fake_task(spec, constants):
    """A cheap stand-in for a simulation: a record whose numbers are functions of the spec."""
    time.sleep(0.2)
    return {"alpha_fe": 2 * spec.L, "alpha_fe_energy": 2 * spec.L + 0.1, "alpha_theory": 2 * spec.L + 0.05,
            "alpha_fe_window_spread": [2 * spec.L - 0.1, 2 * spec.L + 0.1], "eps_c_fe": constants.eps_c,
            "seconds": 0.05, "branch": [{"h": 0.01, "eps": constants.eps_c}], "pid": os.getpid()}


def failing_task(spec, constants):
    if spec.L == 3.0:
        raise ValueError("refused period L = 3")
    return fake_task(spec, constants)


def killing_task(spec, constants):
    """Kills its own worker: at L = 1 on the first attempt only (a marker file remembers it),
    at L = 2 every time."""
    marker = os.path.join(os.environ["SULCASYM_TEST_MARKERS"], f"L{spec.L:g}")
    if spec.L == 2.0 or (spec.L == 1.0 and not os.path.exists(marker)):
        open(marker, "w").close()
        time.sleep(0.5)  # mid-task
        os.kill(os.getpid(), signal.SIGKILL)
    return fake_task(spec, constants)


def test_grid_from_ranges_and_toml(tmp_path):
    # reason: a range includes its stop, lists keep their order (the scheduling order), repeats go
    assert sweep.parse_periods(["2", "0.5:2:0.5"]) == [2.0, 0.5, 1.0, 1.5]
    f = tmp_path / "s.toml"
    f.write_text('[[grid]]\nsupport = "sliding"\nL = [4.29, "1:2:1"]\n[[grid]]\nsupport = ["bonded"]\n'
                 'L = [2]\nresolution = ["quick", "full"]\n')
    specs = [s for axes in sweep.load_grid_file(f) for s in sweep.SweepGrid(**axes).specs()]
    # reason: grids in file order, each the product of its axes (2 + 1 x 2 resolutions)
    assert [(s.support, s.L, s.quick) for s in specs] == [("sliding", 4.29, False), ("sliding", 1.0, False),
                                                           ("sliding", 2.0, False), ("bonded", 2.0, True),
                                                           ("bonded", 2.0, False)]


@pytest.mark.parametrize("argv, word", [(["--L", "0:1:0.5"], "L = 0.0"), (["--L", "1", "--workers", "0"], "--workers"),
                                        (["--L", "x"], "L = 'x'")])
def test_cli_refuses_bad_input(tmp_path, capsys, argv, word):
    from sulcasym.cli import main

    # reason: invalid input is one sentence naming the parameter, exit status 2, before any cluster
    assert main(["sweep", "--support", "sliding", "--out", str(tmp_path), *argv]) == 2
    assert word in capsys.readouterr().err


def test_plot_from_a_table(tmp_path):
    import pandas as pd

    from sulcasym.plotting.sweep import plot_alpha_sweep

    table = pd.DataFrame({"support": ["sliding"] * 3, "faces": ["one"] * 3, "status": ["ok", "ok", "failed"],
                          "L": [1.0, 2.0, 3.0], "alpha_fe": [2.0, 2.2, None], "alpha_fe_spread_lo": [1.9, 2.1, None],
                          "alpha_fe_spread_hi": [2.1, 2.3, None], "alpha_fe_energy": [2.1, 2.25, None],
                          "alpha_fe_energy_spread_lo": [2.0, 2.2, None], "alpha_fe_energy_spread_hi": [2.2, 2.3, None]})
    plot_alpha_sweep(table, tmp_path / "a.png", load_cached_constants(), n_curve=5)
    # reason: a figure was drawn (a blank 500x400 PNG is ~5 kB)
    assert (tmp_path / "a.png").stat().st_size > 10_000


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    markers = tmp_path_factory.mktemp("markers")
    os.environ["SULCASYM_TEST_MARKERS"] = str(markers)  # inherited by the worker processes
    # one task per worker at a time, and a task is failed after its second worker death, so
    # that the killer's deaths are charged to the killer alone
    with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                          "distributed.scheduler.worker-saturation": 1.0}):
        c = sweep.local_client(2)
    yield c
    cluster = c.cluster
    c.close()
    cluster.close()


def _specs(*Ls):
    return [SimulationSpec("sliding", L, quick=True) for L in Ls]


def test_tiny_sweep_and_resume(client, tmp_path):
    store = sweep.ResultStore(tmp_path / "store")
    specs = _specs(0.5, 1.0, 1.5, 2.0) + _specs(1.0)  # a duplicate is one task
    first = sweep.run_sweep(specs, CONSTANTS, store, client, task=fake_task)
    # reason: four distinct specs, none stored yet, all computed, none failed
    assert (first.tasks, first.ran, first.cached, first.failed) == (4, 4, 0, 0)
    # reason: one worker per process and two workers: both did work (sleeping tasks interleave)
    assert len({e["record"]["pid"] for e in first.entries}) == 2
    # reason: each result file is the content address of its spec (the key) and holds its spec
    for spec, e in zip(specs, first.entries):
        key = sweep.task_key(spec, CONSTANTS, fake_task)
        assert json.loads(store.path(key).read_text())["spec"]["L"] == spec.L
    second = sweep.run_sweep(specs, CONSTANTS, store, client, task=fake_task)
    # reason: resume: everything is in the store, nothing is computed the second time
    assert (second.ran, second.cached) == (0, 4)
    assert [e["record"] for e in second.entries] == [e["record"] for e in first.entries]
    peek = sweep.collect(specs + _specs(9.0), CONSTANTS, store, task=fake_task)
    # reason: collect reads the store only: the four stored, the new period pending
    assert [e["status"] for e in peek.entries] == ["ok"] * 4 + ["pending"] and peek.ran == 0
    # reason: other constants are another content address: recomputed
    other = sweep.run_sweep(specs[:1], InnerConstants(eps_c=0.35, a=-1.0), store, client, task=fake_task)
    assert other.ran == 1
    table = sweep.sweep_table(second.entries)
    csv, parquet = sweep.write_table(table, tmp_path / "out")
    import pandas as pd

    back = pd.read_parquet(parquet)
    # reason: one row per task with the spec and both routes, the same in CSV and Parquet
    assert list(back["L"]) == [0.5, 1.0, 1.5, 2.0] and len(pd.read_csv(csv)) == 4
    assert list(back["alpha_fe_energy"]) == pytest.approx([2 * L + 0.1 for L in back["L"]], abs=1e-12)
    assert list(back["alpha_fe_spread_hi"]) == pytest.approx([2 * L + 0.1 for L in back["L"]], abs=1e-12)


def test_a_failing_task_is_a_row(client, tmp_path):
    store = sweep.ResultStore(tmp_path)
    report = sweep.run_sweep(_specs(2.0, 3.0, 4.0), CONSTANTS, store, client, task=failing_task)
    status = {e["spec"]["L"]: (e["status"], e["error"]) for e in report.entries}
    # reason: the raising task is recorded with its message; the other two finish
    assert status[3.0] == ("failed", "ValueError: refused period L = 3")
    assert status[2.0][0] == status[4.0][0] == "ok" and report.failed == 1
    again = sweep.run_sweep(_specs(2.0, 3.0, 4.0), CONSTANTS, store, client, task=failing_task)
    # reason: a stored failure is a result too (no recompute) unless retry_failed
    assert again.ran == 0
    assert sweep.run_sweep(_specs(3.0), CONSTANTS, store, client, task=failing_task, retry_failed=True).ran == 1


def test_workers_are_single_threaded(client):
    def threads(spec, constants):
        import numpy as np
        import scipy.sparse as sp
        from threadpoolctl import threadpool_info

        try:  # load MKL through PARDISO, as the FE does
            import pypardiso

            pypardiso.spsolve(sp.identity(3, format="csr"), np.ones(3))
        except ImportError:
            pass
        return {"pools": [(p["internal_api"], p["num_threads"]) for p in threadpool_info()],
                "env": os.environ.get("MKL_NUM_THREADS")}

    out = client.submit(sweep_run._execute, threads, _specs(1.0)[0], CONSTANTS, pure=False).result()
    # reason: every BLAS/OpenMP pool the worker loaded (MKL included) runs one thread
    assert out["record"]["pools"] and all(n == 1 for _, n in out["record"]["pools"]), out
    assert out["record"]["env"] == "1"


def test_one_real_coarse_task(client, tmp_path):
    # the coarse branch of the Fig. 1 notebook's quick mode (tip ring 1e-3, branch to h = 0.07)
    # at L = 1: about as costly as one of that notebook test's two simulations
    spec = SimulationSpec("sliding", 1.0, quick=True, r_min=1e-3, h_max=0.07)
    report = sweep.run_sweep([spec], load_cached_constants(), sweep.ResultStore(tmp_path), client)
    e = report.entries[0]
    assert e["status"] == "ok", e["error"]
    rec = e["record"]
    # reason: the simulate record with its branch comes back through the store (measured in
    # one process: 8 branch points, alpha_fe +14.9 % and the energy route +6.3 %
    # of the theory's 0.685, the coarse branch's fit window sitting on the contact front's
    # strain step); eps_c_fe within the notebook test's 2e-3 of the inner eps_c
    assert len(rec["branch"]) >= 6
    assert rec["alpha_fe"] == pytest.approx(rec["alpha_theory"], rel=0.25)
    assert rec["alpha_fe_energy"] == pytest.approx(rec["alpha_theory"], rel=0.12)
    assert abs(rec["eps_c_fe"] - rec["eps_c"]) < 2e-3


def test_killed_worker_is_retried(client, tmp_path):
    # last in this module: the nanny restarts the killed worker, which takes a few seconds
    report = sweep.run_sweep(_specs(0.5, 1.0), CONSTANTS, sweep.ResultStore(tmp_path), client, task=killing_task)
    rows = sweep.sweep_table(report.entries)
    # reason: no lost and no duplicate rows: one per task, each key once
    assert sorted(rows["L"]) == [0.5, 1.0] and rows["key"].is_unique
    # reason: L = 1 killed its worker once and was retried on another (allowed-failures = 1)
    assert list(rows["status"]) == ["ok", "ok"]


@pytest.mark.slow
def test_killed_worker_is_recorded(client, tmp_path):
    # slow: two worker restarts (~10-50 s on a loaded machine)
    report = sweep.run_sweep(_specs(2.0), CONSTANTS, sweep.ResultStore(tmp_path), client, task=killing_task)
    rows = sweep.sweep_table(report.entries)
    # reason: L = 2 kills every worker it runs on: after the second death it is a failed row
    assert len(rows) == 1 and rows["status"][0] == "failed"
    assert "KilledWorker" in rows["error"][0]


def test_a_sweep_run_is_silent_on_stderr_without_v(tmp_path, monkeypatch, capfd):
    # reason (issue 26): library logging, Dask's included, is silent without -v, and no
    # dashboard is served unless --dashboard asks; with -v the package's progress lines show
    from sulcasym.cli import main
    from sulcasym.sweep import run as sweep_run

    monkeypatch.setattr(sweep_run, "simulate_task", fake_task)
    argv = ["sweep", "--support", "sliding", "--L", "2", "--quick", "--workers", "1"]
    assert main(argv + ["--out", str(tmp_path / "a")]) == 0
    out, err = capfd.readouterr()
    assert err == "", err
    assert "1 task: 1 ran" in out
    assert main(argv + ["--out", str(tmp_path / "b"), "-v"]) == 0
    assert "INFO sulcasym" in capfd.readouterr().err

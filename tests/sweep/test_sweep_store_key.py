"""A sweep store written before the package's layout changed is still found: the content
address of a task must not hash a module path that moved (the default task's name is pinned).

The two keys below were computed by the tree before the layout change (``sulcasym.sweep`` a
single module) for these specs and constants: they are the contract with every store on disk,
so they are written out, not recomputed."""

from inner.slab.simulation import SimulationSpec
from sulcasym.constants import InnerConstants
from sulcasym.sweep import DEFAULT_TASK_NAME, ResultStore, collect, simulate_task, task_key

CACHE = InnerConstants(eps_c=0.35252458177541046, a=-1.057975476767654, b=-0.38244714443031236)
KEYS = {
    (SimulationSpec(support="sliding", L=2.0, quick=True), CACHE):
        "bc15bd4cbb09f9cfb39e8eb204028a9bda721828df90600f18a2569281211a16",
    (SimulationSpec(support="free", L=2.4, faces="both"), InnerConstants(eps_c=0.35, a=-1.0)):
        "1890fb59cfaf68c8c93ce760c3910cc3bd10afe7cdb85f15a8ea5ba78472c624",
}


def test_task_keys_are_those_of_stores_written_before():
    # reason: a changed key silently recomputes every task of an existing store
    for (spec, constants), key in KEYS.items():
        assert task_key(spec, constants) == key
        assert task_key(spec, constants, simulate_task) == key  # the task given explicitly


def test_the_default_task_name_is_pinned_not_its_module_path():
    # reason: the module of simulate_task moved (sulcasym.sweep -> sulcasym.sweep.run); the
    # hashed name must not follow it
    assert DEFAULT_TASK_NAME == "sulcasym.sweep.simulate_task"
    assert simulate_task.__module__ != DEFAULT_TASK_NAME.rpartition(".")[0]


def test_an_old_store_entry_is_collected(tmp_path):
    # reason: the end-to-end property: an entry under the old key is found, not 'pending'
    (spec, constants), key = next(iter(KEYS.items()))
    store = ResultStore(tmp_path)
    store.put(key, {"key": key, "spec": {}, "status": "ok", "error": None, "record": {"alpha_fe": 2.2}})
    report = collect([spec], constants, store)
    assert report.cached == 1 and report.entries[0]["record"]["alpha_fe"] == 2.2

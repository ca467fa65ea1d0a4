"""Failed iterations keep their history in records (outer.errors.convergence_chain)."""

import json

from outer.errors import ConvergenceError, convergence_chain
from sulcasym.sweep import run as sweep_run
from sulcasym.cli.common import emit_error
from sulcasym.constants import InnerConstants
from inner.slab.simulation import SimulationSpec


def _retry_then_fail(spec, constants):
    """A task whose solve fails, is retried, and fails again (as the slab branch tracer does)."""
    first = [{"iter": i, "res": 1e-7 / (i + 1), "alpha": 0.5, "full_inc": None} for i in range(40)]
    try:
        raise ConvergenceError("Newton did not converge in 25 iterations (res 2.45e-08)", first)
    except ConvergenceError:
        raise ConvergenceError("Newton did not converge in 25 iterations (res 2.53e-08)",
                               [{"iter": 0, "res": float("nan"), "inc": float("inf")}])


def test_a_failed_task_keeps_both_histories():
    out = sweep_run._execute(_retry_then_fail, SimulationSpec(support="sliding", L=2.0, quick=True),
                         InnerConstants(eps_c=0.3525, a=-1.058, source="test"))
    chain = out["convergence"]
    # reason: the retry's failure comes first, the first failure (its context) after it, each
    # with its message and at most the last 30 entries; NaN and inf become strings (JSON has
    # neither), so the record serialises
    assert out["status"] == "failed" and [c["message"][-14:] for c in chain] == ["(res 2.53e-08)", "(res 2.45e-08)"]
    assert len(chain[1]["history"]) == 30 and chain[1]["history"][-1]["iter"] == 39
    assert chain[0]["history"][0]["res"] == "nan" and chain[0]["history"][0]["inc"] == "inf"
    json.dumps(out)


def test_other_failures_have_no_chain():
    # reason: only convergence failures carry a history; a plain error adds no key
    def bad(spec, constants):
        raise ValueError("no")

    out = sweep_run._execute(bad, SimulationSpec(support="sliding", L=2.0, quick=True), InnerConstants(eps_c=0.3525, a=-1.058))
    assert out["status"] == "failed" and "convergence" not in out
    assert convergence_chain(ValueError("x")) == []


def test_cli_json_error_carries_the_history(capsys):
    exc = ConvergenceError("did not converge", [{"iter": 3, "res": 2.5e-8}])
    assert emit_error("simulate", str(exc), None, True, convergence_chain(exc)) == 2
    out = json.loads(capsys.readouterr().out)
    # reason: with --json the error object has the failed iterations
    assert out["convergence"] == [{"message": "did not converge", "history": [{"iter": 3, "res": 2.5e-8}]}]

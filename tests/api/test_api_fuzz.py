"""The public Python API, fuzzed: every function and constructor, given a wrong value for one
argument, raises :class:`ParameterError` naming that argument, or accepts the value as the
command line would (and then answers exactly as for the plain value).

The valid call of each target is fixed (:func:`targets`); one argument at a time is replaced
by a value drawn from a battery (``None``, sets, lists, dicts, 0-d arrays, NumPy scalars and
bools, the strings ``"2"``, ``""``, ``"nan"``, NaN, +-inf, 0, negative, huge, tiny, complex,
nested lists) and from hypothesis' generators. What must happen is decided by the value's type
alone (:func:`expect`): a value equal to the valid one (``np.float64(2.0)``, ``np.array(2.0)``,
``2`` for ``2.0``, ``np.str_``, ``Path``) is accepted with the same result; a value of the wrong
type (a bool or string where a number is expected, a set where a sequence is, a float where a
count is, NaN) is refused; any other value (a number out of range, a string not among the
choices) is refused or accepted. Refused means :class:`ParameterError` whose ``parameter`` names
the argument; never another exception, never a NumPy warning (they are errors here).

Targets that start FE work (``simulate``, ``run_comparison``, ``buckled_branch``,
``phase_diagram``, ``compare``) have the work replaced by a trap: a refused value must be refused
before the trap is reached, and within :data:`REFUSE_SECONDS`; an accepted one reaches it.

The default profile runs the battery (about 3300 calls) and 50 generated values per target, in
about 10 s on one core; the ``slow`` test runs 20000 generated values over all targets (about
75 s). The failures the fuzzer found are kept in :data:`REGRESSIONS`, one line of reason each.
"""

from __future__ import annotations

import inspect
import json
import math
import numbers
import os
import re
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sulcasym
from inner.slab import buckled as buckled_module
from inner.slab import simulation as simulation_module
from outer.errors import ParameterError
from outer.substrate import Substrate
from sulcasym.theory import phase_diagram as phase_module

C = sulcasym.InnerConstants(eps_c=0.354, a=-1.0)  # explicit test constants (alpha ~ 1/a)
REFUSE_SECONDS = 2.0


class WorkStarted(Exception):
    """Raised by the trap that replaces the FE work of a heavy target."""


class Trap:
    """An object every attribute of which is the start of work."""

    def __getattr__(self, name):
        raise WorkStarted(name)


def _trap(*args, **kwargs):
    raise WorkStarted("work started")


# -- the arguments and what they accept ------------------------------------------------------

@dataclass(frozen=True)
class Arg:
    """One argument: its kind (what a valid value is), whether ``None`` is valid, the names
    ``ParameterError.parameter`` may carry for it (default: its own name) and, for a sequence,
    the kind of its elements and whether it may be empty."""

    kind: str
    optional: bool = False
    names: tuple = ()
    element: str = "real"
    empty_ok: bool = False
    cls: type | None = None
    length: int | None = None


@dataclass(frozen=True)
class Target:
    """A public callable, its valid call, its arguments, and the work a heavy one starts."""

    name: str
    func: object
    valid: dict
    args: dict
    traps: tuple = ()  # (module, attribute) replaced by the trap
    heavy: bool = False  # starts FE work when its arguments are valid


REAL = Arg("real")
INT = Arg("int")
FLAG = Arg("flag")
CONSTANTS = Arg("object", optional=True, cls=sulcasym.InnerConstants)
SUPPORT = Arg("support")
CHOICE = Arg("choice")
CALLBACK = Arg("callable", optional=True)


def _toml(tmp: Path) -> Path:
    p = tmp / "grid.toml"
    p.write_text('support = ["sliding"]\nL = [2.0, "1:2:1"]\n')
    return p


def _cache(tmp: Path) -> Path:
    p = tmp / "constants.json"
    p.write_text(json.dumps({"eps_c": 0.354, "a": -1.0, "b": 1.0, "uncertainty": {"a": 0.01}}))
    return p


def _fake_result():
    return simulation_module.SimulationResult(spec=Trap(), points=Trap(), fit=Trap(),
                                              fit_energy=Trap(), grid=Trap(), cell=Trap(), states={})


def targets(tmp: Path) -> dict[str, Target]:
    """The targets, with the files some of them read in ``tmp``."""
    from outer.pattern import Pattern
    from outer.problem import Problem
    from sulcasym import sweep

    sliding = sulcasym.Problem("sliding")
    spec = sulcasym.SimulationSpec("sliding", 2.0)
    t = [
        Target("alpha", sulcasym.alpha, dict(L=2.0, support="sliding", faces="one", constants=C,
                                             loading="compression"),
               dict(L=REAL, support=SUPPORT, faces=CHOICE, constants=CONSTANTS, loading=CHOICE)),
        Target("reduced_energy", sulcasym.reduced_energy,
               dict(L=2.0, support="sliding", faces="one", constants=C, loading="compression"),
               dict(L=REAL, support=SUPPORT, faces=CHOICE, constants=CONSTANTS, loading=CHOICE)),
        Target("alpha_curve", sulcasym.alpha_curve,
               dict(Ls=[1.0, 2.0], support="sliding", faces="one", constants=C, loading="compression"),
               dict(Ls=Arg("sequence"), support=SUPPORT, faces=CHOICE, constants=CONSTANTS,
                    loading=CHOICE)),
        Target("select_wavelength", sulcasym.select_wavelength,
               dict(support="sliding", faces="one", constants=C, L_range=(1.0, 4.0), n_grid=5,
                    windows=None, loading="compression"),
               dict(support=SUPPORT, faces=CHOICE, constants=CONSTANTS, loading=CHOICE,
                    L_range=Arg("sequence", optional=True, length=2,
                                names=("L_range", "L_min", "L_max")),
                    n_grid=INT,
                    windows=Arg("sequence", optional=True, element="pair"))),
        Target("longest_stable_period", sulcasym.longest_stable_period,
               dict(support="free", eps=0.3), dict(support=CHOICE, eps=REAL)),
        Target("linear_thresholds", sulcasym.linear_thresholds,
               dict(L=2.0, support="sliding", harmonics=2, loading="compression", material="neo-hookean"),
               dict(L=REAL, support=SUPPORT, harmonics=INT, loading=CHOICE, material=CHOICE)),
        Target("phase_diagram", sulcasym.phase_diagram, dict(ratios=(2.0,), depth=None, constants=C,
                                                             loading="compression"),
               dict(ratios=Arg("sequence", names=("ratios", "substrate_modulus")),
                    depth=Arg("real", optional=True, names=("depth", "substrate_depth")),
                    constants=CONSTANTS, loading=CHOICE),
               traps=((phase_module, "phase_row"),), heavy=True),
        Target("InnerConstants", sulcasym.InnerConstants,
               dict(eps_c=0.354, a=-1.0, b=1.0, source="user", uncertainty={"a": 0.01}, kappa3=2.3,
                    lambda4=8.5),
               dict(eps_c=REAL, a=REAL, b=Arg("real_nan"), source=Arg("text"),
                    uncertainty=Arg("mapping"), kappa3=Arg("real_nan"), lambda4=Arg("real_nan"))),
        Target("load_cached_constants", sulcasym.load_cached_constants,
               dict(path=str(_cache(tmp))),
               dict(path=Arg("path", optional=True, names=("path", "constants")))),
        Target("compare", sulcasym.compare,
               dict(result=_fake_result(), constants=C, h_energy=0.07),
               dict(result=Arg("object", cls=simulation_module.SimulationResult), constants=Arg(
                   "object", cls=sulcasym.InnerConstants), h_energy=REAL),
               heavy=True),  # the trap is the fake result itself
        Target("run_comparison", sulcasym.run_comparison,
               dict(spec=spec, constants=C, progress=None, on_point=None),
               dict(spec=Arg("object", cls=simulation_module.SimulationSpec),
                    constants=Arg("object", cls=sulcasym.InnerConstants),
                    progress=CALLBACK, on_point=CALLBACK),
               traps=((simulation_module, "simulate"),), heavy=True),
        Target("simulation_spec", sulcasym.simulation_spec,
               dict(problem=sliding, L=2.0, constants=None, quick=True, stability_every=0, l_r=0.0),
               dict(problem=Arg("object", cls=Problem), L=REAL, constants=CONSTANTS, quick=FLAG,
                    stability_every=INT, l_r=REAL)),
        Target("Problem", Problem, dict(support="sliding", faces="one", loading="compression",
                                        material="neo-hookean"),
               dict(support=SUPPORT, faces=CHOICE, loading=CHOICE, material=CHOICE)),
        Target("Pattern", Pattern, dict(support="sliding", L=2.0, faces="one", loading="compression"),
               dict(support=SUPPORT, L=REAL, faces=CHOICE, loading=CHOICE)),
        Target("Substrate", Substrate, dict(modulus=2.0, depth=3.0),
               dict(modulus=Arg("real", names=("modulus", "substrate_modulus")),
                    depth=Arg("real", optional=True, names=("depth", "substrate_depth")))),
        Target("SimulationSpec", sulcasym.SimulationSpec,
               dict(support="sliding", L=2.0, faces="one", quick=True, eps_nucleate=0.37,
                    h_fit=(0.012, 0.1), fit_order=2, h_max=0.25, n_seg=6, r_min=1e-4, aspect=1.0,
                    stability_every=0, l_r=0.0),
               dict(support=CHOICE, L=REAL, faces=CHOICE, quick=FLAG,
                    eps_nucleate=Arg("real", optional=True),
                    h_fit=Arg("sequence", optional=True, length=2, names=("h_fit", "h_max")),
                    fit_order=INT, h_max=REAL,
                    n_seg=Arg("int", optional=True),
                    r_min=Arg("real", optional=True), aspect=REAL, stability_every=INT, l_r=REAL)),
        Target("SimulationSpec(film)", sulcasym.SimulationSpec,
               dict(support="bonded", L=2.0, substrate=(2.0, 3.0)),
               dict(substrate=Arg("sequence", optional=True, length=2,
                                  names=("substrate", "substrate_modulus", "substrate_depth")))),
        Target("SimulationSpec(growth)", sulcasym.SimulationSpec,
               dict(support="bonded", L=2.0, substrate=(2.0, 3.0), loading="growth", depth_strain=0.35),
               dict(loading=Arg("choice", names=("loading", "depth_strain")),
                    depth_strain=Arg("real", names=("depth_strain",)))),
        Target("simulate", sulcasym.simulate, dict(spec=spec, progress=None, on_point=None),
               dict(spec=Arg("object", cls=simulation_module.SimulationSpec), progress=CALLBACK,
                    on_point=CALLBACK),
               traps=((simulation_module, "SlabCell"),), heavy=True),
        Target("BuckledSpec", sulcasym.BuckledSpec,
               dict(L=2.4, h_min=2e-3, h_max=0.1, n_points=20, n_seg=8, r_min=3e-2,
                    max_halvings=3),
               dict(L=REAL, h_min=REAL, h_max=Arg("real", names=("h_max", "h_min")), n_points=INT,
                    n_seg=INT, r_min=REAL,
                    max_halvings=INT)),
        Target("buckled_branch", sulcasym.buckled_branch,
               dict(spec=sulcasym.BuckledSpec(2.4), progress=None),
               dict(spec=Arg("object", cls=sulcasym.BuckledSpec), progress=CALLBACK),
               traps=((buckled_module, "SlabCell"),), heavy=True),
        Target("SweepGrid", sweep.SweepGrid,
               dict(support=("sliding",), faces=("one",), L=(2.0,), resolution=("full",),
                    l_r=(0.0,)),
               dict(support=Arg("sequence", element="choice"),
                    faces=Arg("sequence", element="choice"),
                    L=Arg("sequence"), resolution=Arg("sequence", element="choice"),
                    l_r=Arg("sequence"))),
        Target("SweepGrid(film)", sweep.SweepGrid,
               dict(support=("substrate",), L=(2.0,), substrate_modulus=(2.0,),
                    substrate_depth=(3.0,)),
               dict(substrate_modulus=Arg("sequence"), substrate_depth=Arg("sequence"))),
        Target("parse_periods", sweep.parse_periods, dict(items=["2", "1:2:1", 3.0]),
               dict(items=Arg("sequence", element="item", names=("items", "L")))),
        Target("load_grid_file", sweep.load_grid_file, dict(path=str(_toml(tmp))),
               dict(path=Arg("path", names=("path", "spec")))),
    ]
    return {x.name: x for x in t}


#: Names of ``sulcasym.__all__`` that are not fuzzed, and why.
EXCLUDED = {
    "__version__": "a string, not a callable",
    "SulcasymError": "an exception class", "ParameterError": "an exception class",
    "ConvergenceError": "an exception class", "NoSelection": "an exception class (a search result)",
    "PatternResult": "a result record, built by alpha() from validated inputs",
    "WavelengthResult": "a result record, built by select_wavelength()",
    "LinearThresholds": "a result record, built by linear_thresholds()",
    "SimulationResult": "a result record, built by simulate()",
    "BuckledResult": "a result record, built by buckled_branch()",
}


# -- what a value must do --------------------------------------------------------------------

def _is_bool(x) -> bool:
    return isinstance(x, (bool, np.bool_))


def _real_like(x) -> bool:
    """A real number the CLI could have parsed (no bool), a NumPy scalar or 0-d array of one."""
    if isinstance(x, np.ndarray):
        return x.ndim == 0 and x.dtype.kind in "fiu"
    return isinstance(x, numbers.Real) and not _is_bool(x)


def _int_like(x) -> bool:
    if isinstance(x, np.ndarray):
        return x.ndim == 0 and x.dtype.kind in "iu"
    return isinstance(x, numbers.Integral) and not _is_bool(x)


def _same(x, v) -> bool:
    """``x`` is the valid value ``v`` in another type the CLI would not tell apart."""
    if isinstance(v, bool):
        return _is_bool(x) and bool(x) == v
    if isinstance(v, str):
        return isinstance(x, str) and str(x) == v
    if isinstance(v, int):
        return _int_like(x) and int(x) == v
    if isinstance(v, float):
        return _real_like(x) and float(x) == v and math.copysign(1, float(x)) == math.copysign(1, v) and (isinstance(x, (float, int, np.float64, np.integer))
                                                    or (isinstance(x, np.ndarray) and x.dtype != np.float32))
    if isinstance(v, (list, tuple)):
        return (isinstance(x, (list, tuple)) or (isinstance(x, np.ndarray) and x.ndim == 1)) \
            and len(x) == len(v) and all(_same(a, b) for a, b in zip(x, v))
    if isinstance(v, dict):
        return isinstance(x, dict) and x.keys() == v.keys() and all(_same(x[k], v[k]) for k in v)
    return x is v


def _sequence_like(x) -> bool:
    return isinstance(x, (list, tuple)) or (isinstance(x, np.ndarray) and x.ndim == 1)


def _element(kind: str, x) -> str:
    """``'refuse'`` or ``'either'`` for one element of a sequence argument."""
    if kind == "choice":
        return "either" if isinstance(x, str) else "refuse"
    if kind == "pair":
        return "either" if _sequence_like(x) and len(x) == 2 and all(map(_real_like, x)) else "refuse"
    if kind == "item":  # a period or the text of one or of a range
        if isinstance(x, str):
            return "either"
    if not _real_like(x):
        return "refuse"
    return "either" if math.isfinite(float(x)) else "refuse"


def expect(arg: Arg, value, valid) -> str:
    """``'accept'`` (with the valid call's result), ``'refuse'`` or ``'either'``."""
    if value is None:  # valid where optional, but another value than the valid one
        return "either" if arg.optional else "refuse"
    if _same(value, valid):
        return "accept"
    k = arg.kind
    if k in ("real", "real_nan"):
        if not _real_like(value):
            return "refuse"
        x = float(value)
        if math.isnan(x):
            return "either" if k == "real_nan" else "refuse"
        return "either" if math.isfinite(x) else "refuse"
    if k == "int":
        return "either" if _int_like(value) else "refuse"
    if k == "flag":
        return "either" if _is_bool(value) else "refuse"
    if k in ("choice", "support"):
        if k == "support" and isinstance(value, sulcasym.Substrate):
            return "either"
        return "either" if isinstance(value, str) else "refuse"
    if k == "text":
        return "either" if isinstance(value, str) else "refuse"
    if k == "path":
        if isinstance(value, os.PathLike) and os.fspath(value) == valid:
            return "accept"
        return "either" if isinstance(value, (str, os.PathLike)) else "refuse"
    if k == "object":
        return "either" if isinstance(value, arg.cls) else "refuse"
    if k == "callable":
        return "either" if callable(value) else "refuse"
    if k == "mapping":
        if not isinstance(value, dict):
            return "refuse"
        return "either" if all(x is None or (_real_like(x) and not math.isinf(float(x)))
                               for x in value.values()) else "refuse"
    if k == "sequence":
        if not _sequence_like(value):
            return "refuse"
        if arg.length is not None and len(value) != arg.length:
            return "refuse"
        if len(value) == 0 and not arg.empty_ok:
            return "refuse"
        return "refuse" if any(_element(arg.element, x) == "refuse" for x in value) else "either"
    raise AssertionError(f"unknown kind {k}")


# -- the values -------------------------------------------------------------------------------

def battery(valid) -> list:
    """Wrong (and equivalent) values for an argument whose valid value is ``valid``."""
    v = valid if _real_like(valid) else 2.0
    out = [None, {v}, [v], {}, (), [[v]], np.array(v), np.float64(v), np.float32(v), np.int64(2),
           np.array(2), np.bool_(True), True, False, "2", "", "nan", "sliding", math.nan, math.inf,
           -math.inf, 0, 0.0, -1, -abs(v), 1e300, -1e300, 1e-300, 2 + 0j, np.ones((1, 1)), object(),
           b"2", frozenset({1.0}), np.str_("one")]
    if isinstance(valid, (list, tuple)) and valid:
        out += [list(valid), tuple(valid), np.array(valid, dtype=object), set(valid) if all(
            map(_hashable, valid)) else None, list(valid) + [True], list(valid) + ["x"],
            list(valid) + [math.nan], [list(valid)], list(valid)[:1] * 3, np.array(valid) if all(
                map(_real_like, valid)) else None]
    elif valid is not None:
        out += [np.array([valid]) if _real_like(valid) else [valid], (valid,)]
        if isinstance(valid, str):
            out += [np.str_(valid), valid.upper(), valid + " "]
        if isinstance(valid, (str, os.PathLike)):
            out += [Path(valid)]
    return out


def _hashable(x) -> bool:
    try:
        hash(x)
    except TypeError:
        return False
    return True


scalars = st.one_of(
    st.none(), st.booleans(), st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10**30, 10**30), st.text(max_size=5), st.complex_numbers(max_magnitude=1e6),
    st.floats(allow_nan=True, allow_infinity=True).map(np.float64),
    st.floats(-1e6, 1e6).map(np.array), st.integers(-10**6, 10**6).map(np.int64),
    st.booleans().map(np.bool_), st.sampled_from(["sliding", "one", "both", "free", "1:2:1", "0:1e9:1e-9"]),
)
anything = st.one_of(scalars, st.lists(scalars, max_size=3), st.lists(scalars, max_size=3).map(tuple),
                     st.frozensets(st.floats(allow_nan=False), max_size=2).map(set),
                     st.dictionaries(st.text(max_size=2), scalars, max_size=2))


# -- calling a target with one value replaced -------------------------------------------------

def call(target: Target, arg: str, value):
    """``target`` with ``arg = value``: ``('ok', result)``, ``('refused', exc)``,
    ``('work', exc)`` (a heavy target reached its trap) or an assertion error."""
    kwargs = {**target.valid, arg: value}
    saved = [(m, a, getattr(m, a)) for m, a in target.traps]
    t0 = time.perf_counter()
    try:
        for m, a, _ in saved:
            setattr(m, a, _trap)
        with warnings.catch_warnings(), np.errstate(divide="raise", over="raise", invalid="raise"):
            warnings.simplefilter("error")
            result = target.func(**kwargs)
    except WorkStarted as exc:
        return "work", exc
    except ParameterError as exc:
        return "refused", exc
    except Exception as exc:  # noqa: BLE001 - the property under test
        raise AssertionError(f"{target.name}({arg}={value!r}) raised {type(exc).__name__}: {exc}") from exc
    finally:
        for m, a, f in saved:
            setattr(m, a, f)
        seconds = time.perf_counter() - t0
    if target.heavy:
        assert seconds < REFUSE_SECONDS, f"{target.name}({arg}={value!r}) took {seconds:.1f} s"
    return "ok", result


_VALID_RESULTS: dict = {}


def check(target: Target, arg: str, value) -> str:
    """Call and assert the property; returns what happened."""
    a = target.args[arg]
    want = expect(a, value, target.valid.get(arg, _default(target, arg)))
    outcome, out = call(target, arg, value)
    shown = f"{target.name}({arg}={value!r})"
    if outcome == "refused":
        # a value of the wrong type must be named as the argument it was given for; a value
        # of the right type may be refused with another (a period valid alone can lie in a
        # range with a pole, a valid support can refuse the faces)
        names = a.names or (arg,)
        if want == "either":
            names = tuple(n for k, b in target.args.items() for n in (b.names or (k,)))
        p = out.parameter
        assert isinstance(p, str) and p, f"{shown}: ParameterError without .parameter: {out}"
        assert any(re.search(rf"(^|\.){re.escape(n)}($|[.\[])", p) for n in names), \
            f"{shown}: ParameterError names {p!r}, not {names}: {out}"
        assert str(out) and "\n" not in str(out), f"{shown}: not one sentence: {out!r}"
        assert want != "accept", f"{shown} was refused, the CLI accepts it: {out}"
        return "refused"
    assert want != "refuse", f"{shown} was accepted ({outcome}); it must be refused"
    if outcome == "ok" and want == "accept":
        key = target.name
        if key not in _VALID_RESULTS:
            _VALID_RESULTS[key] = call(target, arg, target.valid.get(arg, _default(target, arg)))[1]
        assert repr(out) == repr(_VALID_RESULTS[key]), f"{shown}: another result than the plain value's"
    return "accepted"


def _default(target: Target, arg: str):
    p = inspect.signature(target.func).parameters.get(arg)
    return None if p is None or p.default is inspect.Parameter.empty else p.default


@pytest.fixture(scope="module")
def all_targets(tmp_path_factory):
    return targets(tmp_path_factory.mktemp("api"))


# -- the properties ---------------------------------------------------------------------------

def test_every_public_callable_is_a_target_or_excluded(tmp_path):
    # reason: a public name added later must be fuzzed or excluded with a reason, not forgotten
    names = {t.func.__name__ for t in targets(tmp_path).values()}
    for name in sulcasym.__all__:
        obj = getattr(sulcasym, name)
        if name in EXCLUDED:
            continue
        assert callable(obj) and name in names, f"sulcasym.{name} is neither fuzzed nor excluded"


def test_every_argument_is_fuzzed(tmp_path):
    # reason: an argument not listed is never replaced, so its validation is never tested
    skip = {("simulation_spec", "options"), ("SimulationSpec", "substrate"),  # the film's targets
            ("SimulationSpec", "loading"), ("SimulationSpec", "depth_strain"),  # the grown film's
            ("SweepGrid", "substrate_modulus"), ("SweepGrid", "substrate_depth")}
    for t in targets(tmp_path).values():
        if t.name.endswith(")"):
            continue
        for arg in inspect.signature(t.func).parameters:
            if (t.name, arg) not in skip:
                assert arg in t.args, f"{t.name}: argument {arg!r} is not fuzzed"


TARGET_NAMES = [
    "alpha", "reduced_energy", "alpha_curve", "select_wavelength", "longest_stable_period",
    "linear_thresholds", "phase_diagram", "InnerConstants", "load_cached_constants", "compare",
    "run_comparison", "simulation_spec", "Problem", "Pattern", "Substrate", "SimulationSpec",
    "SimulationSpec(film)", "SimulationSpec(growth)", "simulate", "BuckledSpec", "buckled_branch", "SweepGrid",
    "SweepGrid(film)", "parse_periods", "load_grid_file"]


@pytest.mark.parametrize("name", TARGET_NAMES)
def test_battery(all_targets, name):
    # reason: the fixed wrong values of the issue (None, sets, 0-d arrays, NumPy scalars and
    # bools, "2", "", "nan", NaN, +-inf, 0, negative, huge, tiny, complex), one argument at a
    # time, each refused with the argument named or accepted as the CLI accepts it
    t = all_targets[name]
    for arg in t.args:
        for value in battery(t.valid.get(arg, _default(t, arg))):
            check(t, arg, value)


QUICK = settings(max_examples=50, deadline=None, database=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                        HealthCheck.function_scoped_fixture])


@pytest.mark.parametrize("name", TARGET_NAMES)
@QUICK
@given(data=st.data())
def test_generated_values(all_targets, name, data):
    # reason: what no list names: hypothesis' floats, integers, text, NumPy scalars, nested
    # and mixed sequences, in any argument
    t = all_targets[name]
    arg = data.draw(st.sampled_from(sorted(t.args)), label="argument")
    check(t, arg, data.draw(anything, label=arg))


@pytest.mark.slow
@settings(max_examples=20000, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_generated_values_long(all_targets, data):
    # reason: the long profile of the same property over every target
    t = all_targets[data.draw(st.sampled_from(TARGET_NAMES), label="target")]
    arg = data.draw(st.sampled_from(sorted(t.args)), label="argument")
    check(t, arg, data.draw(st.one_of(anything, st.sampled_from(
        battery(t.valid.get(arg, _default(t, arg))))), label=arg))


# -- the failures found, kept --------------------------------------------------------------------

#: (target, argument, value, what happened before the fix): one case of each defect the
#: battery (1523 of its 3342 calls failed) and hypothesis found.
REGRESSIONS = [
    # objects and callbacks not checked: an AttributeError, or the FE started first
    ("compare", "result", None, "AttributeError: 'NoneType' object has no attribute 'spec'"),
    ("compare", "constants", None, "not checked: the comparison went on with constants=None"),
    ("compare", "h_energy", "0.07", "not checked: the comparison went on with a string depth"),
    ("run_comparison", "spec", None, "AttributeError: 'NoneType' object has no attribute 'L'"),
    ("run_comparison", "progress", [2.0], "a list as progress: the FE started, TypeError later"),
    ("simulate", "spec", {}, "AttributeError: 'dict' object has no attribute 'support'"),
    ("simulate", "on_point", 2.0, "a number as on_point: the FE started, TypeError later"),
    ("buckled_branch", "spec", None, "AttributeError: 'NoneType' object has no attribute 'L'"),
    ("buckled_branch", "progress", "x", "a string as progress: the FE started, TypeError later"),
    ("simulation_spec", "problem", "sliding", "AttributeError: 'str' object has no attribute 'substrate'"),
    ("phase_diagram", "constants", {}, "not checked: the rows started, AttributeError later"),
    # fields of the FE specs not checked: accepted here, failing inside the FE (or never)
    ("simulation_spec", "quick", "no", "accepted: the string read as True, a full run ran quick"),
    ("SimulationSpec", "quick", None, "accepted: None read as a full-resolution run"),
    ("SimulationSpec", "h_max", None, "accepted: the depth grid failed inside the FE"),
    ("SimulationSpec", "n_seg", [6], "accepted: the mesh failed inside the FE"),
    ("SimulationSpec", "fit_order", 2.0, "accepted: a float as a count"),
    ("SimulationSpec", "eps_nucleate", "0.37", "accepted: float() of a string at nucleation"),
    ("SimulationSpec", "h_fit", [2.0], "accepted: a fit range of one depth"),
    ("SimulationSpec", "aspect", None, "accepted: the mesh refused it inside the FE"),
    ("SimulationSpec", "stability_every", True, "accepted: a bool as a count"),
    ("SimulationSpec(film)", "substrate", [2.0], "accepted: a substrate of one number"),
    ("BuckledSpec", "L", None, "TypeError: ufunc 'isfinite' not supported"),
    ("BuckledSpec", "L", (), "ValueError: the truth value of an empty array is ambiguous"),
    ("BuckledSpec", "h_min", "0.002", "TypeError: '<' not supported between int and str"),
    ("BuckledSpec", "n_points", 2.5, "accepted: a float as a count"),
    ("BuckledSpec", "max_halvings", None, "accepted: not checked"),
    ("InnerConstants", "uncertainty", None, "accepted: the uncertainty was not checked"),
    ("InnerConstants", "uncertainty", {"a": "0.1"}, "accepted: a string as an error estimate"),
    # sequences: sets, strings, scalars and 0-d arrays
    ("alpha_curve", "Ls", {1.0, 2.0}, "a set accepted: the results in no defined order"),
    ("alpha_curve", "Ls", np.array(2.0), "TypeError: iteration over a 0-d array"),
    ("select_wavelength", "L_range", np.array(2.0), "TypeError: len() of unsized object"),
    ("select_wavelength", "L_range", {1.0, 4.0}, "TypeError: 'set' object is not subscriptable"),
    ("select_wavelength", "windows", [2.0], "TypeError: cannot unpack non-iterable float object"),
    ("select_wavelength", "windows", [[2.0]], "ValueError: not enough values to unpack"),
    ("phase_diagram", "ratios", np.float64(2.0), "TypeError: 'numpy.float64' object is not iterable"),
    ("phase_diagram", "ratios", (), "accepted: no rows, and R* searched anyway"),
    ("phase_diagram", "ratios", {2.0}, "a set accepted where the CLI gives a list"),
    ("SweepGrid", "support", "sliding", "a string iterated: support = ['s', 'l', 'i', ...]"),
    ("SweepGrid", "support", None, "TypeError: 'NoneType' object is not iterable"),
    ("SweepGrid", "faces", [2.0], "ParameterError without .parameter"),
    ("SweepGrid", "L", True, "accepted: the grid did not check its periods"),
    ("SweepGrid", "L", [2.0, "x"], "accepted: a string as a period"),
    ("SweepGrid", "l_r", [0.0, True], "accepted: a bool as a length"),
    ("SweepGrid", "l_r", ["0.001"], "TypeError: must be real number, not str"),
    ("SweepGrid(film)", "substrate_modulus", np.float64(2.0), "TypeError: not iterable"),
    ("parse_periods", "items", [True], "accepted: True read as the period 1.0"),
    ("parse_periods", "items", "2", "a string iterated as its characters"),
    ("parse_periods", "items", [["2"]], "TypeError: float() argument must be a string or a real number"),
    ("parse_periods", "items", ["-inf:1:1"], "OverflowError: cannot convert float infinity to integer"),
    ("parse_periods", "items", ["0.5:1e300:1e-300"], "OverflowError: cannot convert float infinity to integer"),
    ("parse_periods", "items", ["0.5:16:1e-9"], "1.55e10 periods expanded: the memory ran out"),
    # paths
    ("load_cached_constants", "path", 2, "TypeError: expected str, bytes or os.PathLike object"),
    ("load_cached_constants", "path", "2", "a file that is not there: SulcasymError, no .parameter"),
    ("load_grid_file", "path", None, "TypeError: expected str, bytes or os.PathLike object"),
    ("load_grid_file", "path", "missing.toml", "ParameterError without .parameter"),
    ("load_grid_file", "path", "\x00", "ValueError: embedded null byte (hypothesis)"),
    ("load_grid_file", "path", "\n", "the message broke over two lines (hypothesis)"),
    # NumPy strings kept: a spec or result unequal to the plain value's
    ("Problem", "faces", np.str_("one"), "kept as np.str_: a Problem unequal to Problem(faces='one')"),
    ("alpha", "support", np.str_("sliding"), "kept as np.str_ in the result's pattern"),
    ("SimulationSpec", "support", np.str_("sliding"), "kept as np.str_: another spec"),
    ("InnerConstants", "source", np.str_("user"), "kept as np.str_"),
    # a silent wrong answer
    ("longest_stable_period", "support", Substrate(0.1), "a film accepted: inf, while its flat "
     "state is stable only below L = 3.56 at eps = 0.3"),
]


@pytest.mark.parametrize("name, arg, value, reason", REGRESSIONS,
                         ids=[f"{n}-{a}-{i}" for i, (n, a, _, _) in enumerate(REGRESSIONS)])
def test_regressions(all_targets, name, arg, value, reason):
    # reason: each case failed once (see `reason`); it is checked as the property says
    check(all_targets[name], arg, value)

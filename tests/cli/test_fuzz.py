"""A property-based fuzzer over every command of the CLI (hypothesis).

The argument vectors are generated from the parser itself (``sulcasym.cli.build_parser``):
each option of a command with valid values, boundary values and bad ones (NaN, +-inf, 0,
negative, huge, tiny, words, empty, given twice, ranges of every shape), output paths that
exist as files or folders, lie under missing folders or have unknown extensions, and constants
and sweep files with fields of the wrong type or shape. Commands that would start finite
elements (``simulate``, ``inner --recompute``, ``sweep`` without ``--collect``) always run
with ``--dry-run``. For every vector:

- the exit status is 0, 2, 3 (``wavelength``: no period selected) or 130, never 1;
- an exit 2 prints one line on stderr, ``sulcasym CMD: error: ...``, naming an option of the
  command or a file of the vector;
- with ``--json``, stdout is one JSON document with ``sulcasym_version`` and ``input``, and
  every ``null`` in it (the echoed input aside) has its reason in the same object's ``notes``;
- without ``-v`` nothing else reaches stderr: no log line, no numpy warning;
- the command returns within :data:`BOUND` seconds.

The quick profile runs in the default test run; ``test_fuzz_long`` (``slow``) runs thousands
of examples. Failures found are kept in :data:`REGRESSIONS`, each with its reason.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import time
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sulcasym.cli import build_parser, main

#: Seconds any command may take on the fuzzer's inputs (the slowest valid vectors: plot with
#: 1000 points, phase-diagram with its 25 default ratios, ~2-4 s on one core).
BOUND = 30.0
#: Exit statuses a command may return: success, bad input, no selection, interrupted.
STATUSES = {0, 2, 3, 130}
FE_COMMANDS = {"simulate", "inner", "sweep"}

NUMBERS = ["2", "0.5", "1", "3", "0.25", "12", "1e-3", "1e3", "1e-6", "1e4", "0", "-1", "-0.5",
           "nan", "NaN", "inf", "-inf", "1e400", "1e-400", "1e300", "1e-300", "0.3525", "-1.058",
           "True", "false", "x", "", " ", "2,5", "0x10", "1_0", "--", "1e", "+2"]
INTEGERS = ["0", "1", "2", "5", "200", "1000", "1001", "-1", "2.5", "1e3", "x", "", "99999999999"]
RANGES = ["0.5:2:0.5", "2:1:0.5", "1:2:0", "1:2:-1", "1:2", "1:2:3:4", ":", "1:nan:1", "nan:2:1",
          "1:inf:1", "1:1e9:1e-9", "0.001:1000:0.001", "1:1:1", "x:2:1", "1::1", "-1:2:1", "2"]
#: Values each option accepts, for the half of the vectors that are meant to be valid (each
#: value then still replaced by a wild one with probability 0.1).
VALID = {"L": ["2", "1.5", "3", "0.8"], "L_min": ["0.5", "1"], "L_max": ["3", "5", "2.5"],
         "substrate_modulus": ["0.5", "2", "5"], "substrate_depth": ["3", "10"], "points": ["5", "20"],
         "ratios": ["0.5", "2", "8"], "eps_c": ["0.35"], "a": ["-1.0", "-1.2"], "l_r": ["0", "0.001"],
         "stability_every": ["0", "3"], "workers": ["1", "2"], "resolution": ["quick"],
         "eps": ["0.3527", "0.353"], "h": ["0.01", "0.03"]}
WORDS = ["sliding", "bonded", "free", "substrate", "one", "both", "alpha", "energy", "quick",
         "full", "SLIDING", "x", "", "1"]


def _commands() -> dict:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


COMMANDS = _commands()


def _value_kind(action) -> str:
    name = getattr(action.type, "__name__", "")
    dest = action.dest
    if dest in {"out", "store"}:
        return "path"
    if dest in {"constants", "spec"}:
        return "file"
    if dest == "scheduler":
        return "scheduler"
    if action.choices:
        return "choice"
    if dest == "L" and action.type is None:
        return "range"
    return {"real": "number", "float": "number", "int": "integer"}.get(name, "number")


def _chance(draw, p: float) -> bool:
    """True with probability ``p`` (uniform over 100 cases: hypothesis draws a float in [0, 1]
    as 0.0 far more often than ``p``)."""
    return draw(st.sampled_from(range(100))) >= 100 - round(100 * p)


@st.composite
def _files(draw, root, kind):
    """A path under ``root``: existing file, existing folder, missing folder, odd extension,
    a good new name; for input files, contents valid or broken."""
    choice = draw(st.sampled_from(["new", "new_png", "new_json", "file", "dir", "missing",
                                   "odd", "empty", "contents"]))
    n = draw(st.integers(0, 10**6))
    if choice == "file":
        p = root / f"f{n}.png"
        p.write_text("x")
        return str(p)
    if choice == "dir":
        p = root / f"d{n}"
        p.mkdir(exist_ok=True)
        return str(p)
    if choice == "missing":
        return str(root / f"no{n}" / "deeper" / "x.png")
    if choice == "odd":
        return str(root / f"o{n}.xyz")
    if choice == "empty":
        return ""
    if choice == "contents" or kind == "file":
        p = root / f"c{n}.{'toml' if draw(st.booleans()) else 'json'}"
        p.write_text(draw(_file_text()))
        return str(p)
    suffix = {"new": "", "new_png": ".png", "new_json": ".json"}[choice]
    return str(root / f"n{n}{suffix}")


def _file_text():
    """Constants (JSON) and sweep (TOML) files: valid, and with each field of the wrong type."""
    bad = ["true", '"2"', "[1, 2]", "{}", "null", "NaN", "-1", "0", "1e400", '"x"', "[]"]
    good_constants = {"eps_c": "0.3525", "a": "-1.058", "b": "-0.38"}
    constants = st.builds(
        lambda field, value, drop: "{" + ", ".join(
            f'"{k}": {value if k == field else v}' for k, v in good_constants.items() if k != drop) + "}",
        st.sampled_from(list(good_constants) + ["none"]), st.sampled_from(bad),
        st.sampled_from(list(good_constants) + ["none"]))
    sweep_fields = {"support": '["sliding"]', "L": "[2.0]", "faces": '["one"]',
                    "resolution": '["quick"]', "l_r": "[0.0]"}
    sweep = st.builds(
        lambda field, value: "\n".join(f"{k} = {value if k == field else v}" for k, v in sweep_fields.items()),
        st.sampled_from(list(sweep_fields) + ["none"]),
        st.sampled_from(["true", '"2"', "[true]", '[["a"]]', "[]", "nan", "-1", "0", '["x"]', "[1e9]",
                         '"1:2:0"', "{a = 1}"]))
    return st.one_of(constants, sweep, st.sampled_from(["", "{", "not json", "[]", "null", "\x00"]))


@st.composite
def _argv(draw, root, name=None):
    """An argument vector for one command (or for ``name``)."""
    name = name or draw(st.sampled_from(sorted(COMMANDS)))
    parser = COMMANDS[name]
    argv = [name]
    valid = draw(st.booleans())  # half the vectors mostly valid, half wild
    support = draw(st.sampled_from(["sliding", "bonded", "free", "substrate"]))
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        if not action.option_strings:  # a positional (plot's curve)
            argv.append(draw(st.sampled_from(list(action.choices) + ["x"]) if action.choices
                             else st.sampled_from(WORDS)))
            continue
        flag = action.option_strings[-1]
        if action.dest == "verbose":
            continue  # stderr is checked without -v
        p_give = 0.85 if action.required else 0.35
        if valid and (action.required or (action.dest == "substrate_modulus" and support == "substrate")
                      or (name == "sweep" and action.dest in ("support", "L"))):
            p_give = 1.0
        if not _chance(draw, p_give):
            continue
        if action.nargs == 0:
            argv.append(flag)
            continue
        kind = _value_kind(action)
        if valid and kind in ("file", "scheduler"):
            continue  # a valid vector uses the package cache and a local cluster
        if valid and action.dest == "support":
            argv += [flag, support]
            continue
        if valid and action.dest.startswith("substrate_") and support != "substrate":
            continue
        if valid and action.dest == "faces" and support != "free":
            continue
        if valid and kind == "path" and _chance(draw, 0.9):
            n = draw(st.integers(0, 10**6))
            suffix = {"plot": ".png", "phase-diagram": ".svg", "inner": ".json"}.get(name, "")
            argv += [flag, str(root / f"v{n}{suffix}")]
            continue
        if valid and action.dest in VALID and _chance(draw, 0.9):
            one = st.sampled_from(VALID[action.dest])
        elif valid and kind == "choice" and _chance(draw, 0.9):
            one = st.sampled_from(list(action.choices))
        elif kind == "choice":
            one = st.sampled_from(list(action.choices) + ["x", ""])
        elif kind == "integer":
            one = st.sampled_from(INTEGERS)
        elif kind == "range":
            one = st.sampled_from(RANGES + NUMBERS[:10])
        elif kind in ("path", "file"):
            one = _files(root, kind)
        elif kind == "scheduler":
            one = st.sampled_from(["tcp://127.0.0.1:1", "nonsense", "", "tcp://", "inproc://x"])
        else:
            one = st.sampled_from(NUMBERS)
        count = draw(st.integers(1, 4)) if action.nargs in ("+", "*") else 1
        values = [draw(one) for _ in range(count)]
        argv += [flag, *values]
        if _chance(draw, 0.03):  # the same option twice
            argv += [flag, values[0]]
    if draw(st.booleans()):
        argv.append("--json")
    if name in FE_COMMANDS and "--collect" not in argv:
        argv.append("--dry-run")  # never start FE work
    return argv


def run_cli(argv: list[str]):
    """``main(argv)`` in this process: status, stdout, stderr, warnings, seconds."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out), \
            contextlib.redirect_stderr(err):
        warnings.simplefilter("always")
        try:
            status = main(list(argv))
        except SystemExit as exc:  # argparse's --help/--version, or a bug
            status = exc.code if isinstance(exc.code, int) else 1
    return status, out.getvalue(), err.getvalue(), caught, time.perf_counter() - t0


def check(argv: list[str]) -> None:
    """The properties of the module docstring, for one vector."""
    status, out, err, caught, seconds = run_cli(argv)
    where = f"sulcasym {' '.join(repr(a) if not a or ' ' in a else a for a in argv)}"
    assert status in STATUSES, f"{where}: exit {status}\n{err}"
    assert status != 3 or argv[0] == "wavelength", f"{where}: exit 3 is wavelength's only"
    assert seconds < BOUND, f"{where}: {seconds:.1f} s"
    assert not caught, f"{where}: warnings {[str(w.message) for w in caught]}"
    lines = err.strip().splitlines()
    if status in (2, 3):
        assert len(lines) == 1, f"{where}: stderr is not one line:\n{err}"
        assert lines[0].startswith(f"sulcasym {argv[0]}: error: "), f"{where}: {err}"
        named = [a for a in argv if a.startswith("--")] + [a for a in argv if os.sep in a]
        options = [o for a in COMMANDS[argv[0]]._actions for o in a.option_strings]
        positional = "argument what:" in lines[0]  # plot's curve, named as argparse names it
        assert any(a in lines[0] for a in named + options) or positional, \
            f"{where}: names no option or file: {err}"
    elif status == 0:
        assert err == "", f"{where}: stderr on success:\n{err}"
    if "--json" in argv and status in (0, 2, 3):
        doc = json.loads(out)
        assert "sulcasym_version" in doc and "input" in doc, f"{where}: {out[:300]}"
        bare = _bare_nulls({k: v for k, v in doc.items() if k != "input"})
        assert not bare, f"{where}: null without a note: {bare}"


def _bare_nulls(d, path="") -> list[str]:
    """Keys whose value is ``null`` with no reason in the same object's ``notes``."""
    out = []
    if isinstance(d, dict):
        notes = d.get("notes") if isinstance(d.get("notes"), dict) else {}
        for k, v in d.items():
            if v is None and k not in notes:
                out.append(path + "." + k)
            elif k != "notes":
                out += _bare_nulls(v, path + "." + k)
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out += [f"{path}[{i}]"] if v is None else _bare_nulls(v, f"{path}[{i}]")
    return out


#: Vectors that once failed: (argv, the exit status now expected, what went wrong). ``{d}`` is
#: a temporary folder, ``{f}`` a file in it.
REGRESSIONS = [
    (["sweep", "--support", "sliding", "--L", "2", "--out", "{d}/o", "--store", "{f}", "--dry-run"], 2,
     "a --store that is a file ended in FileExistsError (the store made its folder unchecked)"),
    (["sweep", "--support", "sliding", "--L", "2", "--out", "{d}/o", "--workers", "100000", "--dry-run"], 2,
     "--workers took any integer: 100000 would have started as many processes"),
    (["sweep", "--support", "sliding", "--L", "2", "--out", "{d}/o", "--l-r", "nan", "--dry-run"], 2,
     "sweep's --l-r was a bare float: nan went into the task specs"),
    (["simulate", "--support", "sliding", "--L", "2", "--out", "", "--dry-run"], 2,
     "an empty --out was taken as the current folder"),
    (["alpha", "--support", "sliding", "--L", *["2"] * 10_001], 2,
     "a list option took any number of values; more than 10^4 are refused before any work"),
    (["alpha", "--json"], 2, "the JSON of a usage error had no input (now the command line as given)"),
    (["inner", "--dry-run"], 2, "inner --dry-run without --recompute did nothing and said nothing"),
    (["phase-diagram", "--substrate-depth", "0.5", "--json"], 0,
     "two ratios of the default grid on D = 0.5 failed the whole diagram: a NaN neighbour of the "
     "wrinkling minimum broke its refinement (fixed), and a failing ratio is now refused alone"),
    (["simulate", "--support", "substrate", "--substrate-modulus", "2", "--L", "2", "--out", "{d}/s",
      "--dry-run"], 2, "the refusal said 'give the substrate depth D', naming no option (now --substrate-depth)"),
    (["sweep", "--support", "sliding", "bonded", "free", "--faces", "one", "both", "--L", "0.5:16:0.01",
      "--resolution", "quick", "full", "--out", "{d}/o", "--dry-run"], 2,
     "the number of tasks of a grid was not bounded (18612 here; at most 10^4, counted before expansion)"),
    (["sweep", "--support", "sliding", "--L", "0.5:2:0.5", "-1:2:1", "--out", "{d}/o", "--dry-run"], 2,
     "a range starting with a negative number was taken for an unknown option (long profile)"),
    (["thresholds", "--support", "free", "--L", "2", "--material", "gent", "--jm", "1e300"], 2,
     "an extreme --jm (1e300, 1e-300) ended in an IndexError in the strain grid (now 0.01 <= Jm <= 1e8)"),
    (["wavelength", "--support", "free", "--json"], 2,
     "the pole refusal named no option (now --L-min/--L-max); every null in its JSON has a note"),
]


@pytest.fixture
def paths(tmp_path):
    f = tmp_path / "a_file.txt"
    f.write_text("x")
    return {"d": str(tmp_path), "f": str(f)}


@pytest.mark.parametrize("argv, status, reason", REGRESSIONS, ids=[" ".join(r[0][:5]) for r in REGRESSIONS])
def test_regressions(argv, status, reason, paths):
    argv = [a.format(**paths) for a in argv]
    assert run_cli(argv)[0] == status
    check(argv)
    check(argv + ["--json"]) if "--json" not in argv else None


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_fuzz_quick(name, tmp_path_factory):
    # reason: every command, a few dozen generated vectors each, inside the default test run
    root = tmp_path_factory.mktemp(f"fuzz_{name}")

    @settings(max_examples=25, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(_argv(root, name))
    def prop(argv):
        check(argv)

    prop()


@pytest.mark.slow
def test_fuzz_long(tmp_path_factory):
    # reason: thousands of vectors over all commands (minutes)
    root = tmp_path_factory.mktemp("fuzz_long")

    @settings(max_examples=int(os.environ.get("SULCASYM_FUZZ_EXAMPLES", "3000")), deadline=None,
              database=None, suppress_health_check=list(HealthCheck))
    @given(_argv(root))
    def prop(argv):
        check(argv)

    prop()

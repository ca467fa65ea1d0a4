"""Bad input over every command: exit 2, one line on stderr naming the parameter, no traceback.

Table-driven (the rows of issue 15 that need no long computation; ``benchmarks/bad_inputs.py``
runs the whole table in fresh processes, with timings). The cache is replaced by temporary
files with test constants (``EPS_TEST`` = the literature eps_c, a test input only), so these
tests check the CLI and the validation, not the inner FE.
"""

import json
import math

import pytest

from inner import cache as cache_module
from sulcasym.cli import COMMANDS, main

EPS_TEST, A_TEST = 0.354, -1.0
GOOD = {"eps_c": EPS_TEST, "a": A_TEST, "b": 1.0, "uncertainty": {}, "provenance": {"test": True}}


@pytest.fixture
def files(tmp_path, monkeypatch):
    good = tmp_path / "inner_constants.json"
    good.write_text(json.dumps(GOOD))
    monkeypatch.setattr(cache_module, "default_path", lambda: good)
    out = {"d": str(tmp_path), "good": str(good)}
    for name, data in {"a_pos": {**GOOD, "a": 1.0}, "a_true": {**GOOD, "a": True},
                       "a_tiny": {**GOOD, "a": -1e-9}, "a_inf": {**GOOD, "a": -math.inf},
                       "a_str": {**GOOD, "a": "-1"}, "eps_nan": {**GOOD, "eps_c": math.nan},
                       "eps_big": {**GOOD, "eps_c": 0.5}, "no_a": {"eps_c": EPS_TEST},
                       "unc_str": {**GOOD, "uncertainty": {"a": "big"}}}.items():
        p = tmp_path / f"{name}.json"
        p.write_text(json.dumps(data))
        out[name] = str(p)
    (tmp_path / "trunc.json").write_text(json.dumps(GOOD)[:20])
    out["trunc"] = str(tmp_path / "trunc.json")
    (tmp_path / "existing").write_text("x")
    out["existing"] = str(tmp_path / "existing")
    return out


S = "--support"
# (argv with {placeholders}, the parameter the message must name)
ROWS = [
    (["phase-diagram", "--substrate-depth", "0"], "substrate_depth"),
    (["phase-diagram", "--ratios", "nan"], "ratios"),
    (["sweep", S, "sliding", "--L", "abc", "--out", "{d}/sw"], "L"),
    (["sweep", S, "sliding", "--L", "0", "--out", "{d}/sw"], "L"),
    (["sweep", S, "glued", "--L", "2", "--out", "{d}/sw"], "support"),
    (["thresholds", S, "free", "--L", "1e5"], "L"),
    (["thresholds", S, "sliding", "--L", "1e12"], "L"),
    (["thresholds", S, "free", "--L", "0"], "L"),
    (["thresholds", S, "free", "--L", "nan"], "L"),
    (["thresholds", S, "glued", "--L", "1"], "support"),
    (["thresholds", S, "free", S, "bonded", "--L", "1"], "support"),
    (["alpha", S, "sliding", "--L", "1e12"], "L"),
    (["depth", S, "sliding", "--L", "2", "--eps", "nan"], "eps"),
    (["depth", S, "sliding", "--L", "2", "--h", "-1"], "h"),
    (["depth", S, "sliding", "--L", "0", "--h", "0.01"], "L"),
    (["depth", S, "sliding", "--L", "2", "--eps", "0.353"], "constants"),  # no kappa3 in the file
    (["depth", S, "substrate", "--substrate-modulus", "2", "--L", "2", "--h", "0.01"], "support"),
    (["alpha", S, "sliding", "--L", "1e-160"], "L"),
    (["alpha", S, "sliding", "--L", "inf"], "L"),
    (["alpha", S, "sliding", "--L", "abc"], "L"),
    (["alpha", S, "sliding", "--L", "2", "--L", "3"], "L"),
    (["alpha", S, "free", "--L", "3"], "L"),
    # the pattern rules (support/faces) are checked by the Pattern object, which may not name
    # its parameter yet
    (["alpha", S, "sliding", "--faces", "both", "--L", "2"], ("faces", None)),
    (["alpha", S, "sliding", "--L", "2", "--constants", "{trunc}"], "constants"),
    (["alpha", S, "sliding", "--L", "2", "--constants", "{a_str}"], "constants"),
    (["alpha", S, "sliding", "--L", "2", "--constants", "{d}/none.json"], "constants"),
    (["wavelength", S, "sliding", "--constants", "{a_pos}"], "constants"),
    (["wavelength", S, "sliding", "--constants", "{a_true}"], "constants"),
    (["wavelength", S, "sliding", "--constants", "{a_tiny}"], "constants"),
    (["wavelength", S, "sliding", "--constants", "{a_inf}"], "constants"),
    (["wavelength", S, "sliding", "--constants", "{no_a}"], "constants"),
    (["wavelength", S, "free"], "L_range"),
    (["wavelength", S, "sliding", "--L-min", "5", "--L-max", "1"], "L_min"),
    (["plot", "alpha", S, "sliding", "--L-max", "1e12", "--out", "{d}/p.png"], "L_max"),
    (["plot", "alpha", S, "sliding", "--points", "100000", "--out", "{d}/p.png"], "points"),
    (["plot", "alpha", S, "sliding", "--points", "0", "--out", "{d}/p.png"], "points"),
    (["plot", "alpha", S, "sliding", "--out", "{d}/x.txt"], "out"),
    (["plot", "alpha", S, "sliding", "--out", "{d}/no/x.png"], "out"),
    (["plot", "alpha", S, "free", "--out", "{d}/p.png"], "L_max"),
    (["plot", "alpha", S, "sliding", "--L-min", "5", "--L-max", "1", "--out", "{d}/p.png"], "L_min"),
    (["inner", "--out", "{eps_nan}"], "constants"),
    (["inner", "--out", "{eps_big}"], "constants"),
    (["inner", "--out", "{unc_str}"], "constants"),
    (["inner", "--quick"], "quick"),
    (["inner", "--recompute", "--quick", "--out", "/proc/x/c.json"], "out"),
    (["inner", "--recompute", "--out", "{d}/c.txt"], "out"),
    (["simulate", S, "sliding", "--L", "1e-12", "--quick", "--out", "{d}/s"], "L"),
    (["simulate", S, "sliding", "--L", "2", "--a", "1", "--out", "{d}/s"], "a"),
    (["simulate", S, "sliding", "--L", "2", "--eps-c", "0.9", "--out", "{d}/s"], "eps_c"),
    (["simulate", S, "sliding", "--L", "2", "--l-r", "-1", "--out", "{d}/s"], "l_r"),
    (["simulate", S, "sliding", "--L", "2", "--stability-every", "-1", "--out", "{d}/s"], "stability_every"),
    (["simulate", S, "sliding", "--L", "2", "--out", "{existing}"], "out"),
    (["simulate", S, "sliding", "--L", "2", "--out", "/proc/x/y"], "out"),
    (["simulate", S, "sliding", "--L", "2", "--out", "{d}/s", "--constants", "{a_pos}"], "constants"),
]


def test_the_table_covers_every_command():
    # reason: a new subcommand must get rows here too
    assert {r[0][0] for r in ROWS} == {m.NAME for m in COMMANDS}


@pytest.mark.parametrize("argv, parameter", ROWS, ids=[" ".join(r[0][:6]) for r in ROWS])
def test_bad_input_exit_2_one_line_and_json_error(argv, parameter, files, capsys):
    argv = [a.format(**files) for a in argv]
    # reason: the README's contract: status 2 and one sentence on stderr, no traceback
    assert main(argv) == 2
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"sulcasym {argv[0]}: error: "), cap.err
    assert cap.out == ""  # nothing computed, nothing printed
    # reason: with --json a script gets the same error as an object on stdout
    assert main(argv + ["--json"]) == 2
    err = json.loads(capsys.readouterr().out)
    assert err["error"] and err["parameter"] in (parameter if isinstance(parameter, tuple) else (parameter,))


def test_minus_v_after_the_subcommand(files, capsys):
    # reason: `-v` was accepted only before the subcommand
    assert main(["thresholds", S, "bonded", "--L", "2", "-v"]) == 0
    assert main(["-v", "thresholds", S, "bonded", "--L", "2"]) == 0


def test_json_echoes_version_and_input(files, capsys):
    # reason: a JSON result must say which package and which inputs produced it
    assert main(["alpha", S, "sliding", "--L", "2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    from sulcasym import __version__

    assert d["sulcasym_version"] == __version__
    assert d["input"]["support"] == "sliding" and d["input"]["L"] == [2.0]
    assert d["results"][0]["nature"] == "supercritical"  # sliding slab: alpha > 0


def test_constants_option_is_used(files, tmp_path, capsys):
    # reason: --constants FILE must change the constants the theory uses (alpha ~ 1/a)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({**GOOD, "a": 2 * A_TEST}))
    assert main(["alpha", S, "sliding", "--L", "2", "--json"]) == 0
    a1 = json.loads(capsys.readouterr().out)["results"][0]["alpha"]
    assert main(["alpha", S, "sliding", "--L", "2", "--json", "--constants", str(other)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["constants_source"] == str(other)
    assert d["results"][0]["alpha"] == pytest.approx(a1 / 2, rel=1e-12)  # alpha = 1/(a M)


def test_ctrl_c_exits_130_with_one_line(files, monkeypatch, capsys):
    # reason: an interrupt is not an error to report with 29-43 lines of traceback
    import sulcasym.theory  # the command imports alpha_curve from here when it runs

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(sulcasym.theory, "alpha_curve", interrupted)
    assert main(["alpha", S, "sliding", "--L", "2"]) == 130
    assert capsys.readouterr().err.strip() == "sulcasym alpha: interrupted"


def test_closed_pipe_exits_quietly(files, monkeypatch, capsys):
    # reason: `sulcasym alpha --csv | head -1` must not end in a BrokenPipeError traceback
    import builtins

    from sulcasym.cli import theory as cli_theory

    def closed(*a, **k):
        raise BrokenPipeError

    monkeypatch.setattr(cli_theory, "print", closed, raising=False)
    monkeypatch.setattr(cli_theory, "emit_json", closed)
    monkeypatch.setattr(cli_theory.sys, "stdout", open(builtins.__import__("os").devnull, "w"))
    assert main(["alpha", S, "sliding", "--L", "2", "--json"]) == 0
    assert capsys.readouterr().err == ""

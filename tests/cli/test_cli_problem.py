"""One problem description through every command: the film on a substrate takes the same path
as the slabs, an edge of the search range is not a selection, and errors speak the command
line's words. Each test is a defect found by trying the commands as a new user would."""

import json
import time

import pytest

from sulcasym.cli import main
from sulcasym.cli.common import EXIT_NO_SELECTION
from sulcasym.constants import InnerConstants

C = InnerConstants(eps_c=0.3525, a=-1.058)
FILM = ["--support", "substrate", "--substrate-modulus", "2"]


@pytest.fixture
def cache(cache_file):
    return cache_file(C)


def _run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_film_wavelength_searches_the_range_given(cache, capsys):
    # reason: the substrate's wavelength ignored --L-min/--L-max (searched 0.25..12 whatever
    # was given); the range given must be the range searched and hold the selection
    code, out, _ = _run(capsys, ["wavelength", *FILM, "--L-min", "1", "--L-max", "6", "--json"])
    d = json.loads(out)
    assert code == 0 and d["search_range"] == [1.0, 6.0] and 1.0 < d["L"] < 6.0


@pytest.mark.parametrize("argv, edge, option, way", [
    # R = 1: the half-space of the film's modulus has no length scale (alpha ~ L^2)
    (["wavelength", "--support", "substrate", "--substrate-modulus", "1"], "L_max", "--L-max",
     "toward longer periods"),
    (["wavelength", "--support", "sliding", "--L-min", "3", "--L-max", "5"], "L_min", "--L-min",
     "toward shorter periods"),
])
def test_an_edge_of_the_range_is_not_a_selection(cache, capsys, argv, edge, option, way):
    # reason: an edge was reported as the selected period with exit 0; now no period is
    # selected, the exit status is EXIT_NO_SELECTION (3, not 1 or 2), one line says which way
    # the energy falls and which option widens the range; the JSON says selected: false
    code, _, err = _run(capsys, argv)
    assert code == EXIT_NO_SELECTION == 3
    assert len(err.splitlines()) == 1 and way in err and option in err
    assert "creases at eps_c" not in err  # no period announced as selected
    code, out, _ = _run(capsys, argv + ["--json"])
    d = json.loads(out)
    assert code == 3 and d["selected"] is False and d["edge"] == edge and "L" not in d
    assert d["sulcasym_version"] and d["input"]["command"] == "wavelength"


def test_wavelength_json_has_one_schema_for_every_support(cache, capsys):
    # reason: a slab reported "at_boundary": true, a film "at_boundary": "range"; now the
    # same keys for every support
    keys = []
    for argv in (["--support", "sliding"], FILM):
        code, out, _ = _run(capsys, ["wavelength", *argv, "--json"])
        assert code == 0
        keys.append(set(json.loads(out)))
    assert keys[0] == keys[1] and "at_boundary" not in keys[0] and "selected" in keys[0]


def test_constants_file_is_read_for_a_film(tmp_path, cache, capsys):
    # reason: --constants FILE was silently ignored with --support substrate (a file with no
    # valid field ran on the package cache)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"nothing": 1}))
    code, _, err = _run(capsys, ["alpha", *FILM, "--L", "2", "--constants", str(bad)])
    assert code == 2 and str(bad) in err
    good = tmp_path / "good.json"
    good.write_text(json.dumps({"eps_c": 0.30, "a": -2.0}))
    _, out, _ = _run(capsys, ["alpha", *FILM, "--L", "2", "--constants", str(good), "--json"])
    d = json.loads(out)
    assert d["eps_c"] == 0.30 and d["a"] == -2.0 and d["constants_source"] == str(good)


def test_simulate_refuses_a_slab_already_buckled_like_alpha(cache, tmp_path, capsys):
    # reason: simulate started an FE run on a free slab of period 3 with both faces, which is
    # flexurally buckled at eps_c (alpha refuses it); now it refuses before any work
    out = tmp_path / "never"
    args = ["--support", "free", "--faces", "both", "--L", "3"]
    code_a, _, err_a = _run(capsys, ["alpha", *args])
    t0 = time.perf_counter()
    code_s, _, err_s = _run(capsys, ["simulate", *args, "--quick", "--out", str(out)])
    assert code_a == code_s == 2 and "unstable" in err_s and not out.exists()
    assert time.perf_counter() - t0 < 5.0  # refused, not run (a quick run takes ~20 s)


@pytest.mark.parametrize("argv", [
    ["wavelength", "--support", "substrate", "--substrate-modulus", "0.5"],  # a pole of alpha
    ["wavelength", "--support", "sliding", "--L-min", "3", "--L-max", "2"],
    ["wavelength", "--support", "free", "--L-min", "5"],  # no stable period in the range
])
def test_errors_speak_the_command_lines_words(cache, capsys, argv):
    # reason: messages told the user to "pass L_range"; they name the options now
    code, _, err = _run(capsys, argv)
    assert code == 2 and "L_range" not in err and "alpha_poles" not in err
    assert "--L-min" in err or "restrict the search range" in err


def test_unreachable_scheduler_is_one_line_within_the_timeout(tmp_path, capsys):
    # reason: `sweep --scheduler tcp://127.0.0.1:1` ended in an internal error after 30 s;
    # now one line names the address, exit 2, within the connect timeout (5 s) and start-up
    from sulcasym.cli.sweep import CONNECT_TIMEOUT

    t0 = time.perf_counter()
    code, _, err = _run(capsys, ["sweep", "--support", "sliding", "--L", "2", "--scheduler",
                                 "tcp://127.0.0.1:1", "--out", str(tmp_path / "s")])
    assert code == 2 and "tcp://127.0.0.1:1" in err and len(err.splitlines()) == 1
    assert time.perf_counter() - t0 < CONNECT_TIMEOUT + 10


def test_overriding_one_constant_keeps_the_others():
    # reason (issue 26): --eps-c replaces eps_c only; a and b (the next order's quadrupole)
    # are those of the file or cache, and the source says the command line changed it
    import argparse

    from sulcasym.cli.common import constants_from
    from sulcasym.constants import load_cached_constants

    cache = load_cached_constants()
    c = constants_from(argparse.Namespace(constants=None, eps_c=0.35, a=None))
    assert (c.eps_c, c.a, c.b) == (0.35, cache.a, cache.b)
    assert c.source.startswith("command line")
    c = constants_from(argparse.Namespace(constants=None, eps_c=None, a=-1.2))
    assert (c.eps_c, c.a, c.b) == (cache.eps_c, -1.2, cache.b)

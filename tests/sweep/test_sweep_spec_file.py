"""A sweep spec file (``sulcasym sweep --spec FILE``) is checked field by field with the checkers
of the matching command-line options (:data:`sulcasym.sweep.grid.AXES`), and the periods of a
range are counted before they are expanded.

Every refusal is a :class:`ParameterError` with ``parameter = 'spec'`` whose one sentence names
the file and the field; a file that is accepted gives the grids its numbers say.
"""

import json
import math

import pytest

from outer.errors import ParameterError
from sulcasym.sweep import MAX_PERIODS, SweepGrid, load_grid_file, parse_periods

GOOD = {"support": '["sliding"]', "L": '[2.0, "1:2:1"]'}


def spec_file(tmp_path, **fields) -> str:
    """A top-level grid: the fields of :data:`GOOD` with ``fields`` replacing or adding (TOML
    values as text; ``None`` drops the field)."""
    axes = {**GOOD, **fields}
    p = tmp_path / "grid.toml"
    p.write_text("".join(f"{k} = {v}\n" for k, v in axes.items() if v is not None))
    return str(p)


# field, TOML value, words of the message (after "field 'NAME':")
BAD_FIELDS = [
    ("support", "true", "support[0] = True is not one of"),
    ("support", "2", "support[0] = 2 is not one of"),
    ("support", '["sliding", 2]', "support[1] = 2"),
    ("support", '[["sliding"]]', "support[0] = ['sliding']"),
    ("support", "[]", "support is empty"),
    ("support", '"nowhere"', "support[0] = 'nowhere'"),
    ("support", "{ a = 1 }", "support[0] = {'a': 1}"),
    ("faces", "[true]", "faces[0] = True"),
    ("faces", '["three"]', "faces[0] = 'three'"),
    ("L", "[true]", "L must be a real number, got True (bool)"),
    ("L", "true", "L must be a real number, got True (bool)"),
    ("L", '["2"]', "L = '2' is a string"),
    ("L", '["nan"]', "L = 'nan' is a string"),
    ("L", "[[1, 2]]", "L must be a real number, got [1, 2] (list)"),
    ("L", "[nan]", "L = nan is not a number"),
    ("L", "[inf]", "L = inf is outside"),
    ("L", "[-1]", "L = -1 is outside"),
    ("L", "[0]", "L = 0 is outside"),
    ("L", "[1e300]", "L = 1e+300 is outside"),
    ("L", "[]", "L is empty"),
    ("L", '["0.5:16:1e-9"]', f"more than the {MAX_PERIODS}"),
    ("L", '["-inf:1:1"]', "must be finite numbers"),
    ("L", '["0.5:1e300:1e-300"]', f"more than the {MAX_PERIODS}"),
    ("L", '["1:2"]', "must read start:stop:step"),
    ("L", '["2:1:0.5"]', "needs step > 0 and stop >= start"),
    ("L", '["0:1:0.5"]', "L = 0.0 is outside"),
    ("L", "1979-05-27", "L must be a real number"),
    ("resolution", '["fast"]', "resolution[0] = 'fast'"),
    ("resolution", "[1]", "resolution[0] = 1"),
    ("l_r", "[true]", "l_r[0] must be a real number, got True (bool)"),
    ("l_r", '["0.001"]', "l_r[0] must be a real number, got '0.001' (str)"),
    ("l_r", "[-0.001]", "l_r[0] = -0.001 is outside"),
    ("l_r", "[nan]", "l_r[0] = nan is not a number"),
    ("l_r", "[[0.0]]", "l_r[0] must be a real number"),
    ("l_r", "[]", "l_r is empty"),
    ("substrate_modulus", "[true]", "substrate_modulus[0] must be a real number"),
    ("substrate_modulus", '["2"]', "substrate_modulus[0] must be a real number"),
    ("substrate_modulus", "[0]", "substrate_modulus[0] = 0 is outside"),
    ("substrate_depth", "[-1]", "substrate_depth[0] = -1 is outside"),
    ("substrate_depth", "[true]", "substrate_depth[0] must be a real number"),
]


@pytest.mark.parametrize("field, value, words", BAD_FIELDS,
                         ids=[f"{f}={v}" for f, v, _ in BAD_FIELDS])
def test_each_field_is_checked_as_its_option(tmp_path, field, value, words):
    # reason: the loader float()-ed l_r (True -> 1.0, "0.001" -> 0.001), took True as the
    # period 1, iterated strings, and expanded any range whatever its size; each is now refused
    # by the option's own checker, naming the file and the field
    path = spec_file(tmp_path, **{field: value})
    with pytest.raises(ParameterError) as info:
        load_grid_file(path)
    msg = str(info.value)
    assert info.value.parameter == "spec"
    assert repr(path) in msg and f"field {field!r}" in msg, msg
    assert words in msg, msg
    assert "\n" not in msg


@pytest.mark.parametrize("text, words", [
    ("periods = [2]\nsupport = ['sliding']\n", "unknown field 'periods'"),
    ("support = ['sliding']\nL = [2]\n[[grid]]\nsupport = ['bonded']\nL = [2]\n", "not both"),
    ("grid = 5\n", "field 'grid' must be one or more [[grid]] tables"),
    ("grid = [1, 2]\n", "field 'grid' must be one or more [[grid]] tables"),
    ("grid = []\n", "field 'grid' must be one or more [[grid]] tables"),
    ("[[grid]]\nsupport = ['sliding']\nL = [true]\n", "[[grid]] table 1: field 'L'"),
    ("[[grid]]\nL = [2]\n[[grid]]\nsupprt = ['sliding']\n", "[[grid]] table 2: unknown field 'supprt'"),
    ("support = ['sliding'\n", "is not valid TOML"),
    ("L = [2]\nL = [3]\n", "is not valid TOML"),  # a key given twice: TOML refuses it
])
def test_file_structure_is_checked(tmp_path, text, words):
    # reason: unknown keys, mixed layouts and broken TOML are named with the file; a grid key
    # that is not a list of tables ended in a TypeError
    p = tmp_path / "grid.toml"
    p.write_text(text)
    with pytest.raises(ParameterError, match=None) as info:
        load_grid_file(p)
    assert info.value.parameter == "spec"
    assert words in str(info.value) and repr(str(p)) in str(info.value), str(info.value)


def test_unreadable_files_are_named(tmp_path):
    # reason: a missing file, a folder or a binary file are named, never an OSError or
    # UnicodeDecodeError traceback
    binary = tmp_path / "b.toml"
    binary.write_bytes(b"\xff\xfe\x00L = [2]")
    for path, words in ((tmp_path / "missing.toml", "cannot be read"), (tmp_path, "cannot be read"),
                        (binary, "cannot be read")):
        with pytest.raises(ParameterError, match=words) as info:
            load_grid_file(path)
        assert info.value.parameter == "spec" and repr(str(path)) in str(info.value)
    for bad in (None, 2, ["a.toml"], b"a.toml", "a\x00.toml"):
        with pytest.raises(ParameterError) as info:
            load_grid_file(bad)
        assert info.value.parameter == "spec"


def test_a_good_file_gives_its_grids(tmp_path):
    # reason: the checks must not refuse what the documentation shows: scalars as lists of
    # one, integer periods, ranges with their stop, the film's axes
    p = tmp_path / "g.toml"
    p.write_text('[[grid]]\nsupport = "sliding"\nL = [4.29, "1:2:0.5", 2]\nl_r = 0\n'
                 '[[grid]]\nsupport = ["substrate"]\nL = 2\nsubstrate_modulus = [0.5, 2]\n'
                 'substrate_depth = 3\nresolution = "quick"\n')
    first, second = load_grid_file(p)
    assert first == {"support": ("sliding",), "L": (4.29, 1.0, 1.5, 2.0), "l_r": (0.0,)}
    assert second["substrate_modulus"] == (0.5, 2.0) and second["substrate_depth"] == (3.0,)
    specs = SweepGrid(**second).specs()
    assert [s.substrate for s in specs] == [(0.5, 3.0), (2.0, 3.0)]
    assert all(isinstance(x, float) for x in first["L"] + first["l_r"])


@pytest.mark.parametrize("name", ["fig1c_sweep.toml", "next_order_sweep.toml"])
def test_the_repository_spec_files_load(name):
    # reason: the files that made docs/data/ must pass the same checks
    from pathlib import Path

    path = Path(__file__).parents[2] / "docs" / "data" / name
    grids = [SweepGrid(**axes) for axes in load_grid_file(path)]
    assert sum(len(g.specs()) for g in grids) > 0


def test_a_range_is_counted_before_it_is_expanded():
    # reason: "0.5:16:1e-9" built a list of 1.55e10 floats (the typo that ate the memory);
    # the count is now compared with the cap first, so the refusal is immediate
    import time

    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match=f"1.55e\\+10 periods, more than the {MAX_PERIODS}"):
        parse_periods(["0.5:16:1e-9"])
    assert time.perf_counter() - t0 < 0.1
    assert len(parse_periods(["0.5:16:0.0016"])) == 9688  # below the cap: expanded as before
    with pytest.raises(ParameterError, match="left of the"):  # the cap is over all ranges
        parse_periods(["0.5:16:0.002", "0.5:16:0.0021"])
    with pytest.raises(ParameterError, match=f"more than the {MAX_PERIODS}"):
        SweepGrid(L=tuple(0.5 + 1e-4 * k for k in range(MAX_PERIODS + 1)))


def test_ranges_keep_their_grid():
    # reason: the stop is included when it lies on the grid, the numbers are those of the
    # former expansion (round(start + k step, 10)), duplicates go in order
    assert parse_periods(["0.5:2:0.5", "1", 3]) == [0.5, 1.0, 1.5, 2.0, 3.0]
    assert parse_periods(["0.5:1.05:0.1"]) == [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    assert parse_periods(["2:2:1"]) == [2.0]
    assert all(math.isfinite(x) for x in parse_periods(["0.5:16:0.5"]))


def test_the_cli_names_the_file_and_the_field(tmp_path, capsys):
    # reason: the command refuses a bad spec file with exit status 2 and one line naming the
    # file and the field, before any cluster starts
    from sulcasym.cli import main

    path = spec_file(tmp_path, l_r="[true]")
    assert main(["sweep", "--spec", path, "--out", str(tmp_path / "out"), "--json"]) == 2
    out, err = capsys.readouterr()
    assert path in err and "field 'l_r'" in err and len(err.strip().splitlines()) == 1
    assert json.loads(out)["parameter"] == "spec"

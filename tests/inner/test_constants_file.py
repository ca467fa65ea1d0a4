"""A constants file (``--constants FILE``, :func:`sulcasym.load_cached_constants`,
:func:`inner.cache.load`) is checked field by field with the checkers of the matching options
(``--eps-c``: :func:`outer.validate.check_strain`, ``--a``: :func:`outer.validate.check_dipole`;
types included: a bool or the string ``"0.35"`` is not a number), refusing unknown, repeated
and missing fields.

Every refusal is a :class:`ParameterError` with ``parameter = 'constants'`` whose one sentence
names the file and the field.
"""

import json
import math

import pytest

from inner import cache
from outer.errors import ParameterError, SulcasymError
from sulcasym import load_cached_constants

GOOD = {"eps_c": 0.354, "a": -1.0, "b": 0.5, "eps_c_energy": 0.3541,
        "tip_pressure_log_coefficient": -1.5, "uncertainty": {"eps_c": 1e-5, "a": 0.01},
        "provenance": {"mode": "test"}, "convergence": [{"n_theta": 4}]}

# field, JSON value, words of the message
BAD_FIELDS = [
    ("eps_c", True, "eps_c must be a real number, got True (bool)"),
    ("eps_c", "0.35", "eps_c must be a real number, got '0.35' (str)"),
    ("eps_c", [0.35], "eps_c must be a real number"),
    ("eps_c", {"v": 0.35}, "eps_c must be a real number"),
    ("eps_c", None, "eps_c must be a real number, got None"),
    ("eps_c", math.nan, "eps_c = nan is not a number"),
    ("eps_c", -0.1, "eps_c = -0.1 is outside"),
    ("eps_c", 0.5, "eps_c = 0.5 is outside"),
    ("eps_c", 1e300, "eps_c = 1e+300 is outside"),
    ("a", False, "a must be a real number, got False (bool)"),
    ("a", "-1", "a must be a real number, got '-1' (str)"),
    ("a", [-1.0], "a must be a real number"),
    ("a", 1.0, "a = 1.0 is outside"),
    ("a", -math.inf, "a = -inf is outside"),
    ("a", -1e-300, "a = -1e-300 is outside"),
    ("b", True, "b must be a real number"),
    ("b", "x", "b must be a real number"),
    ("b", 1e300, "b = 1e+300 is outside"),
    ("b", [0.5], "b must be a real number"),
    ("eps_c_energy", True, "eps_c_energy must be a real number"),
    ("eps_c_energy", "0.35", "eps_c_energy must be a real number"),
    ("tip_pressure_log_coefficient", True, "tip_pressure_log_coefficient must be a real number"),
    ("tip_pressure_log_coefficient", math.inf, "tip_pressure_log_coefficient = inf"),
    ("uncertainty", [1], "uncertainty must be an object"),
    ("uncertainty", "0.1", "uncertainty must be an object"),
    ("uncertainty", {"a": True}, "uncertainty.a must be a real number, got True (bool)"),
    ("uncertainty", {"a": "0.1"}, "uncertainty.a must be a real number"),
    ("uncertainty", {"a": -1.0}, "uncertainty.a = -1.0 is outside"),
    ("uncertainty", {"a": [0.1]}, "uncertainty.a must be a real number"),
    ("provenance", "x", "provenance must be an object"),
    ("provenance", 1, "provenance must be an object"),
    ("convergence", {}, "convergence must be a list"),
    ("convergence", "x", "convergence must be a list"),
]


def write(tmp_path, data=None, text=None):
    p = tmp_path / "constants.json"
    p.write_text(text if text is not None else json.dumps(data))
    return p


@pytest.mark.parametrize("field, value, words", BAD_FIELDS,
                         ids=[f"{f}={v!r}" for f, v, _ in BAD_FIELDS])
def test_each_field_is_checked_as_its_option(tmp_path, field, value, words):
    # reason: the same checkers as --eps-c and --a, for the file and for the API that reads it
    p = write(tmp_path, {**GOOD, field: value})
    for load in (cache.load, load_cached_constants):
        with pytest.raises(ParameterError) as info:
            load(p)
        msg = str(info.value)
        assert info.value.parameter == "constants"
        assert str(p) in msg and f"field {field}" in msg and words in msg, msg


@pytest.mark.parametrize("text, words", [
    (json.dumps({**GOOD, "eps_crit": 0.35}), "unknown field 'eps_crit'"),
    (json.dumps({k: v for k, v in GOOD.items() if k != "eps_c"}), "required field 'eps_c' is missing"),
    (json.dumps({k: v for k, v in GOOD.items() if k != "a"}), "required field 'a' is missing"),
    ('{"eps_c": 0.354, "a": -1.0, "eps_c": 0.3}', "field 'eps_c' is given twice"),
    ('{"eps_c": 0.354, "a": -1.0, "uncertainty": {"a": 1, "a": 2}}', "field 'a' is given twice"),
    ("[0.354, -1.0]", "must hold a JSON object"),
    ("0.354", "must hold a JSON object"),
    ('{"eps_c": 0.354, "a": -1.0', "not valid JSON"),
    ("", "not valid JSON"),
])
def test_file_structure_is_checked(tmp_path, text, words):
    # reason: an unknown or repeated key was kept silently (a typo of a field name, or JSON
    # keeping the last of two values); each is now refused naming the file
    p = write(tmp_path, text=text)
    with pytest.raises(ParameterError, match=None) as info:
        load_cached_constants(p)
    assert info.value.parameter == "constants" and words in str(info.value), str(info.value)
    assert str(p) in str(info.value)


def test_a_given_file_that_is_not_there_is_a_parameter_error(tmp_path):
    # reason: `--constants FILE` naming no file is bad input (exit 2, parameter 'constants');
    # only the package's own missing cache is an installation problem (SulcasymError)
    for path in (tmp_path / "missing.json", tmp_path, str(tmp_path / "missing.json")):
        with pytest.raises(ParameterError, match="no cached inner constants there") as info:
            load_cached_constants(path)
        assert info.value.parameter == "constants" and str(path) in str(info.value)
    for bad in (2, 2.0, True, ["c.json"], {"c.json"}, b"c.json", "c\x00.json"):
        with pytest.raises(ParameterError) as info:
            load_cached_constants(bad)
        assert info.value.parameter == "path"


def test_the_package_cache_missing_is_an_installation_error(tmp_path, monkeypatch):
    # reason: without the packaged file the package refuses to invent constants
    monkeypatch.setattr(cache, "default_path", lambda: tmp_path / "absent.json")
    with pytest.raises(SulcasymError, match="sulcasym inner --recompute") as info:
        load_cached_constants()
    assert not isinstance(info.value, ParameterError)


def test_a_good_file_loads_with_its_numbers(tmp_path):
    # reason: the checks must not change what they accept: values, JSON nulls as unknown
    p = write(tmp_path, {**GOOD, "b": None, "uncertainty": {"a": 0.01, "b": None}})
    c = load_cached_constants(p)
    assert (c.eps_c, c.a, c.source) == (0.354, -1.0, str(p))
    assert math.isnan(c.b) and c.uncertainty["a"] == 0.01 and math.isnan(c.uncertainty["b"])
    assert cache.load(p)["convergence"] == [{"n_theta": 4}]


def test_the_recomputed_fields_are_the_schema():
    # reason: the unknown-field check must accept every field a recompute writes (the loader
    # validates the recomputed data before writing it)
    assert set(cache.load()) == set(cache.SCHEMA)


@pytest.mark.parametrize("field, value", [("eps_c", True), ("a", "-1"), ("uncertainty", [1])])
def test_the_cli_names_the_file_and_the_field(tmp_path, capsys, field, value):
    # reason: `--constants FILE` with a bad field: exit status 2, one line naming file and field
    from sulcasym.cli import main

    p = write(tmp_path, {**GOOD, field: value})
    assert main(["alpha", "--support", "sliding", "--L", "2", "--constants", str(p), "--json"]) == 2
    out, err = capsys.readouterr()
    assert str(p) in err and f"field {field}" in err and len(err.strip().splitlines()) == 1
    assert json.loads(out)["parameter"] == "constants"

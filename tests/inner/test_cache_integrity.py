"""The inner-constant cache: atomic writes, a reader racing a writer, and schema validation.

A writer process rewrites the cache in a loop while this process loads it as fast as it can:
with :func:`inner.cache.write` (temporary file, fsync, ``os.replace``) every load succeeds; the
same race against a truncate-then-write (the old ``Path.write_text``) is run as the control
that shows the test can see a torn file. The values are test inputs (eps_c = 0.354, a = -1).
"""

import json
import math
import multiprocessing as mp
import os
import time
from pathlib import Path

import pytest

from inner import cache
from outer.errors import ParameterError, SulcasymError

GOOD = {"eps_c": 0.354, "a": -1.0, "b": 1.0, "uncertainty": {"eps_c": 1e-5, "a": 1e-3},
        "provenance": {"test": True}, "convergence": [{"pad": "x" * 20000}]}  # ~20 kB, like the real file


def _writer(path: str, atomic: bool, seconds: float) -> None:
    data = dict(GOOD)
    t_end = time.monotonic() + seconds
    k = 0
    while time.monotonic() < t_end:
        data["b"] = 1.0 + (k % 7) * 1e-3
        if atomic:
            cache.write(data, path)
        else:
            Path(path).write_text(json.dumps(data, indent=1))
        k += 1


def _race(path: Path, atomic: bool, seconds: float = 1.5) -> tuple[int, int]:
    cache.write(GOOD, path)
    ctx = mp.get_context("fork")
    w = ctx.Process(target=_writer, args=(str(path), atomic, seconds))
    w.start()
    loads = failed = 0
    try:
        while w.is_alive():
            try:
                d = cache.load(path)
                assert d["eps_c"] == 0.354 and d["a"] == -1.0
            except (SulcasymError, AssertionError, OSError):
                failed += 1
            loads += 1
    finally:
        w.join()
    return loads, failed


def test_reader_never_sees_a_torn_cache(tmp_path):
    # reason: a reader during `inner --recompute` failed 20,880 of 23,208 loads before
    loads, failed = _race(tmp_path / "c.json", atomic=True)
    assert loads > 50  # the race actually ran (both loops busy for 1.5 s)
    assert failed == 0, f"{failed} of {loads} loads failed"
    assert not list(tmp_path.glob(".c.json.*.tmp"))  # no temporary file left behind


def test_control_truncate_then_write_is_seen_torn(tmp_path):
    # reason: the same race with the old non-atomic write must show failures, or the test
    # above could not fail
    loads, failed = _race(tmp_path / "c.json", atomic=False)
    assert failed > 0, f"0 of {loads} loads failed with a non-atomic writer"


def test_a_write_killed_half_way_leaves_the_old_cache(tmp_path, monkeypatch):
    # reason: an interrupted write (here: the rename fails) must not break every command
    p = tmp_path / "c.json"
    cache.write(GOOD, p)

    def boom(*a):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        cache.write({**GOOD, "a": -2.0}, p)
    monkeypatch.undo()
    assert cache.load(p)["a"] == -1.0
    assert not list(tmp_path.glob(".c.json.*.tmp"))


@pytest.mark.parametrize("field, value, match", [
    ("a", 1.0, "field a = 1.0 is outside"),
    ("a", True, "field a must be a real number"),
    ("a", "-1", "field a must be a real number"),
    ("a", -math.inf, "field a = -inf"),
    ("a", -1e-9, "field a = -1e-09"),
    ("eps_c", math.nan, "field eps_c = nan"),
    ("eps_c", 0.5, "field eps_c = 0.5 is outside"),
    ("b", "x", "field b must be a real number"),
    ("uncertainty", {"a": -1.0}, "uncertainty.a = -1.0"),
    ("uncertainty", [1], "uncertainty must be an object"),
    ("provenance", "x", "provenance must be an object"),
])
def test_schema_names_file_and_field(tmp_path, field, value, match):
    # reason: the loader float()-ed strings and accepted a > 0, NaN, inf: each is now refused
    # with the file and the field named
    p = tmp_path / "c.json"
    p.write_text(json.dumps({**GOOD, field: value}))
    with pytest.raises(ParameterError, match=match) as info:
        cache.load(p)
    assert str(p) in str(info.value)


@pytest.mark.parametrize("text, match", [
    (json.dumps(GOOD)[:30], "not valid JSON"),
    ("[1, 2]", "must hold a JSON object"),
    (json.dumps({"eps_c": 0.354}), "required field 'a' is missing"),
])
def test_broken_files_are_named(tmp_path, text, match):
    # reason: a truncated or mistyped cache ended in JSONDecodeError / KeyError tracebacks
    p = tmp_path / "c.json"
    p.write_text(text)
    with pytest.raises(ParameterError, match=match):
        cache.load(p)


def test_the_package_cache_passes_its_schema():
    # reason: the committed file must load through the same checks as any other
    d = cache.load()
    assert -10 <= d["a"] <= -0.1 and 0 < d["eps_c"] < 0.4563


def test_quick_recompute_writes_to_a_temporary_file_by_default():
    # reason: `inner --recompute --quick` wrote into the current folder while its help said
    # "a temporary file"; without --out it must not touch the package cache either
    import tempfile

    p = cache.output_path(quick=True)
    assert p.parent == Path(tempfile.gettempdir()) and p != cache.default_path()
    assert cache.output_path(quick=False) == cache.default_path()

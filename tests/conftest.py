"""Fixtures shared by the test modules."""

import json

import pytest

from inner import cache as cache_module


@pytest.fixture
def cache_file(tmp_path, monkeypatch):
    """``cache_file(constants)``: the package cache replaced by a temporary file holding
    ``constants`` (plumbing tests of the CLI, not the inner FE); returns ``constants``."""
    def make(constants, b: float = 1.0):
        path = tmp_path / "inner_constants.json"
        path.write_text(json.dumps({"eps_c": constants.eps_c, "a": constants.a, "b": b,
                                    "uncertainty": {}, "provenance": {"test": True}}))
        monkeypatch.setattr(cache_module, "default_path", lambda: path)
        return constants
    return make

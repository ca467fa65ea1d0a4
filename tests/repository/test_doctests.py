"""The docstring examples of the package run and print what they say (they are documentation
that must not drift from the code)."""

import doctest
import importlib
import pkgutil

import pytest

import inner
import outer
import sulcasym


def _modules_with_examples():
    names = []
    for pkg in (outer, inner, sulcasym):
        names.append(pkg.__name__)
        for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            names.append(info.name)
    out = []
    for name in sorted(names):
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin and ">>>" in open(spec.origin).read():
            out.append(name)
    return out


# a full-resolution linear FE solve (n = 64, ~1e4 dofs, seconds): with the heavy validation
HEAVY = {"outer.linear_fe"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in HEAVY else n
                                  for n in _modules_with_examples()])
def test_docstring_examples(name):
    # reason: every example is an exact statement about the code (doctest compares the printed
    # text); a module with examples must run them all without a failure
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0, result

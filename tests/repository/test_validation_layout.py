"""The layout of ``validation/`` and ``benchmarks/``: scripts import shared modules, never scripts.

A file with an ``if __name__ == "__main__":`` block is a script (run as ``python
validation/NAME.py``); the others in ``validation/`` are the modules the scripts share,
found on ``sys.path[0]`` (the scripts' directory). Read from the source (``ast``), nothing run.
"""

from __future__ import annotations

import ast
import pathlib

ROOT = pathlib.Path(__file__).parents[2]


def _tree(path: pathlib.Path) -> ast.Module:
    return ast.parse(path.read_text(), filename=str(path))


def _is_script(tree: ast.Module) -> bool:
    return any(isinstance(n, ast.If) and "__main__" in ast.unparse(n.test) for n in tree.body)


def _imported(tree: ast.Module) -> set[str]:
    """The top-level names of every module imported anywhere in ``tree``."""
    out = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            out |= {a.name.split(".")[0] for a in n.names}
        elif isinstance(n, ast.ImportFrom) and n.level == 0 and n.module:
            out.add(n.module.split(".")[0])
    return out


def _validation() -> dict[str, ast.Module]:
    return {p.stem: _tree(p) for p in sorted((ROOT / "validation").glob("*.py"))}


def test_no_script_imports_a_script():
    # reason: helpers that several studies share live in a module beside them; a script that
    # imports another script runs against whatever that script's main does at import time
    files = _validation() | {p.stem: _tree(p) for p in sorted((ROOT / "benchmarks").glob("*.py"))}
    scripts = {name for name, t in files.items() if _is_script(t)}
    modules = set(_validation()) - scripts
    assert modules, "validation/ has no shared modules"
    bad = {name: sorted(_imported(t) & scripts) for name, t in files.items() if _imported(t) & scripts}
    assert not bad, f"scripts imported as modules: {bad}"


def test_the_library_does_not_import_the_studies():
    # reason: the studies depend on the library, never the reverse (issue 25, item 4)
    names = set(_validation()) | {"validation", "benchmarks"}
    bad = {}
    for pkg in ("sulcasym", "inner", "outer"):
        for p in sorted((ROOT / pkg).rglob("*.py")):
            hit = _imported(_tree(p)) & names
            if hit:
                bad[str(p.relative_to(ROOT))] = sorted(hit)
    assert not bad, f"library modules import validation/benchmarks code: {bad}"

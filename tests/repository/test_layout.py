"""The package layout: dependencies point one way (outer <- inner <- sulcasym <- sulcasym.cli),
no import circle anywhere, the CLI imported by nothing in the library, and no library module
imports a validation study or a benchmark.

The graph is read from the source (``ast``), every ``import`` counted, those inside functions
too (a lazy import is still a dependency)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("outer", "inner", "sulcasym")
LAYER = {"outer": 0, "inner": 1, "sulcasym": 2}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path: Path, name: str, modules: set) -> set:
    """The project modules ``name`` imports (``from . import x`` counts as ``package.x`` when
    that is a module)."""
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in modules:
                t = t.rpartition(".")[0]
            if t and t != name:
                out.add(t)
    return out


def _graph() -> dict:
    files = {(_module_name(p)): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}
    modules = set(files)
    return {m: _imports(p, m, modules) for m, p in files.items()}


GRAPH = _graph()


def _cycle_members(graph: dict) -> list:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def _is_package_edge(a: str, b: str) -> bool:
    """``a`` is a package's ``__init__`` re-exporting its own submodule ``b`` (or ``b`` is the
    package of ``a``): not a dependency between concepts."""
    return b.startswith(a + ".") or a.startswith(b + ".")


def test_no_import_circle():
    # reason: a circle makes every module of it depend on all the others (the CLI had one of
    # four modules); package __init__ re-exports of their own submodules are not counted
    graph = {a: {b for b in bs if not _is_package_edge(a, b)} for a, bs in GRAPH.items()}
    assert _cycle_members(graph) == []


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_dependencies_point_one_way(module):
    # reason: outer is the base layer, inner may use outer, only sulcasym composes both; the
    # CLI is on top: nothing in the library imports it
    layer = LAYER[module.split(".")[0]]
    for dep in GRAPH[module]:
        assert LAYER[dep.split(".")[0]] <= layer, f"{module} imports {dep}, a layer above it"
        if dep.startswith("sulcasym.cli"):
            assert module.startswith("sulcasym.cli") or module == "sulcasym.__main__", \
                f"{module} imports the CLI {dep}"


def test_library_imports_no_study_or_benchmark():
    # reason: validation/ and benchmarks/ are scripts over the library, never under it
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                         else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
                for n in names:
                    assert n.split(".")[0] not in ("validation", "benchmarks"), f"{path}: {n}"


def test_the_graph_sees_imports():
    # reason: a parser that found no edge would pass the tests above vacuously; the CLI's
    # package must be seen importing the theory and the theory importing outer
    assert "sulcasym.theory.patterns" in GRAPH["sulcasym.cli.theory"] or \
        "sulcasym.theory" in GRAPH["sulcasym.cli.theory"]
    assert any(d.startswith("outer.") for d in GRAPH["sulcasym.theory.patterns"])
    assert _cycle_members({"a": {"b"}, "b": {"a"}}) == [["a", "b"]]

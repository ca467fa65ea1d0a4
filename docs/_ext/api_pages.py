"""Directives that lay out the API reference from the packages themselves.

``.. public-api:: sulcasym``
    An autosummary table of the names in the package's ``__all__`` (the top-level public API;
    sulcasym exports them lazily), then the autodoc entry of each, documented under the
    package's name (``sulcasym.alpha``), so the page follows ``__all__`` without a list here.

``.. package-modules:: outer``
    One section per public module of the package (``pkgutil.walk_packages``; names with a
    leading underscore are private), each an ``automodule`` of the names that module defines
    (re-exports are documented where they are defined, once). ``:exclude:`` takes module names
    left out of the reference.

Both expand to reStructuredText, so they are used from ``.rst`` pages.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles


def _kind(obj) -> str:
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if callable(obj):
        return "function"
    return "data"


class _RstDirective(SphinxDirective):
    def _parse(self, lines: list[str]) -> list[nodes.Node]:
        node = nodes.section() if self.has_titles else nodes.container()
        node.document = self.state.document
        content = StringList(lines, source=f"<{self.name} {self.arguments[0]}>")
        nested_parse_with_titles(self.state, content, node)
        return node.children

    has_titles = False


class PublicApi(_RstDirective):
    """The ``__all__`` of one package: summary table, then each entry."""

    required_arguments = 1

    def run(self):
        name = self.arguments[0]
        module = importlib.import_module(name)
        names = [n for n in module.__all__ if not n.startswith("__")]
        lines = [f".. currentmodule:: {name}", "", ".. autosummary::", ""]
        lines += [f"   {n}" for n in names] + [""]
        for n in names:
            kind = _kind(getattr(module, n))
            lines.append(f".. auto{kind}:: {n}")
            if kind == "class":
                lines.append("   :members:")
            lines.append("")
        return self._parse(lines)


def public_modules(package: str, exclude: set[str]) -> list[str]:
    pkg = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(pkg.__path__, package + "."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return [n for n in sorted(names) if n not in exclude]


def defined_names(module) -> list[str]:
    """Public names the module defines itself (not imported ones), in source order."""
    out = []
    for n, obj in vars(module).items():
        if n.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isclass(obj) or inspect.isfunction(obj):
            out.append(n)
    return out


class PackageModules(_RstDirective):
    """Every public module of a package, one section each."""

    required_arguments = 1
    option_spec = {"exclude": directives.unchanged}
    has_titles = True

    def run(self):
        package = self.arguments[0]
        exclude = set((self.options.get("exclude") or "").split())
        lines = []
        for name in public_modules(package, exclude):
            module = importlib.import_module(name)
            members = defined_names(module)
            lines += [f"``{name}``", "-" * (len(name) + 4), "", f".. automodule:: {name}"]
            if members:
                lines.append(f"   :members: {', '.join(members)}")
            lines.append("")
        return self._parse(lines)


def setup(app):
    app.add_directive("public-api", PublicApi)
    app.add_directive("package-modules", PackageModules)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

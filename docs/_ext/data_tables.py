"""Tables made from the data files when the site is built, never typed into a page.

``{data-table} NAME``
    A table computed by the builder ``NAME`` of :data:`data_sources.BUILDERS` from the files
    under ``docs/data/`` or ``inner/data/`` (or, for the theory's own numbers, from the
    package). Options are passed to the builder (e.g. ``:file:``, ``:support:``).

``{md-table} PATH``
    A Markdown table copied from a data file that a validation script wrote (``PATH`` relative
    to ``docs/data/``): the ``:index:``-th table (default 0) after the first line that contains
    ``:after:`` (default: from the top of the file).

Both build docutils table nodes, so the tables look alike whatever their source. Inline
markup in a cell: backticks for literals, ``**...**`` for bold, ``$...$`` for maths.
"""

from __future__ import annotations

import re
from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

import data_sources

_INLINE = re.compile(r"(`[^`]+`|\*\*[^*]+\*\*|\$[^$]+\$)")


def inline(text: str) -> list[nodes.Node]:
    """Cell text with literals, bold and maths as nodes."""
    out: list[nodes.Node] = []
    for part in _INLINE.split(text):
        if not part:
            continue
        if part.startswith("`"):
            out.append(nodes.literal(part[1:-1], part[1:-1]))
        elif part.startswith("**"):
            out.append(nodes.strong(part[2:-2], part[2:-2]))
        elif part.startswith("$") and len(part) > 2:
            out.append(nodes.math(part[1:-1], part[1:-1]))
        else:
            out.append(nodes.Text(part))
    return out


def table_node(header: list[str], rows: list[list[str]], caption: str | None = None) -> nodes.table:
    """A docutils table: one header row, string cells."""
    width = len(header)
    table = nodes.table(classes=["data-table"])
    if caption:
        table += nodes.title(caption, "", *inline(caption))
    group = nodes.tgroup(cols=width)
    table += group
    for _ in range(width):
        group += nodes.colspec(colwidth=1)

    def row_node(cells):
        row = nodes.row()
        for cell in list(cells) + [""] * (width - len(cells)):
            entry = nodes.entry()
            entry += nodes.paragraph("", "", *inline(str(cell)))
            row += entry
        return row

    head = nodes.thead()
    head += row_node(header)
    body = nodes.tbody()
    for r in rows:
        body += row_node(r)
    group += head
    group += body
    return table


def markdown_tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """The pipe tables of a Markdown text, in order: ``(header, rows)`` each."""
    tables, block = [], []
    for line in text.splitlines() + [""]:
        if line.lstrip().startswith("|"):
            block.append(line.strip())
            continue
        if len(block) >= 2:
            cells = [_split_row(b) for b in block]
            tables.append((cells[0], [c for c in cells[2:]]))
        block = []
    return tables


def _split_row(line: str) -> list[str]:
    body = line.strip().strip("|")
    parts = re.split(r"(?<!\\)\|", body)
    return [p.strip().replace("\\|", "|") for p in parts]


class MarkdownTable(SphinxDirective):
    required_arguments = 1
    option_spec = {"after": directives.unchanged, "index": directives.nonnegative_int,
                   "caption": directives.unchanged}

    def run(self):
        path = data_sources.DATA / self.arguments[0]
        self.env.note_dependency(str(path))
        text = path.read_text()
        after = self.options.get("after")
        if after:
            pos = text.find(after)
            if pos < 0:
                raise self.error(f"{path.name}: no line with {after!r}")
            text = text[pos:]
        tables = markdown_tables(text)
        index = self.options.get("index", 0)
        if index >= len(tables):
            raise self.error(f"{path.name}: {len(tables)} tables after {after!r}, asked for number {index}")
        header, rows = tables[index]
        return [table_node(header, rows, self.options.get("caption"))]


class DataTable(SphinxDirective):
    required_arguments = 1
    option_spec = {k: directives.unchanged for k in ("file", "support", "caption", "cases", "rows")}

    def run(self):
        name = self.arguments[0]
        if name not in data_sources.BUILDERS:
            raise self.error(f"unknown data table {name!r}; known: {', '.join(sorted(data_sources.BUILDERS))}")
        table = data_sources.BUILDERS[name](self.options)
        for f in table.files:
            self.env.note_dependency(str(f))
        return [table_node(table.header, table.rows, self.options.get("caption", table.caption))]


def setup(app):
    app.add_directive("data-table", DataTable)
    app.add_directive("md-table", MarkdownTable)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


"""The jupytext notebooks of ``notebooks/`` as documentation pages, executed in quick mode.

The notebooks are percent scripts that read ``QUICK``, ``OUT`` (and ``SWEEP_TABLE``) from their
globals, defaulting to a full-resolution run. When the site is built, each one is converted to
``docs/notebooks/<name>.ipynb`` (not under version control) with two cells added after its
title: a note saying how the page was made, and a hidden cell that sets ``QUICK = True``, a
temporary ``OUT`` and the committed sweep table. myst-nb then executes the notebook once per
build (its cache keeps the outputs between local rebuilds of unchanged notebooks) and renders
its figures. The scripts themselves are not changed: ``python notebooks/NAME.py`` still runs at
full resolution.

The build is also the notebooks' test: a hidden last cell asserts what
``tests/repository/test_notebooks.py`` asserts (:data:`CHECKS`), and an error in any cell fails
the build (``nb_execution_raise_on_error``). So a CI run executes each notebook once, here; the
pytest versions are marked ``slow`` and run on request.
"""

from __future__ import annotations

from pathlib import Path

import jupytext
import nbformat

NOTEBOOKS = ["fig1_sliding_slab", "fig2_unsupported_slab", "growing_cortex"]

NOTE = (
    "This page is the notebook `notebooks/{name}.py`, executed when the documentation is built, "
    "in its quick mode (`QUICK = True`: coarse meshes about the crease tip and short branches, "
    "so the finite-element numbers are those of the coarse meshes). "
    "`python notebooks/{name}.py` runs it at full resolution and writes the figures to "
    "`{out}/`; `jupytext --to notebook notebooks/{name}.py` opens it as a notebook."
)
#: The note of a notebook whose quick mode is not about meshes.
NOTES = {"growing_cortex": (
    "This page is the notebook `notebooks/{name}.py`, executed when the documentation is built, "
    "in its quick mode (`QUICK = True`: 12 modulus ratios instead of 30). "
    "`python notebooks/{name}.py` runs the 30 and writes the figure to `{out}/`; "
    "`jupytext --to notebook notebooks/{name}.py` opens it as a notebook.")}


#: The checks of ``tests/repository/test_notebooks.py``, run as a hidden last cell (keep the two
#: alike: the tolerances and their reasons are stated there).
CHECKS = {
    "fig1_sliding_slab": (
        "for _f in ('fig1a.png', 'fig1b.png', 'fig1c.png'):\n"
        "    assert (OUT / _f).stat().st_size > 10_000, _f\n"
        "for _L, _rec in records.items():\n"
        "    assert abs(_rec['alpha_fe'] / _rec['alpha_theory'] - 1) <= 0.12, _L\n"
        "    assert abs(_rec['alpha_fe_energy'] / _rec['alpha_theory'] - 1) <= 0.08, _L\n"
        "    assert abs(_rec['eps_c_fe'] - _rec['eps_c']) < 2e-3, _L\n"),
    "fig2_unsupported_slab": (
        "assert (OUT / 'fig2.png').stat().st_size > 10_000\n"
        "for _faces, _rec in records.items():\n"
        "    assert _rec['alpha_fe'] < 0 and _rec['alpha_theory'] < 0, _faces\n"
        "assert abs(buckled.points[0].eps - buckled.eps_buckling) < 1e-3\n"
        "assert buckled.points[-1].eps < buckled.points[0].eps - 1e-3\n"),
    # the grown cortex: the figure is drawn; each diagram's rows crease first exactly above its
    # R* and wrinkle first below it; the minimal wrinkling growth ratio rises with R; the FE
    # records have both sides, alpha within 5 % (crease) and g_w within 1 % (wrinkle)
    "growing_cortex": (
        "assert (OUT / 'growing_cortex.png').stat().st_size > 10_000\n"
        "for _d in diagrams.values():\n"
        "    for _r in _d.rows:\n"
        "        assert (_r.first_instability == 'crease') == (_r.R > _d.R_star), _r.R\n"
        "    _e = [_r.eps_wrinkle for _r in _d.rows]\n"
        "    assert all(b >= a - 1e-12 for a, b in zip(_e, _e[1:]))\n"
        "assert {_c[0] for _c in checks} == {'crease', 'wrinkle'}\n"
        "for _kind, _R, _L, _err in checks:\n"
        "    assert abs(_err) < (0.05 if _kind == 'crease' else 0.01), (_kind, _R, _L, _err)\n"),
}


def _hidden_setup(root: Path) -> str:
    table = root / "docs" / "data" / "fig1c_sweep.csv"
    return ("import tempfile\n"
            "QUICK = True\n"
            "OUT = tempfile.mkdtemp(prefix='sulcasym-docs-')\n"
            f"SWEEP_TABLE = {str(table)!r}\n")


def notebook_for_docs(script: Path, root: Path) -> nbformat.NotebookNode:
    """The notebook of ``script`` with the note and the hidden quick-mode cell after its title."""
    nb = jupytext.read(script, fmt="py:percent")
    name = script.stem
    out = (name if name in NOTES else name.split("_")[0]) + "_output"
    note = nbformat.v4.new_markdown_cell(NOTES.get(name, NOTE).format(name=name, out=out))
    setup = nbformat.v4.new_code_cell(_hidden_setup(root))
    setup.metadata["tags"] = ["remove-cell"]
    nb.cells[1:1] = [note, setup]
    if name in CHECKS:
        check = nbformat.v4.new_code_cell(CHECKS[name])
        check.metadata["tags"] = ["remove-cell"]
        nb.cells.append(check)
    for cell in nb.cells:  # stable ids: an unchanged script gives a byte-identical notebook
        cell.pop("id", None)
    nb.nbformat, nb.nbformat_minor = 4, 4
    return nb


def write_notebook_pages(app) -> None:
    docs = Path(app.srcdir)
    root = docs.parent
    target = docs / "notebooks"
    target.mkdir(exist_ok=True)
    for name in NOTEBOOKS:
        text = nbformat.writes(notebook_for_docs(root / "notebooks" / f"{name}.py", root), version=4)
        path = target / f"{name}.ipynb"
        if not path.exists() or path.read_text() != text:  # untouched: no re-read, no re-run
            path.write_text(text)


def setup(app):
    app.connect("builder-inited", write_notebook_pages)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""Figures made from the data files when the site is built, never committed as images.

``{data-figure} NAME``
    The figure of the builder ``NAME`` of :data:`FIGURES`, drawn from its files and written to
    ``docs/_generated/NAME.png`` (not tracked), shown as an image; the page is rebuilt when one
    of the files changes. ``:alt:`` gives the alternative text.
"""

from __future__ import annotations

import json
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

DOCS = Path(__file__).resolve().parents[1]
DATA = DOCS / "data"
OUT = DOCS / "_generated"
FIGURES = {}


def figure(name):
    def register(f):
        FIGURES[name] = f
        return f
    return register


@figure("depth-fe")
def depth_fe():
    """The depth law with its error band against the FE branches of ``docs/data/depth_fe/`` and
    the sliding slab's ``docs/data/slab_L2_meshes/n8`` (the check of ``tests/theory/test_depth_fe.py``)."""
    import numpy as np

    from sulcasym.constants import load_cached_constants
    from sulcasym.plotting.depth import plot_depth_check
    from sulcasym.theory import alpha
    from sulcasym.theory.depth import record_check

    files = {"sliding, L = 2": DATA / "slab_L2_meshes" / "n8" / "slab_sliding_one_L2_lr0.json",
             "bonded, L = 2": DATA / "depth_fe" / "bonded_L2_one.json",
             "free, L = 2.4, one face": DATA / "depth_fe" / "free_L2.4_one.json",
             "free, L = 2.4, both faces": DATA / "depth_fe" / "free_L2.4_both.json"}
    meshes = sorted((DATA / "slab_L2_meshes").glob("*/slab_sliding_one_L2_lr0.json"))
    c = load_cached_constants()
    cases = {}
    for title, f in files.items():
        rec = json.loads(f.read_text())
        law = alpha(rec["L"], rec["support"], rec["faces"], c).crease_law
        cases[title] = (law, record_check(rec, law))
    a = np.array([json.loads(m.read_text())["alpha_fe_energy"] for m in meshes])
    fe = float(np.ptp(a) / json.loads(meshes[0].read_text())["alpha_theory"])
    return plot_depth_check(cases, fe_error=fe), list(files.values()) + meshes


class DataFigure(SphinxDirective):
    required_arguments = 1
    option_spec = {"alt": directives.unchanged}

    def run(self):
        name = self.arguments[0]
        if name not in FIGURES:
            raise self.error(f"data-figure: no builder {name!r} (known: {', '.join(FIGURES)})")
        fig, files = FIGURES[name]()
        OUT.mkdir(exist_ok=True)
        path = OUT / f"{name}.png"
        fig.savefig(path, dpi=130, bbox_inches="tight")
        for f in files:
            self.env.note_dependency(str(f))
        uri = "/" + path.relative_to(DOCS).as_posix()  # absolute: relative to the source folder
        return [nodes.image(uri=uri, alt=self.options.get("alt", name))]


def setup(app):
    app.add_directive("data-figure", DataFigure)
    return {"parallel_read_safe": True}

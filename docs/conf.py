"""Sphinx configuration of the sulcasym documentation.

Build (warnings are errors, as in CI)::

    python -m pip install -e ".[docs]"
    sphinx-build -W --keep-going -b html docs docs/_build/html

Markdown pages are read by MyST (through myst-nb); the two jupytext notebooks of
``notebooks/`` are executed once per build in their quick mode (``_ext/notebook_pages.py``);
the tables of the validation pages are made from the files under ``docs/data/`` and
``inner/data/`` when the site is built (``_ext/data_tables.py``); the CLI reference comes from
the argparse parser (sphinx-argparse) and the API reference from the numpydoc docstrings.
"""

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))  # the packages of this checkout, before any installed copy
sys.path.insert(0, str(DOCS / "_ext"))

import sulcasym  # noqa: E402

project = "sulcasym"
author = "the sulcasym authors"
copyright = "the sulcasym authors"
release = sulcasym.__version__
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinxarg.ext",
    "data_tables",
    "data_figures",
    "api_pages",
    "notebook_pages",
    "command_output",
]

exclude_patterns = ["_build", "_generated", "data", "figures", "_ext", "**.ipynb_checkpoints", "notebooks/*.py"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"

# MyST: $...$ and $$...$$ maths, ::: fences, definition lists, anchors for ## and ### headings
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# myst-nb: the notebooks run once per build (cached between local rebuilds); an error fails it
nb_execution_mode = "cache"
nb_execution_timeout = 900
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

# autodoc + numpydoc: the docstrings as written (numpydoc sections), members in source order
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types
autosummary_generate = False
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

html_theme = "pydata_sphinx_theme"
html_title = f"sulcasym {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_static_path = []
html_show_sourcelink = False

"""Provenance of what the validation scripts write: the command, with paths named in the repository.

A file under ``docs/data/`` says how to make it again: the command that wrote it, each path
argument named relative to the repository root. A path outside the repository (a store of FE
branches that is not committed) is named by its last two components, ``.../STORE/NAME``, so no
machine's directory layout is recorded.

Scripts are run from the repository root as ``python validation/NAME.py ...``; this module sits
beside them and is imported as ``provenance``.
"""

from __future__ import annotations

import contextlib
import io
import sys
from pathlib import Path

#: The repository root (the parent of ``validation/``).
REPO = Path(__file__).resolve().parent.parent


def repo_path(path) -> str:
    """``path`` as provenance names it: relative to the repository root when inside it (a
    relative ``path`` is taken from the working directory), else ``.../PARENT/NAME``."""
    p = Path(path).resolve()
    try:
        return p.relative_to(REPO).as_posix() or "."
    except ValueError:
        return ".../" + "/".join(p.parts[-2:])


def command(script: str, argv=None) -> str:
    """The command line ``python validation/NAME.py ARGS`` of ``script`` (its ``__file__``)
    with ``argv`` (default ``sys.argv[1:]``); each argument that names a path (contains a
    ``/`` and is not an option) is given by :func:`repo_path`."""
    args = sys.argv[1:] if argv is None else list(argv)
    shown = [repo_path(a) if "/" in a and not a.startswith("-") else a for a in args]
    return " ".join(["python", repo_path(script)] + shown)


class _Tee(io.TextIOBase):
    def __init__(self, *streams):
        self.streams = streams

    def write(self, s):
        for st in self.streams:
            st.write(s)
        return len(s)

    def flush(self):
        for st in self.streams:
            st.flush()


@contextlib.contextmanager
def markdown_output(path, script: str, argv, title: str):
    """Print as usual and, if ``path`` is given, also write what was printed to ``path`` under a
    header: ``# TITLE`` and the command (:func:`command` of ``script`` and ``argv``). The file
    is written only if the block completes."""
    if path is None:
        yield
        return
    buf = io.StringIO()
    with contextlib.redirect_stdout(_Tee(sys.stdout, buf)):
        yield
    Path(path).write_text(f"# {title.rstrip('.')}\n\nOutput of `{command(script, argv)}`.\n\n" + buf.getvalue())

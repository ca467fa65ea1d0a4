"""``{command-output} sulcasym ARGS...``: a command of the CLI and what it prints, run when the
site is built (so the page shows the current output, not a copy).

The command runs as ``python -m sulcasym ARGS`` from the repository root with the Python that
builds the documentation; its standard output (and standard error, after it) is shown below a
``$ sulcasym ARGS`` line. ``:returncode:`` states the exit status the command must end with
(default 0); any other status fails the build.
"""

from __future__ import annotations

import shlex
import subprocess
import sys
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[2]


class CommandOutput(SphinxDirective):
    required_arguments = 1
    final_argument_whitespace = True
    option_spec = {"returncode": directives.nonnegative_int}

    def run(self):
        argv = shlex.split(self.arguments[0])
        if argv[0] != "sulcasym":
            raise self.error("command-output runs sulcasym commands only")
        proc = subprocess.run([sys.executable, "-m", "sulcasym", *argv[1:]], cwd=ROOT, capture_output=True,
                              text=True, timeout=600)
        expected = self.options.get("returncode", 0)
        if proc.returncode != expected:
            raise self.error(f"`{self.arguments[0]}` exited with {proc.returncode} (expected {expected}):\n"
                             f"{proc.stderr[-2000:]}")
        text = f"$ {self.arguments[0]}\n{proc.stdout.rstrip()}"
        if proc.stderr.strip():
            text += "\n" + proc.stderr.rstrip()
        if expected:
            text += f"\n$ echo $?\n{expected}"
        block = nodes.literal_block(text, text)
        block["language"] = "console"
        return [block]


def setup(app):
    app.add_directive("command-output", CommandOutput)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

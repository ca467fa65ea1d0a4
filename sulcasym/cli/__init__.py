"""Command-line interface: ``sulcasym <command> ...`` (also ``python -m sulcasym``).

Each subcommand is a module (or class) with ``NAME``, ``HELP``, ``add_args(parser)`` and
``run(args) -> int``, listed in :data:`COMMANDS`; this file only wires them and turns every
way a run can end into an exit status:

- 0: success (also when the reader of stdout closes the pipe early: ``... | head``);
- 2: invalid input or a failed computation: one line ``sulcasym CMD: error: ...`` on stderr,
  in the command line's words (its options, not the library's parameter names), and with
  ``--json`` the object ``{"error": ..., "parameter": ..., "input": ...}`` on stdout;
- 3: a search that selects nothing (``wavelength``: the reduced energy is lowest on an edge of
  the range searched), said in one line with the edge and the way the energy falls;
- 130: interrupted (Ctrl-C), one line on stderr;
- 1: an internal error (a bug): one line, and the traceback with ``-v``.
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import sys
import warnings

from outer.errors import ParameterError, SulcasymError, convergence_chain

from .. import __version__
from . import depth, inner, phase_diagram, simulate, sweep, theory, thresholds
from .common import CliUsageError, Parser, cli_words, emit_error

__all__ = ["main", "build_parser", "COMMANDS"]

log = logging.getLogger("sulcasym.cli")

# The command modules import the library inside their run(): `sulcasym --help` and a usage
# error cost the parser, not the theory (sympy, scipy.sparse) or the FE.
# the subcommands, in the order of the help text; a new one is one more entry here
COMMANDS = [thresholds, theory.Alpha, theory.Wavelength, depth.Depth, theory.Plot, inner, simulate,
            phase_diagram, sweep]

VERBOSE_HELP = "log progress to stderr (also accepted after the subcommand)"


def build_parser() -> Parser:
    """The argument parser with every subcommand."""
    parser = Parser(
        prog="sulcasym",
        description="Scale and nature of sulcus (crease) patterns in compressed soft layers: slabs "
                    "on supports and films on substrates.")
    parser.add_argument("--version", action="version", version=f"sulcasym {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help=VERBOSE_HELP)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in COMMANDS:
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                       help=VERBOSE_HELP)
        module.add_args(p)
        p.set_defaults(handler=module.run)
    return parser


def _command(argv) -> str:
    names = {m.NAME for m in COMMANDS}
    return next((a for a in argv if a in names), "")


def _flag_parameter(message: str) -> str | None:
    """The parameter of a usage error: ``'L'`` from argparse's ``"argument --L: ..."``, the
    first missing option of ``"the following arguments are required: --support, ..."``, the
    first unknown word of ``"unrecognized arguments: --bogus"``."""
    for pattern in (r"argument (?:-+)?([A-Za-z][\w-]*)", r"the following arguments are required: "
                    r"(?:-+)?([A-Za-z][\w-]*)", r"unrecognized arguments: (?:-+)?(\S+)"):
        m = re.match(pattern, message)
        if m:
            return m.group(1).replace("-", "_")
    return None


class _StderrHandler(logging.StreamHandler):
    """A handler writing to the ``sys.stderr`` of the moment a line is written (not of the
    moment it was made: a caller may have redirected stderr since)."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value):
        pass


def _quiet_logging(verbose: bool) -> None:
    """Log lines on stderr with ``-v`` only (the package's at INFO, other libraries' at
    WARNING); without it every logger is silent, Dask's own handlers included."""
    root = logging.getLogger()
    if not any(getattr(h, "_sulcasym", False) for h in root.handlers):
        handler = _StderrHandler()
        handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
        handler._sulcasym = True
        root.addHandler(handler)
    root.setLevel(logging.INFO if verbose else logging.WARNING)
    logging.disable(logging.NOTSET if verbose else logging.CRITICAL)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0 success, 2 invalid input or failure, 130
    interrupted)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    want_json = "--json" in argv
    cmd = _command(argv)
    try:
        try:
            args = build_parser().parse_args(argv)
        except CliUsageError as exc:
            return emit_error(cmd, str(exc), _flag_parameter(str(exc)), want_json, args=argv)
        _quiet_logging(args.verbose)
        log.info("started: %s", " ".join(argv))
        try:
            from outer.fe.threads import single_threaded  # scipy.sparse: not for --help

            with single_threaded(), warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                try:
                    return int(args.handler(args))
                finally:
                    for w in caught:  # a library's warning is a log line: shown with -v
                        log.info("warning from %s:%d: %s", w.filename, w.lineno, w.message)
        except ParameterError as exc:
            return emit_error(cmd, cli_words(str(exc), exc.parameter), exc.parameter, want_json,
                              args=args)
        except SulcasymError as exc:
            return emit_error(cmd, str(exc), None, want_json, convergence_chain(exc), args=args)
        except (KeyboardInterrupt, BrokenPipeError):
            raise
        except Exception as exc:  # a bug, not bad input: one line, the traceback with -v
            if args.verbose:
                raise
            emit_error(cmd, f"internal error ({type(exc).__name__}: {exc}); please report it "
                            "with the traceback that -v prints", None, want_json)
            return 1
    except KeyboardInterrupt as exc:
        detail = f"; {exc}" if str(exc) else ""
        print(f"sulcasym{' ' + cmd if cmd else ''}: interrupted{detail}", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader closed stdout (e.g. `| head`): it has what it wanted; leave quietly, and
        # point stdout at /dev/null so that the interpreter's final flush cannot fail again
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

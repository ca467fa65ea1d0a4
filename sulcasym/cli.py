"""Command-line interface: ``sulcasym <command> ...`` (also ``python -m sulcasym``).

Each subcommand is a module with ``add_args(parser)`` and ``run(args) -> int``; this file only
wires them and turns the package's errors into a message and a non-zero exit status.
"""

from __future__ import annotations

import argparse
import logging
import sys

from outer.errors import SulcasymError

from . import __version__, cli_inner, cli_simulate, cli_theory, cli_thresholds
from . import cli_sweep

__all__ = ["main", "build_parser"]

COMMANDS = {
    "thresholds": (cli_thresholds, "linear thresholds: Biot's strain and slab buckling"),
    "alpha": (cli_theory.Alpha, "alpha(L) and the reduced energy of periodic patterns"),
    "wavelength": (cli_theory.Wavelength, "the wavelength selected at onset"),
    "plot": (cli_theory.Plot, "plot alpha(L) or the reduced energy"),
    "inner": (cli_inner, "the inner constants eps_c, a, b (cached; --recompute)"),
    "simulate": (cli_simulate, "full nonlinear FE of a slab cell: branch vs theory"),
    "sweep": (cli_sweep, "a grid of simulations on Dask: stored, one table, Fig. 1c"),
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="sulcasym",
        description="Scale and nature of sulcus patterns in compressed elastomer slabs.")
    parser.add_argument("--version", action="version", version=f"sulcasym {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, (module, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_args(p)
        p.set_defaults(handler=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0 success, 2 invalid input or failure)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.handler(args))
    except SulcasymError as exc:
        print(f"sulcasym {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""Argument types, the parser class and output helpers shared by the CLI subcommands (no
physics here).

Every value flag is parsed by a type built on :mod:`outer.validate`, so the CLI accepts
exactly what the library accepts and says why it refuses; a single-value flag given twice
is an error (:class:`StoreOnce`).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys

from outer.errors import ParameterError
from outer.pattern import FACES, SUPPORTS
from outer.validate import L_MAX, L_MIN, check_int, check_period, check_real

from . import __version__

__all__ = ["Parser", "CliUsageError", "StoreOnce", "checked_type", "period", "real", "count",
           "add_support",
           "add_faces", "add_constants", "constants_from", "emit_json", "emit_error", "json_safe",
           "input_spec"]

PERIOD_RANGE = f"{L_MIN:g} <= L <= {L_MAX:g}"


class CliUsageError(Exception):
    """A command line argparse refuses (turned into one line and exit 2 by :func:`main`)."""


class StoreOnce(argparse.Action):
    """``store``, but a flag given twice is an error (``--L 2 --L 3`` is ambiguous)."""

    def __call__(self, parser, namespace, values, option_string=None):
        seen = namespace.__dict__.setdefault("_given", set())
        if self.dest in seen:
            parser.error(f"argument {option_string}: given more than once (give it once"
                         + (", with several values" if self.nargs in ("+", "*") else "") + ")")
        seen.add(self.dest)
        setattr(namespace, self.dest, values)


class _DefaultsFormatter(argparse.HelpFormatter):
    """Help that states each default (not for required flags, switches, or ``None``)."""

    def _get_help_string(self, action):
        h = action.help or ""
        d = action.default
        if (action.required or d is None or d is False or d is argparse.SUPPRESS
                or "default" in h or not action.option_strings):
            return h
        return f"{h} (default: %(default)s)"


class Parser(argparse.ArgumentParser):
    """``ArgumentParser`` whose errors raise :class:`CliUsageError` (one line, no usage dump),
    whose value flags are :class:`StoreOnce`, and whose help shows each default."""

    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", _DefaultsFormatter)
        super().__init__(*a, **kw)
        # `--a -1e-9`, `--a -inf`: a negative number in any float notation is a value, not a
        # flag (argparse's own pattern knows only -1 and -1.5)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\d*\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

    def add_argument(self, *names, **kw):
        if names and names[0].startswith("-") and "action" not in kw:
            kw["action"] = StoreOnce
        return super().add_argument(*names, **kw)

    def error(self, message):
        raise CliUsageError(message)


def checked_type(check, what: str):
    """argparse type: parse the text as a real (`what = "real"`) or an integer (`"int"`), then
    apply `check` (an :mod:`outer.validate` checker); its message becomes argparse's."""
    def parse(text: str):
        try:
            value = float(text) if what == "real" else int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'a number' if what == 'real' else 'an integer'}") from None
        try:
            return check(value)
        except ParameterError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    parse.__name__ = what
    return parse


period = checked_type(check_period, "real")
period.__doc__ = f"argparse type for a period ``{PERIOD_RANGE}`` (:func:`outer.validate.check_period`)."


def real(name: str, **bounds):
    """argparse type for a real number checked by :func:`outer.validate.check_real`."""
    return checked_type(lambda v: check_real(v, name, **bounds), "real")


def count(name: str, lo: int, hi: int, reason: str = ""):
    """argparse type for an integer ``lo <= n <= hi``."""
    return checked_type(lambda v: check_int(v, name, lo=lo, hi=hi, reason=reason), "int")


def add_support(parser: argparse.ArgumentParser) -> None:
    """``--support {sliding,bonded,free}`` (required)."""
    parser.add_argument("--support", required=True, choices=SUPPORTS + ("substrate",),
                        help="bottom support: sliding (u2 = 0, shear-free), bonded (u = 0), "
                             "free (unsupported), substrate (film on --substrate-modulus R)")
    from .cli_substrate import add_substrate_args  # lazy: cli_substrate imports this module
    add_substrate_args(parser)


def add_faces(parser: argparse.ArgumentParser) -> None:
    """``--faces {one,both}``."""
    parser.add_argument("--faces", default="one", choices=FACES,
                        help="sulci on the top face only, or on both faces (free slab only; "
                             "the bottom ones shifted by L/2)")


def add_constants(parser: argparse.ArgumentParser) -> None:
    """``--constants FILE``: inner constants from a cache file of :mod:`inner.cache`."""
    parser.add_argument("--constants", default=None, metavar="FILE",
                        help="inner constants from this file (written by `sulcasym inner "
                             "--recompute --out FILE`; validated); default: the package cache")


def constants_from(args):
    """The :class:`~sulcasym.constants.InnerConstants` of ``--constants`` (or the cache)."""
    from .constants import load_cached_constants

    return load_cached_constants(getattr(args, "constants", None))


def json_safe(v):
    """``v`` with non-finite floats replaced by ``None`` (recursively), for strict JSON."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v


def input_spec(args) -> dict:
    """The command's inputs as parsed (what a JSON result echoes)."""
    skip = {"handler", "json", "csv", "verbose", "_given"}
    return json_safe({k: v for k, v in vars(args).items() if k not in skip})


def next_order_json(n) -> dict:
    """The next-order keys of an ``alpha --json`` row, from a
    :class:`~sulcasym.next_order.NextOrderResult` (slab or film)."""
    return {"kappa": n.kappa, "kappa_energy_route": n.kappa_energy_route,
            "reduced_energy_next_order": n.reduced_energy_coefficient, "b": n.b,
            "degree3_amplitude": n.degree3_amplitude, "depth_gauge": n.gauge}


def emit_json(data: dict, args=None) -> None:
    """Print ``data`` as JSON (NaN/inf written as null); with ``args``, headed by the
    package version and the input spec."""
    if args is not None:
        data = {"sulcasym_version": __version__, "input": input_spec(args), **data}
    print(json.dumps(json_safe(data), indent=2))


def emit_error(command: str, message: str, parameter: str | None, want_json: bool,
               convergence: list | None = None) -> int:
    """One line on stderr (and the error object on stdout with ``--json``, with the failed
    iterations' ``convergence`` history when there is one); returns 2."""
    message = " ".join(message.split())
    print(f"sulcasym{' ' + command if command else ''}: error: {message}", file=sys.stderr)
    if want_json:
        out = {"error": message, "parameter": parameter, "sulcasym_version": __version__}
        if convergence:
            out["convergence"] = convergence
        print(json.dumps(out))
    return 2

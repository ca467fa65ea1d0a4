"""Argument types, the problem's options, the parser class and output helpers shared by the
CLI subcommands (no physics here).

Every value flag is parsed by a type built on :mod:`outer.validate`, so the CLI accepts
exactly what the library accepts and says why it refuses; a single-value flag given twice
is an error (:class:`StoreOnce`). The problem (:class:`outer.problem.Problem`) is built from
its options in one place, :func:`problem_from_args`, and passed the same way to every command.
"""

from __future__ import annotations

import argparse
import json
import re
import sys

from outer.errors import ParameterError
from outer.problem import FACES, LOADINGS, SUPPORT_NAMES, Problem
from outer.substrate import Substrate
from outer.validate import (D_MAX, D_MIN, L_MAX, L_MIN, R_MAX, R_MIN, check_dipole, check_int,
                            check_modulus_ratio, check_period, check_real, check_strain,
                            check_substrate_depth)

from .. import __version__
from ..serialize import json_safe

__all__ = ["Parser", "CliUsageError", "StoreOnce", "checked_type", "period", "real", "count",
           "add_problem", "problem_from_args", "add_constants", "add_constant_overrides",
           "constants_from", "emit_json", "emit_error", "input_spec", "cli_words", "OPTIONS",
           "modulus_ratio", "substrate_depth", "EXIT_NO_SELECTION"]

PERIOD_RANGE = f"{L_MIN:g} <= L <= {L_MAX:g}"
#: The most values a list option takes (``--L``, ``--ratios``, ...): checked before any value
#: is used, so that a typo cannot ask for a computation without end.
MAX_VALUES = 10_000
#: Exit status of a search that selects nothing (``wavelength``: the energy is lowest on an
#: edge of the range). 2 is bad input, 1 an internal error.
EXIT_NO_SELECTION = 3

#: The options of the command line, by the name of the library parameter they set (the
#: messages of errors raised by the library are turned into the command line's words).
OPTIONS = {"L": "--L", "Ls": "--L", "L_min": "--L-min", "L_max": "--L-max", "L_range": "--L-min/--L-max",
           "support": "--support", "faces": "--faces", "substrate_modulus": "--substrate-modulus",
           "substrate_depth": "--substrate-depth", "eps_c": "--eps-c", "a": "--a", "l_r": "--l-r",
           "constants": "--constants", "out": "--out", "points": "--points", "ratios": "--ratios",
           "higher_order": "--higher-order", "quick": "--quick", "workers": "--workers",
           "scheduler": "--scheduler", "spec": "--spec", "stability_every": "--stability-every",
           "store": "--store", "dry_run": "--dry-run", "loading": "--loading", "material": "--material", "Jm": "--jm", "jm": "--jm", "dashboard": "--dashboard", "next_order": "--next-order", "eps": "--eps", "h": "--h"}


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
        if self.nargs in ("+", "*") and len(values) > MAX_VALUES:
            parser.error(f"argument {option_string}: {len(values)} values, more than the "
                         f"{MAX_VALUES} it takes")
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
        # `--a -1e-9`, `--a -inf`, `--L -1:2:1`: a negative number in any float notation (or a
        # range starting with one) is a value, not a flag (argparse's own pattern knows only -1
        # and -1.5)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\d*\.\d+)([eE][-+]?\d+)?(:\S*)?$|^-(inf|infinity|nan)(:\S*)?$", re.IGNORECASE)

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


modulus_ratio = checked_type(lambda v: check_modulus_ratio(v, "R"), "real")
modulus_ratio.__doc__ = f"argparse type for a modulus ratio ``{R_MIN:g} <= R <= {R_MAX:g}``."
substrate_depth = checked_type(lambda v: check_substrate_depth(v, "D"), "real")
substrate_depth.__doc__ = f"argparse type for a substrate depth ``{D_MIN:g} <= D <= {D_MAX:g}``."


def add_problem(parser: argparse.ArgumentParser, faces: bool = True) -> None:
    """The problem's options: ``--support`` (required), ``--faces`` (unless ``faces=False``),
    ``--substrate-modulus R`` and ``--substrate-depth D`` (with ``--support substrate``)."""
    parser.add_argument("--support", required=True, choices=SUPPORT_NAMES,
                        help="sliding (u2 = 0, shear-free bottom), bonded (u = 0), free "
                             "(unsupported), or substrate (a film on a substrate of modulus ratio "
                             "--substrate-modulus)")
    if faces:
        parser.add_argument("--faces", default="one", choices=FACES,
                            help="sulci on the top face only, or on both faces (free slab only; "
                                 "the bottom ones shifted by L/2)")
    parser.add_argument("--substrate-modulus", type=modulus_ratio, default=None, metavar="R",
                        help=f"with --support substrate: R = mu_substrate / mu_film, "
                             f"{R_MIN:g} <= R <= {R_MAX:g}")
    parser.add_argument("--substrate-depth", type=substrate_depth, default=None, metavar="D",
                        help=f"with --support substrate: depth of the substrate on a rigid base, "
                             f"{D_MIN:g} <= D <= {D_MAX:g} film thicknesses (default: a half-space)")
    add_loading(parser)
    parser.add_argument("--material", default="neo-hookean", choices=("neo-hookean", "gent"),
                        help="the layer's material: neo-hookean, or gent (strain-stiffening, "
                             "with --jm; so far thresholds only: Biot's strain of its half-space)")
    parser.add_argument("--jm", type=checked_type(lambda v: check_real(
        v, "Jm", lo=1e-2, hi=1e8, reason="the Gent locking parameter, I1 - 3 at lock-up; above 1e8 "
                                         "the law is neo-Hookean to 4e-9"), "real"),
                        default=None, metavar="JM", help="with --material gent: its locking parameter "
                                                         "0.01 <= Jm <= 1e8 (I1 - 3 at lock-up)")


def add_loading(parser: argparse.ArgumentParser) -> None:
    """``--loading``: compression (the layer and its substrate compressed together) or growth
    (a film grown on an unstressed substrate)."""
    parser.add_argument("--loading", default="compression", choices=LOADINGS,
                        help="compression: the layer (and its substrate) compressed together; "
                             "growth (a film on a substrate): the film grows in-plane by g on "
                             "an unstressed substrate, its strain eps = 1 - 1/g (lengths by the "
                             "grown film's thickness)")


def growth_json(problem, eps_c: float) -> dict:
    """The growth ratio at the crease threshold, for a grown film (empty otherwise)."""
    return {"g_c": 1.0 / (1.0 - eps_c)} if problem.growth else {}


def growth_text(growth: bool, eps_c: float, digits: int = 6) -> str:
    """`` (growth ratio g_c = ...)`` after ``eps_c`` in a grown film's text output."""
    return f" (growth ratio g_c = {1 / (1 - eps_c):.{digits}f})" if growth else ""


def material_from_args(args, stiffening: bool):
    """``'neo-hookean'`` or the :class:`outer.material.Gent` of ``--material gent --jm JM``; a
    command that does not take a strain-stiffening material yet (``stiffening=False``) refuses it."""
    name, jm = getattr(args, "material", "neo-hookean"), getattr(args, "jm", None)
    if name != "gent":
        if jm is not None:
            raise ParameterError("--jm needs --material gent", parameter="jm")
        return "neo-hookean"
    if jm is None:
        raise ParameterError("--material gent needs --jm JM, its locking parameter (Jm > 0)",
                             parameter="jm")
    if not stiffening:
        raise ParameterError("--material gent is computed by `sulcasym thresholds` only so far (Biot's "
                             "strain of the Gent half-space); the creases of a Gent solid are not yet",
                             parameter="material")
    from outer.material import Gent

    return Gent(jm)


def problem_from_args(args, stiffening: bool = False) -> Problem:
    """The :class:`~outer.problem.Problem` of the parsed options (validated once, here);
    ``stiffening``: the command takes a strain-stiffening material (``--material gent``)."""
    material = material_from_args(args, stiffening)
    R, D = args.substrate_modulus, args.substrate_depth
    faces = getattr(args, "faces", "one")
    if args.support != "substrate":
        if R is not None or D is not None:
            given = "--substrate-modulus" if R is not None else "--substrate-depth"
            raise ParameterError(f"{given} needs --support substrate (got --support {args.support})",
                                 parameter="substrate_modulus" if R is not None else "substrate_depth")
        return Problem(args.support, faces, getattr(args, "loading", "compression"), material)
    if R is None:
        raise ParameterError(f"--support substrate needs --substrate-modulus R, the modulus ratio "
                             f"mu_substrate / mu_film ({R_MIN:g} <= R <= {R_MAX:g})",
                             parameter="substrate_modulus")
    if faces != "one":
        raise ParameterError("--support substrate has creases on the film's top face only: "
                             "--faces one", parameter="faces")
    return Problem(Substrate(R, D), "one", getattr(args, "loading", "compression"), material)


def add_constants(parser: argparse.ArgumentParser) -> None:
    """``--constants FILE``: inner constants from a cache file of :mod:`inner.cache`."""
    parser.add_argument("--constants", default=None, metavar="FILE",
                        help="inner constants from this file (written by `sulcasym inner "
                             "--recompute --out FILE`; validated); default: the package cache")


def add_constant_overrides(parser: argparse.ArgumentParser) -> None:
    """``--eps-c E`` and ``--a A``: one inner constant replaced, the others kept."""
    parser.add_argument("--eps-c", type=checked_type(lambda v: check_strain(v, "eps_c"), "real"),
                        default=None, help="inner eps_c to use instead, 0 < eps_c < eps_B "
                                           "(default: --constants or the package cache)")
    parser.add_argument("--a", type=checked_type(check_dipole, "real"), default=None,
                        help="inner dipole strength to use instead, -10 <= a <= -0.1 (default: "
                             "--constants or the package cache)")


def add_dry_run(parser: argparse.ArgumentParser, what: str) -> None:
    """``--dry-run``: check every input and output path, print what would run and its size,
    start nothing (``what``: the work that is not started)."""
    parser.add_argument("--dry-run", action="store_true",
                        help=f"check every input and the output paths, print what would run and "
                             f"its size, and start nothing (no {what}; nothing is written)")


def constants_from(args):
    """The :class:`~sulcasym.constants.InnerConstants` of ``--constants FILE`` (always read and
    validated when given) or the package cache, with ``--eps-c``/``--a`` replacing one value
    each where the command has them (the others, ``b`` included, kept)."""
    from dataclasses import replace

    from ..constants import load_cached_constants

    c = load_cached_constants(getattr(args, "constants", None))
    eps_c, a = getattr(args, "eps_c", None), getattr(args, "a", None)
    if eps_c is None and a is None:
        return c
    return replace(c, eps_c=c.eps_c if eps_c is None else eps_c, a=c.a if a is None else a,
                   source=f"command line + {c.source}")


def input_spec(args) -> dict:
    """The command's inputs as parsed (what a JSON result echoes)."""
    skip = {"handler", "json", "csv", "verbose", "_given", "run", "argv"}
    return json_safe({k: v for k, v in vars(args).items() if k not in skip})


def next_order_json(n) -> dict:
    """The next-order keys of an ``alpha --json`` row, from a
    :class:`~sulcasym.theory.next_order.NextOrderResult` (slab or film)."""
    return {"kappa": n.kappa, "kappa_energy_route": n.kappa_energy_route,
            "reduced_energy_next_order": n.reduced_energy_coefficient, "b": n.b,
            "degree3_amplitude": n.degree3_amplitude, "depth_gauge": n.gauge}


def emit_json(data: dict, args=None) -> None:
    """Print ``data`` as JSON (NaN/inf written as null); with ``args``, headed by the
    package version and the input spec."""
    if args is not None:
        data = {"sulcasym_version": __version__, "input": input_spec(args), **data}
    print(json.dumps(json_safe(data), indent=2))


def cli_words(message: str, parameter: str | None) -> str:
    """``message`` of a library error in the command line's words: the parameter's name where
    it stands as ``name =`` (or before ``must``/``is``) becomes its option (:data:`OPTIONS`),
    e.g. ``L_min = 0.2`` -> ``--L-min = 0.2``; a message that names no option is headed by
    the refused parameter's option."""
    for name in {parameter, "L_min", "L_max", "L_range"} - {None}:
        option = OPTIONS.get(name)
        if option:
            message = re.sub(rf"(?<![\w\-.]){re.escape(name)}(?=\s*(=|must\b|is\b|to\b|\[))", option, message)
    option = OPTIONS.get(parameter)
    if option and not any(o in message for o in option.split("/")):
        message = f"{option}: {message}"  # the option that was refused, named first
    return message


def emit_error(command: str, message: str, parameter: str | None, want_json: bool,
               convergence: list | None = None, status: int = 2, extra: dict | None = None,
               args=None) -> int:
    """One line on stderr (and the error object on stdout with ``--json``, with the failed
    iterations' ``convergence`` history when there is one, ``extra`` fields, and the input when
    ``args`` were parsed); returns ``status``."""
    message = " ".join(message.split())
    print(f"sulcasym{' ' + command if command else ''}: error: {message}", file=sys.stderr)
    if want_json:
        out = {"error": message, "parameter": parameter, "sulcasym_version": __version__}
        if parameter is None:
            out["notes"] = {"parameter": "the error is not tied to one option"}
        if args is not None and not isinstance(args, list):
            out["input"] = input_spec(args)
        else:  # refused before the options were parsed: the command line as given
            out["input"] = {"command": command or None, "argv": list(args or [])}
        if convergence:
            out["convergence"] = convergence
        out.update(extra or {})
        print(json.dumps(json_safe(out)))
    return status

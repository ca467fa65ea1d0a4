"""Argument types and output helpers shared by the CLI subcommands (no physics here)."""

from __future__ import annotations

import argparse
import json
import math

from outer.errors import ParameterError
from outer.modes import SUPPORTS
from outer.prestress import check_period

from .patterns import FACES

__all__ = ["period", "add_support", "add_faces", "emit_json", "json_safe"]


def period(text: str) -> float:
    """argparse type for a period: a finite number ``0 < L`` (:func:`outer.prestress.check_period`)."""
    try:
        return check_period(text)
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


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
                        help="sulci on the top face only, or on both faces (free slab; the "
                             "bottom ones shifted by L/2)")


def json_safe(v):
    """``v`` with non-finite floats replaced by ``None`` (recursively), for strict JSON."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v


def emit_json(data: dict) -> None:
    """Print ``data`` as JSON (NaN/inf written as null)."""
    print(json.dumps(json_safe(data), indent=2))

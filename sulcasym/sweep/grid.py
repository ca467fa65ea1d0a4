"""The grid of a sweep: axes of slab simulations, from the command line or a TOML file.

Scaling: lengths by the reference slab thickness.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass

from inner.slab.simulation import SimulationSpec
from outer.errors import ParameterError
from outer.problem import FACES, SUPPORT_NAMES, Problem
from outer.substrate import Substrate
from outer.validate import (check_bending_length, check_choice, check_modulus_ratio, check_path,
                            check_sequence, check_simulation_period, check_substrate_depth)

from ..fe.spec import simulation_spec

__all__ = ["SweepGrid", "parse_periods", "load_grid_file", "RESOLUTIONS", "MAX_PERIODS", "MAX_TASKS", "AXES"]

RESOLUTIONS = ("quick", "full")
#: The most periods an ``L`` axis may name (after its ranges are expanded): a range is
#: counted before it is expanded, so that a mistyped step (``0.5:8:1e-9``) is refused at once.
MAX_PERIODS = 10_000
#: The most tasks one grid may name (each is a nonlinear FE branch of minutes).
MAX_TASKS = 10_000


def _choice(allowed):
    def check(value, name):
        return check_choice(value, name, allowed)
    return check


#: The axes of a grid: ``name -> (checker of one value, may the axis be empty)``; the same
#: checkers as the matching command-line options (:mod:`outer.validate`), for a
#: :class:`SweepGrid` and for each field of a sweep file.
AXES = {
    "support": (_choice(SUPPORT_NAMES), False),
    "faces": (_choice(FACES), False),
    "L": (check_simulation_period, False),
    "resolution": (_choice(RESOLUTIONS), False),
    "l_r": (check_bending_length, False),
    "substrate_modulus": (check_modulus_ratio, True),
    "substrate_depth": (check_substrate_depth, True),
}


def _expand(item: str, room: int) -> list[float]:
    """The periods of the range ``'start:stop:step'``, refused before it is expanded if it is
    not three finite numbers, starts outside the simulated periods, or names more than
    ``room`` periods."""
    try:
        start, stop, step = (float(x) for x in item.split(":"))
    except ValueError:
        raise ParameterError(f"L range {item!r} must read start:stop:step (three numbers)",
                             parameter="L") from None
    if not all(math.isfinite(x) for x in (start, stop, step)):
        raise ParameterError(f"L range {item!r}: start, stop and step must be finite numbers",
                             parameter="L")
    if not (step > 0 and stop >= start):
        raise ParameterError(f"L range {item!r} needs step > 0 and stop >= start", parameter="L")
    check_simulation_period(start, "L")
    steps = (stop - start) / step + 1e-9
    if not steps < room:
        left = "" if room == MAX_PERIODS else f"{room} left of the "
        raise ParameterError(f"L range {item!r} names {steps + 1:.3g} periods, more than the "
                             f"{left}{MAX_PERIODS} a sweep may name (MAX_PERIODS); use a coarser "
                             "step", parameter="L")
    n = int(math.floor(steps))
    return [round(start + k * step, 10) for k in range(n + 1)]


def parse_periods(items) -> list[float]:
    """Periods from numbers and ``'start:stop:step'`` ranges (``stop`` included when it lies
    on the grid), in the order given, duplicates dropped.

    ``items`` is a list (the command line's words, or a sweep file's values): numbers, the
    text of a number, or a range. Each period must be a simulated one (``0.5 <= L <= 16``,
    :func:`outer.validate.check_simulation_period`; a bool is not a period); at most
    :data:`MAX_PERIODS` periods in all, each range counted before it is expanded."""
    check_sequence(items, "L", what="periods or start:stop:step ranges")
    out: list[float] = []
    for item in items:
        if isinstance(item, str) and ":" in item:
            out += _expand(item, MAX_PERIODS - len(out))
            continue
        if isinstance(item, str):
            try:
                item = float(item)
            except ValueError:
                raise ParameterError(f"L = {item!r} must be a number or a start:stop:step range",
                                     parameter="L") from None
        out.append(check_simulation_period(item, "L"))
        if len(out) > MAX_PERIODS:
            raise ParameterError(f"L names more than the {MAX_PERIODS} periods a sweep may name "
                                 "(MAX_PERIODS)", parameter="L")
    return [check_simulation_period(L) for L in dict.fromkeys(out)]


@dataclass(frozen=True)
class SweepGrid:
    """The grid of a sweep: every combination of its axes is one :class:`SimulationSpec`.

    Each axis is a list or tuple (not a string or a set: their order is the scheduling order)
    whose values are checked as the matching command-line option checks them (:data:`AXES`).

    Parameters
    ----------
    support, faces
        Tuples of supports (``sliding``, ``bonded``, ``free``, ``substrate``) and faces (``one``,
        ``both``; a film has ``one`` only).
    substrate_modulus, substrate_depth
        With ``support`` ``substrate``: the modulus ratios ``R`` and depths ``D`` of the films'
        substrates (each a layer on a rigid base, as the FE meshes it).
    L
        Periods, ``0.5 <= L <= 16``, at most :data:`MAX_PERIODS`, in the order their tasks
        should be scheduled (earlier first).
    resolution
        ``'quick'`` (coarse meshes) and/or ``'full'``.
    l_r
        Surface bending regularisation lengths (``0 <= l_r <= 0.005``).
    """

    support: tuple = ("sliding",)
    faces: tuple = ("one",)
    L: tuple = (2.0,)
    resolution: tuple = ("full",)
    l_r: tuple = (0.0,)
    substrate_modulus: tuple = ()
    substrate_depth: tuple = ()

    def __post_init__(self):
        for name, (check, empty_ok) in AXES.items():
            values = check_sequence(getattr(self, name), name, check, empty_ok=empty_ok,
                                    what=f"{name} values")
            object.__setattr__(self, name, values)
        if len(self.L) > MAX_PERIODS:
            raise ParameterError(f"L names {len(self.L)} periods, more than the {MAX_PERIODS} a "
                                 "sweep may name (MAX_PERIODS)", parameter="L")
        film = "substrate" in self.support
        for name in ("substrate_modulus", "substrate_depth"):
            values = getattr(self, name)
            if film and not values:
                raise ParameterError(f"support substrate needs {name} (the FE meshes a substrate "
                                     "layer of depth D on a rigid base)", parameter=name)
            if values and not film:
                raise ParameterError(f"{name} needs support substrate", parameter=name)

    def specs(self) -> list[SimulationSpec]:
        """The tasks, period-major (all supports at the first period first), duplicates dropped.
        Invalid combinations (``faces='both'`` on a supported slab) raise ``ParameterError``,
        and so does a grid of more than :data:`MAX_TASKS` tasks (counted before expansion)."""
        films = len(self.substrate_modulus) * len(self.substrate_depth) if "substrate" in self.support else 0
        n = (len(self.L) * len(self.faces) * len(self.resolution) * len(self.l_r)
             * (len(self.support) - ("substrate" in self.support) + films))
        if n > MAX_TASKS:
            raise ParameterError(f"the sweep grid names {n} tasks, more than the {MAX_TASKS} a sweep "
                                 "may run (MAX_TASKS); split it or use coarser axes", parameter="L")
        out = []
        for L, s, f, r, lr in itertools.product(self.L, self.support, self.faces, self.resolution, self.l_r):
            if s != "substrate":
                out.append(SimulationSpec(support=s, L=float(L), faces=f, quick=r == "quick", l_r=float(lr)))
                continue
            for R, D in itertools.product(self.substrate_modulus, self.substrate_depth):
                problem = Problem(Substrate(R, D), f)
                out.append(simulation_spec(problem, float(L), quick=r == "quick", l_r=float(lr)))
        return list(dict.fromkeys(out))


def load_grid_file(path) -> list[dict]:
    """The grids of a TOML sweep file, each a dict of :class:`SweepGrid` fields, in order.

    Either one grid at the top level (``support = ["sliding"]``, ``L = [0.5, "1:8:0.5"]``,
    ``resolution = ["full"]``, ``faces = ["one"]``, ``l_r = [0.0]``; a single value is a list of
    one) or several as ``[[grid]]`` tables, whose tasks are scheduled one grid after the other.
    Each field is checked as the matching command-line option (:data:`AXES`; a period is a
    number, a range the string ``"start:stop:step"``; a bool or the string ``"2"`` is not a
    number); an unknown field, a file that cannot be read or is not TOML raise
    :class:`ParameterError` (``parameter='spec'``) naming the file and the field."""
    p = check_path(path, "spec")
    name = f"sweep file {str(path)!r}"
    try:
        data = tomllib.loads(p.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ParameterError(f"{name} cannot be read ({why})", parameter="spec") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{name} is not valid TOML ({exc})", parameter="spec") from None
    tables = data.pop("grid", None)
    if tables is not None and not (isinstance(tables, list) and tables
                                   and all(isinstance(t, dict) for t in tables)):
        raise ParameterError(f"{name}: field 'grid' must be one or more [[grid]] tables",
                             parameter="spec")
    if data and tables:
        raise ParameterError(f"{name}: give the axes at the top level or in [[grid]] tables, "
                             "not both", parameter="spec")
    out = []
    for i, table in enumerate(tables or [data]):
        where = f"{name}, [[grid]] table {i + 1}" if tables else name
        unknown = sorted(set(table) - set(AXES))
        if unknown:
            raise ParameterError(f"{where}: unknown field {unknown[0]!r} (the fields are "
                                 f"{', '.join(AXES)})", parameter="spec")
        axes = {}
        for key, value in table.items():
            values = value if isinstance(value, list) else [value]
            try:
                axes[key] = _file_axis(key, values)
            except ParameterError as exc:
                raise ParameterError(f"{where}: field {key!r}: {exc}", parameter="spec") from None
        out.append(axes)
    return out


def _file_axis(key: str, values: list) -> tuple:
    """One field of a sweep file, checked as its option: ``L`` by :func:`parse_periods` (a
    string only as a range), the others by their :data:`AXES` checker."""
    if key != "L":
        check, empty_ok = AXES[key]
        return check_sequence(values, key, check, empty_ok=empty_ok, what=f"{key} values")
    for v in values:
        if isinstance(v, str) and ":" not in v:
            raise ParameterError(f"L = {v!r} is a string: give a number, or a range as "
                                 "'start:stop:step'", parameter="L")
    return tuple(parse_periods(values))

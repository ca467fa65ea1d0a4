"""The grid of a sweep: axes of slab simulations, from the command line or a TOML file.

Scaling: lengths by the reference slab thickness.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from inner.slab.simulation import SimulationSpec
from outer.errors import ParameterError
from outer.problem import FACES, SUPPORT_NAMES, Problem
from outer.substrate import Substrate
from outer.validate import check_modulus_ratio, check_simulation_period, check_substrate_depth

from ..fe.spec import simulation_spec

__all__ = ["SweepGrid", "parse_periods", "load_grid_file", "RESOLUTIONS"]

RESOLUTIONS = ("quick", "full")


def parse_periods(items) -> list[float]:
    """Periods from numbers and ``'start:stop:step'`` ranges (``stop`` included when it lies
    on the grid), in the order given, duplicates dropped. Each period must be finite and > 0."""
    out: list[float] = []
    for item in items:
        if isinstance(item, str) and ":" in item:
            try:
                start, stop, step = (float(x) for x in item.split(":"))
            except ValueError:
                raise ParameterError(f"L range {item!r} must read start:stop:step (three numbers)",
                                     parameter="L") from None
            if not (step > 0 and stop >= start and math.isfinite(stop)):
                raise ParameterError(f"L range {item!r} needs step > 0 and stop >= start", parameter="L")
            n = int(math.floor((stop - start) / step + 1e-9))
            out += [round(start + k * step, 10) for k in range(n + 1)]
        else:
            try:
                out.append(float(item))
            except ValueError:
                raise ParameterError(f"L = {item!r} must be a number or a start:stop:step range",
                                     parameter="L") from None
    return [check_simulation_period(L) for L in dict.fromkeys(out)]


@dataclass(frozen=True)
class SweepGrid:
    """The grid of a sweep: every combination of its axes is one :class:`SimulationSpec`.

    Parameters
    ----------
    support, faces
        Tuples of supports (``sliding``, ``bonded``, ``free``, ``substrate``) and faces (``one``,
        ``both``; a film has ``one`` only).
    substrate_modulus, substrate_depth
        With ``support`` ``substrate``: the modulus ratios ``R`` and depths ``D`` of the films'
        substrates (each a layer on a rigid base, as the FE meshes it).
    L
        Periods, in the order their tasks should be scheduled (earlier first).
    resolution
        ``'quick'`` (coarse meshes) and/or ``'full'``.
    l_r
        Surface bending regularisation lengths (``>= 0``).
    """

    support: tuple = ("sliding",)
    faces: tuple = ("one",)
    L: tuple = (2.0,)
    resolution: tuple = ("full",)
    l_r: tuple = (0.0,)
    substrate_modulus: tuple = ()
    substrate_depth: tuple = ()

    def __post_init__(self):
        for name, allowed in (("support", SUPPORT_NAMES), ("faces", FACES), ("resolution", RESOLUTIONS)):
            values = getattr(self, name)
            if not values or any(v not in allowed for v in values):
                raise ParameterError(f"{name} = {list(values)} must be a non-empty list of {', '.join(allowed)}")
        if not self.L:
            raise ParameterError("L must name at least one period")
        if not self.l_r or any(not (math.isfinite(x) and x >= 0) for x in self.l_r):
            raise ParameterError(f"l_r = {list(self.l_r)} must be lengths >= 0")
        film = "substrate" in self.support
        for name, check in (("substrate_modulus", check_modulus_ratio),
                            ("substrate_depth", check_substrate_depth)):
            values = getattr(self, name)
            if film and not values:
                raise ParameterError(f"support substrate needs {name} (the FE meshes a substrate "
                                     "layer of depth D on a rigid base)", parameter=name)
            if values and not film:
                raise ParameterError(f"{name} needs support substrate", parameter=name)
            object.__setattr__(self, name, tuple(check(v, name) for v in values))

    def specs(self) -> list[SimulationSpec]:
        """The tasks, period-major (all supports at the first period first), duplicates dropped.
        Invalid combinations (``faces='both'`` on a supported slab) raise ``ParameterError``."""
        out = []
        for L, s, f, r, lr in itertools.product(self.L, self.support, self.faces, self.resolution, self.l_r):
            if s != "substrate":
                out.append(SimulationSpec(support=s, L=float(L), faces=f, quick=r == "quick", l_r=float(lr)))
                continue
            for R, D in itertools.product(self.substrate_modulus, self.substrate_depth):
                problem = Problem(Substrate(R, D), f)
                out.append(simulation_spec(problem, float(L), quick=r == "quick", l_r=float(lr)))
        return list(dict.fromkeys(out))


_AXES = ("support", "faces", "L", "resolution", "l_r", "substrate_modulus", "substrate_depth")


def load_grid_file(path) -> list[dict]:
    """The grids of a TOML sweep file, each a dict of :class:`SweepGrid` fields, in order.

    Either one grid at the top level (``support = ["sliding"]``, ``L = [0.5, "1:8:0.5"]``,
    ``resolution = ["full"]``, ``faces = ["one"]``, ``l_r = [0.0]``; scalars are accepted for
    lists) or several as ``[[grid]]`` tables, whose tasks are scheduled one grid after the
    other. Unknown keys raise ``ParameterError``."""
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"sweep file {path}: {exc}") from None
    tables = data.pop("grid") if isinstance(data.get("grid"), list) else []
    if data and tables:
        raise ParameterError(f"sweep file {path}: give the axes at the top level or in [[grid]] tables, not both")
    out = []
    for table in tables or [data]:
        unknown = set(table) - set(_AXES)
        if unknown:
            raise ParameterError(f"sweep file {path}: unknown keys {sorted(unknown)} (use {', '.join(_AXES)})")
        axes = {k: tuple(v) if isinstance(v, list) else (v,) for k, v in table.items()}
        if "L" in axes:
            axes["L"] = tuple(parse_periods(axes["L"]))
        if "l_r" in axes:
            axes["l_r"] = tuple(float(x) for x in axes["l_r"])
        out.append(axes)
    return out

"""The problem a slab simulation runs, and the simulation of a problem.

Scaling: lengths by the reference thickness of the top layer (slab or film).

The nonlinear FE (:class:`inner.slab.simulation.SimulationSpec`) knows slabs on a support and,
for a film, a substrate layer of depth ``D`` on a rigid base (``support='bonded'``,
``substrate=(R, D)``); the theory and the command line know the problem
(:class:`outer.problem.Problem`). These two functions translate, so that the spec's fields
(and the content address of a sweep task, which hashes them) stay as they are.
"""

from __future__ import annotations

from outer.errors import ParameterError
from outer.problem import Problem
from outer.substrate import Substrate
from outer.validate import check_instance

__all__ = ["simulation_spec", "spec_problem"]


def simulation_spec(problem: Problem, L: float, **options):
    """The :class:`inner.slab.simulation.SimulationSpec` of ``problem`` at period ``L``
    (``options``: its mesh and run fields, each checked by the spec; the problem's own fields,
    ``support``, ``faces`` and ``substrate``, come from ``problem``). A film is simulated on a
    substrate layer of depth ``D`` on a rigid base (the FE meshes no half-space):
    ``support='bonded'`` with ``substrate=(R, D)``."""
    from dataclasses import fields

    from inner.slab.simulation import SimulationSpec

    check_instance(problem, "problem", Problem)
    allowed = {f.name for f in fields(SimulationSpec)} - {"support", "L", "faces", "substrate"}
    for name in options:
        if name not in allowed:
            why = ("is set by the problem" if name in {"support", "faces", "substrate"}
                   else "is not an option of the simulation")
            raise ParameterError(f"{name} {why} (options: {', '.join(sorted(allowed))})",
                                 parameter=name)
    s = problem.substrate
    if s is None:
        return SimulationSpec(support=problem.support, L=L, faces=problem.faces, **options)
    if s.depth is None:
        raise ParameterError("the FE of a film meshes a substrate layer on a rigid base, not a "
                             "half-space: give the substrate depth D", parameter="substrate_depth")
    return SimulationSpec(support="bonded", L=L, faces="one", substrate=(s.modulus, s.depth),
                          **options)


def spec_problem(spec) -> Problem:
    """The problem a :class:`inner.slab.simulation.SimulationSpec` simulates (the inverse of
    :func:`simulation_spec`)."""
    if spec.substrate is not None:
        return Problem(Substrate(*spec.substrate))
    return Problem(spec.support, spec.faces)

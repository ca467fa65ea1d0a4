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


_PROBLEM_FIELDS = {"support", "faces", "substrate", "loading"}
#: The deepest substrate layer the FE meshes (about 2e5 dofs at L = 2).
FE_DEPTH_MAX = 50.0


def simulation_spec(problem: Problem, L: float, constants=None, **options):
    """The :class:`inner.slab.simulation.SimulationSpec` of ``problem`` at period ``L``
    (``options``: its mesh and run fields, each checked by the spec; the problem's own fields,
    ``support``, ``faces``, ``substrate`` and ``loading``, come from ``problem``). A film is
    simulated on a substrate layer of depth ``D`` on a rigid base (the FE meshes no
    half-space): ``support='bonded'`` with ``substrate=(R, D)``. For a grown film the depth is
    ``D`` at the crease threshold: ``depth_strain`` is ``eps_c`` of ``constants`` (default: the
    package's cached inner constants) unless given."""
    from dataclasses import fields

    from inner.slab.simulation import SimulationSpec

    check_instance(problem, "problem", Problem)
    if constants is not None:
        from ..constants import InnerConstants

        check_instance(constants, "constants", InnerConstants, "an InnerConstants")
    allowed = {f.name for f in fields(SimulationSpec)} - {"L"} - _PROBLEM_FIELDS
    for name in options:
        if name not in allowed:
            why = "is set by the problem" if name in _PROBLEM_FIELDS else "is not an option of the simulation"
            raise ParameterError(f"{name} {why} (options: {', '.join(sorted(allowed))})",
                                 parameter=name)
    if problem.material != "neo-hookean":
        raise ParameterError("the nonlinear FE is for the neo-Hookean solid (--material neo-hookean)",
                             parameter="material")
    s = problem.substrate
    if s is None:
        return SimulationSpec(support=problem.support, L=L, faces=problem.faces, **options)
    if s.depth is None:
        raise ParameterError("the FE of a film meshes a substrate layer on a rigid base, not a "
                             "half-space: give the substrate depth D", parameter="substrate_depth")
    if s.depth > FE_DEPTH_MAX:
        raise ParameterError(f"substrate_depth = {s.depth:g}: the FE meshes the whole layer (about 1.2e5 dofs at "
                             f"D = 20, 3.3e5 at D = 100); a layer deeper than 10 is a half-space to 1e-10 for the "
                             f"theory, so the FE takes 0.001 <= D <= {FE_DEPTH_MAX:g}", parameter="substrate_depth")
    if problem.growth:
        if options.get("depth_strain") is None:
            if constants is None:
                from ..constants import load_cached_constants

                constants = load_cached_constants()
            options = {**options, "depth_strain": constants.eps_c}
        options = {**options, "loading": "growth"}
    return SimulationSpec(support="bonded", L=L, faces="one", substrate=(s.modulus, s.depth),
                          **options)


def spec_problem(spec) -> Problem:
    """The problem a :class:`inner.slab.simulation.SimulationSpec` simulates (the inverse of
    :func:`simulation_spec`)."""
    if spec.substrate is not None:
        return Problem(Substrate(*spec.substrate), loading=spec.loading)
    return Problem(spec.support, spec.faces)

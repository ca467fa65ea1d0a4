"""One pattern object: the support, faces and period rules are checked once, in
:class:`outer.pattern.Pattern`, and every entry point reports a broken rule in the same words."""

import pytest

from inner.slab import SimulationSpec, SlabCell, SlabMeshSpec
from outer.errors import ParameterError
from outer.pattern import Pattern

MESH = SlabMeshSpec(L=2.0, r_min=1e-2, n_seg=4)


def _message(build):
    with pytest.raises(ParameterError) as info:
        build()
    return str(info.value)


@pytest.mark.parametrize("support, faces", [("glued", "one"), ("sliding", "two"), ("sliding", "both")])
def test_theory_and_slab_fe_give_one_message_per_rule(support, faces):
    # reason: the theory (Pattern), the slab FE (SlabCell) and a run's spec (SimulationSpec)
    # must refuse a bad pattern with the identical sentence, naming the parameter
    expected = _message(lambda: Pattern(support, 2.0, faces))
    assert "support" in expected or "faces" in expected
    assert _message(lambda: SlabCell(support, MESH, faces)) == expected
    assert _message(lambda: SimulationSpec(support=support, L=2.0, faces=faces)) == expected


@pytest.mark.parametrize("L", [0.0, -1.0, float("nan"), float("inf")])
def test_period_rule_is_the_patterns(L):
    # reason: the period of a run is validated by the pattern's rule (same message)
    assert _message(lambda: SimulationSpec(L=L)) == _message(lambda: Pattern("sliding", L))

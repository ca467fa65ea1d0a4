"""A strain-stiffening (Gent) layer through the problem description, thresholds and the CLI:
Biot's strain of its half-space, its restabilisation and lock-up (outer: test_material.py)."""

import json
import math

import pytest

from outer.errors import ParameterError
from outer.material import Gent, NeoHookean
from outer.material_biot import surface_instability
from outer.material_layer import layer_buckling_strain
from outer.problem import Problem
from outer.substrate import Substrate
from sulcasym.cli import main
from sulcasym.theory import linear_thresholds


def test_a_gent_slab_reports_its_half_space_thresholds():
    # reason: the half-space thresholds of a Gent slab are those of outer.material_biot (the same
    # numbers, to the last bit); the sliding slab of period 2 has none of its own below eps_B,
    # said in a note, and its lowest over all periods is Biot's
    t = linear_thresholds(2.0, "sliding", material=Gent(10.0))
    s = surface_instability(Gent(10.0))
    assert (t.eps_biot, t.eps_restable, t.eps_lockup) == (s.eps_B, s.eps_R, s.eps_lock)
    d = t.to_json()
    assert d["material"] == "gent" and d["jm"] == 10.0 and d["buckling_strain"] is None
    assert "below eps_B" in d["notes"]["buckling_strain"]
    assert d["lowest_over_periods"]["eps"] == s.eps_B and d["searched"]["eps_max"] == s.eps_B


def test_a_gent_free_slab_buckles_and_restabilises():
    # reason: the free slab's flexural mode of period 2 is outer.material_layer's (the same
    # function: bit-identical), below eps_B(10) = 0.519, and is stable again before lock-up
    # (a second root of the same family, 0.7046 < eps_lock = 0.7103)
    t = linear_thresholds(2.0, "free", material=Gent(10.0))
    ref = layer_buckling_strain(Gent(10.0), "free", 2.0)
    assert t.buckling == ref and ref.family == "flexural" and ref.eps < t.eps_biot
    assert ref.eps < t.buckling_restable < t.eps_lockup
    d = t.to_json()
    assert d["buckling_strain"] == ref.eps and d["buckling_restable"] == t.buckling_restable


def test_a_gent_supported_slab_without_surface_instability_reports_none():
    # reason: for Jm = 3 < Jm* = 8.17 the half-space stays stable up to lock-up and the bonded
    # slab of period 2 has no threshold below lock-up either: nulls with their reasons
    d = linear_thresholds(2.0, "bonded", material=Gent(3.0)).to_json()
    assert d["buckling_strain"] is None and "below lock-up" in d["notes"]["buckling_strain"]
    assert d["lowest_over_periods"]["eps"] is None and "lock-up" in d["lowest_over_periods"]["notes"]["eps"]
    assert d["searched"]["bound"] == "lock-up"


def test_the_neo_hookean_limit_is_the_neo_hookean_slab():
    # reason: Gent(inf) and NeoHookean() are the neo-Hookean solid: the slab's thresholds exactly
    ref = linear_thresholds(2.0, "free")
    for m in (Gent(math.inf), NeoHookean()):
        t = linear_thresholds(2.0, "free", material=m)
        assert (t.eps_biot, t.buckling) == (ref.eps_biot, ref.buckling)


def test_a_stiff_gent_surface_without_instability_says_why():
    # reason: for Jm = 3 (below Jm* = 8.17) the surface stays stable up to lock-up: eps_B null
    # with the reason, never a number
    d = linear_thresholds(2.0, "bonded", material=Gent(3.0)).to_json()
    assert d["eps_biot"] is None and "lock-up" in d["notes"]["eps_biot"]
    assert d["eps_lockup"] == pytest.approx(Gent(3.0).lockup_strain, rel=1e-15)


def test_a_gent_film_is_refused():
    with pytest.raises(ParameterError) as e:
        linear_thresholds(2.0, Substrate(2.0), material=Gent(10.0))
    assert e.value.parameter == "material"
    assert Problem("sliding", material=Gent(10.0)).to_json()["material"] == "gent"


@pytest.mark.parametrize("argv, option", [
    (["alpha", "--support", "sliding", "--L", "2", "--material", "gent", "--jm", "10"], "--material"),
    (["thresholds", "--support", "sliding", "--L", "2", "--jm", "10"], "--jm"),
    (["thresholds", "--support", "sliding", "--L", "2", "--material", "gent"], "--jm"),
    (["thresholds", "--support", "sliding", "--L", "2", "--material", "gent", "--jm", "-1"], "--jm"),
])
def test_cli_refusals_name_the_option(argv, option, capsys):
    # reason: the commands that do not take a Gent solid yet refuse it (never compute the
    # neo-Hookean answer instead); --jm belongs to --material gent
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and option in err[0]


def test_cli_thresholds_of_a_gent_slab(capsys):
    assert main(["thresholds", "--support", "sliding", "--L", "2", "--material", "gent", "--jm", "100",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["eps_biot"] == pytest.approx(surface_instability(Gent(100.0)).eps_B, rel=1e-15)


def test_cli_text_of_a_gent_free_slab(capsys):
    # reason: the text names the slab's buckling (the same number as the JSON, to 10 digits)
    assert main(["thresholds", "--support", "free", "--L", "2", "--material", "gent", "--jm", "10"]) == 0
    out = capsys.readouterr().out
    eps = layer_buckling_strain(Gent(10.0), "free", 2.0).eps
    assert f"flexural buckling at eps = {eps:.10f}" in out and "stable again" in out

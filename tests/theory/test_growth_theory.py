"""The grown film (loading='growth') through the theory's functions and commands: alpha, the
selected period, the phase diagram, the refusals (outer response: tests/outer/test_growth.py)."""

import json

import pytest

from outer.errors import ParameterError
from outer.growth_wrinkling import critical_modulus_ratio
from outer.substrate import Substrate
from sulcasym.cli import main
from sulcasym.constants import InnerConstants
from sulcasym.theory import alpha, alpha_curve, select_wavelength
from sulcasym.theory.phase_diagram import phase_diagram

C = InnerConstants(eps_c=0.3525, a=-1.06)


def test_a_stiff_substrate_layer_is_the_bonded_slab():
    # reason: R -> inf on a layer of depth D: the grown film is bonded to a rigid base, so its
    # alpha tends to the bonded slab's like 1/R (outer: the regular strain within ~1e-4 at
    # R = 1e4); the error must fall ~10x from R = 1e3 to 1e4
    ref = alpha(2.0, "bonded", constants=C).alpha
    e = [abs(alpha(2.0, Substrate(R, 3.0), constants=C, loading="growth").alpha / ref - 1)
         for R in (1e3, 1e4)]
    assert e[1] < 1e-3
    assert e[0] / e[1] == pytest.approx(10.0, rel=0.2)


def test_the_batched_curve_equals_alpha_and_differs_from_compression():
    # reason: alpha() and alpha_curve() go through the same grown-film response (to 1e-13);
    # growth is not compression: at R = 2 the unstressed substrate changes alpha by more than 1%
    s = Substrate(2.0)
    curve = alpha_curve([1.5, 2.0, 3.0], s, "one", C, "growth")
    for r, L in zip(curve, (1.5, 2.0, 3.0)):
        assert r.alpha == pytest.approx(alpha(L, s, constants=C, loading="growth").alpha, rel=1e-13)
    assert abs(curve[1].alpha / alpha(2.0, s, constants=C).alpha - 1) > 0.01


def test_the_selected_period_of_a_stiff_substrate_is_an_interior_minimum():
    # reason: R = 5 (creases first): L* minimises Delta E~, larger by more than round-off 1%
    # to either side, and the creases are supercritical
    s = Substrate(5.0)
    w = select_wavelength(s, constants=C, loading="growth")
    assert w.nature == "supercritical" and 1.0 < w.L < 4.0
    for f in (0.99, 1.01):
        assert alpha(w.L * f, s, constants=C, loading="growth").reduced_energy > w.reduced_energy + 1e-9


def test_a_period_wrinkled_at_eps_c_is_refused_naming_the_windows():
    # reason: R = 0.5 wrinkles before eps_c at long periods; alpha there is refused with the
    # stable windows, not computed about a flat state that no longer exists
    with pytest.raises(ParameterError, match="valid: periods") as e:
        alpha(8.0, Substrate(0.5), constants=C, loading="growth")
    assert e.value.parameter == "L" and "grown film" in str(e.value)


def test_phase_diagram_in_growth_has_its_own_R_star():
    # reason: R* of the diagram is the grown film's (outer.growth_wrinkling) to its 1e-12
    # bracket, rows above it crease first, below it wrinkle first
    d = phase_diagram([0.5, 2.0], None, C, "growth")
    assert d.R_star == pytest.approx(critical_modulus_ratio(C.eps_c), rel=1e-10)
    assert [r.first_instability for r in d.rows] == ["wrinkle", "crease"]
    row = d.to_json()["rows"][1]
    assert row["growth_ratio"] == pytest.approx(1 / (1 - C.eps_c), rel=1e-12)


@pytest.mark.parametrize("argv, parameter", [
    (["alpha", "--support", "sliding", "--L", "2", "--loading", "growth"], "--loading"),
    (["simulate", "--support", "substrate", "--substrate-modulus", "2",
      "--L", "2", "--out", "{d}/s", "--loading", "growth", "--dry-run"], "--substrate-depth"),
])
def test_growth_refusals_name_the_option(argv, parameter, tmp_path, capsys):
    # reason: growth is a film on a substrate, and its FE a substrate layer on a rigid base (not
    # a half-space): each refusal is exit 2 and one line naming the option
    assert main([a.format(d=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and parameter in err[0]


def test_growth_json_gives_the_growth_ratio(capsys):
    # reason: output gives the film strain and the growth ratio g_c = 1 / (1 - eps_c)
    assert main(["wavelength", "--support", "substrate", "--substrate-modulus", "5", "--loading",
                 "growth", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["loading"] == "growth" and d["g_c"] == pytest.approx(1 / (1 - d["eps_c"]), rel=1e-14)


def test_no_selection_below_a_pole_names_the_pole():
    # reason: the grown film at R = 0.5 has a pole of alpha near L = 2.16 (alpha 23.7 at 2.1,
    # -20.0 at 2.2); a search ending at L = 2 below it falls toward the pole, and raising
    # --L-max there meets the pole, so the refusal must name the pole (within the sampling,
    # 2 %), not advise a wider range
    from sulcasym.theory.wavelength import NoSelection, select_wavelength

    with pytest.raises(NoSelection) as info:
        select_wavelength(Substrate(0.5), L_range=(0.25, 2.0), loading="growth")
    msg = str(info.value)
    assert "pole of alpha near L = " in msg and "raise L_max" not in msg
    L_pole = float(msg.split("pole of alpha near L = ")[1].split()[0])
    assert abs(L_pole / 2.16 - 1) < 0.02

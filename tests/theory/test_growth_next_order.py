"""The next order of a film grown on an unstressed substrate (``next_order(..., loading='growth')``):
two routes to its outer fields, the rigid-substrate limit, its consistency with the grown film's
``alpha``, and its refusals (the fields: tests/outer/test_growth_fields.py)."""

import math

import numpy as np
import pytest

from outer import growth_modes
from outer.errors import ParameterError
from outer.growth_fields import GrownFilm
from outer.pattern import Pattern
from outer.problem import Problem
from outer.substrate import Substrate
from sulcasym.cli import main
from sulcasym.constants import InnerConstants, load_cached_constants
from sulcasym.theory import alpha
from sulcasym.theory.next_order import expand, next_order

C = InnerConstants(eps_c=0.35252458177541046, a=-1.06, b=-0.38)
#: Every coefficient NextOrderResult carries for the branch, the energy route and the energy.
NAMES = ("alpha", "kappa", "kappa_depth", "kappa_quadrupole", "kappa_energy_route",
         "reduced_energy_coefficient", "inverse_alpha_strain_derivative", "surface_shift",
         "quadrupole_strain", "far_surface_shift_coefficient", "degree3_amplitude")


@pytest.mark.parametrize("R, D, L", [(2.0, None, 2.0), (10.0, 3.0, 2.0), (2.0, 3.0, 1.0),
                                     (5.0, None, 4.0), (1.5, 0.5, 2.0)])
def test_impedance_route_matches_mode_matching(R, D, L):
    # reason: issue 27 item 1 for the next order: every coefficient from the closed-form
    # impedance (outer.growth) and from outer.stack with the substrate's stretch -> 1
    # (outer.growth_modes), through the same expand(); requirement 1e-7 relative (measured:
    # kappa <= 6.7e-13, A' <= 3.6e-12, the quadrupole terms <= 4.9e-10 (Mq is small at L = 1),
    # S_3 <= 2.4e-9 (u1111 weights the high modes most))
    pattern = Pattern(Substrate(R, D), L, loading="growth")
    sources = pattern.sources()
    a = expand(pattern, GrownFilm(pattern.support), sources, None, C)
    b = expand(pattern, GrownFilm(pattern.support, compliance=growth_modes.compliance), sources, None, C)
    for name in NAMES:
        x, y = getattr(a, name), getattr(b, name)
        assert abs(x - y) <= 1e-7 * abs(y), name


@pytest.mark.parametrize("D", [None, 0.5, 3.0])
@pytest.mark.parametrize("L", [1.0, 2.0, 4.0])
def test_rigid_substrate_gives_the_bonded_slabs_next_order(L, D):
    # reason: R -> inf: the grown film bonded to a rigid base is the bonded slab, with
    # corrections O(1/R) (1e-4 of kappa at R = 1e4); the extrapolation in 1/R from R = 5e3,
    # 1e4 reaches the bonded slab's next_order to 1e-6 (measured: kappa <= 1.3e-8, every
    # coefficient <= 4.7e-8, the largest for A', a difference quotient)
    bonded = next_order(L, "bonded", constants=C)
    stiff = next_order(L, Substrate(1e4, D), constants=C, loading="growth")
    softer = next_order(L, Substrate(5e3, D), constants=C, loading="growth")
    for name in NAMES:
        x, y, z = getattr(stiff, name), getattr(softer, name), getattr(bonded, name)
        assert abs(x - z) < 1e-3 * max(1.0, abs(z)), name
        assert abs(2 * x - y - z) < 1e-6 * max(1.0, abs(z)), name


@pytest.mark.parametrize("R, D", [(2.0, None), (10.0, 3.0)])
def test_alpha_and_its_strain_derivative_are_the_grown_films(R, D):
    # reason: the next order's alpha is alpha(..., loading='growth') (the same dipole sum by
    # another function, 1e-12), and A' the centred difference of that alpha's 1/alpha = a M
    # in the film's strain (outer.growth's regular strain at eps_c +- 2.5e-3, the substrate
    # unstressed at each: the same quotient, 1e-9)
    s = Substrate(R, D)
    n = next_order(2.0, s, constants=C, loading="growth")
    assert n.alpha == pytest.approx(alpha(2.0, s, constants=C, loading="growth").alpha, rel=1e-12)
    p, d = Problem(s, loading="growth"), 2.5e-3
    inv = [C.a * p.regular_surface_strains(C.eps_c + e, [2.0])[0] for e in (-d, d)]
    assert n.inverse_alpha_strain_derivative == pytest.approx((inv[1] - inv[0]) / (2 * d), rel=1e-9)
    # the structure of NextOrderResult: kappa = 2 a R / alpha + (5/2) b Mq (exact)
    assert n.kappa == n.kappa_depth + n.kappa_quadrupole
    assert n.kappa_depth == pytest.approx(2 * C.a * n.surface_shift / n.alpha, rel=1e-15)
    assert n.kappa_quadrupole == pytest.approx(2.5 * C.b * n.quadrupole_strain, rel=1e-15)


def test_growth_differs_from_compression_and_reaches_the_pattern_result():
    # reason: the unstressed substrate changes the outer fields, so kappa differs from the
    # bilayer compressed together (by more than 5% at R = 2, L = 2: measured 23%); the
    # PatternResult of a grown film gives the same next order (no refusal)
    s = Substrate(2.0)
    grown = next_order(2.0, s, constants=C, loading="growth")
    together = next_order(2.0, s, constants=C)
    assert abs(grown.kappa / together.kappa - 1) > 0.05
    r = alpha(2.0, s, constants=C, loading="growth")
    assert r.kappa == grown.kappa and r.next_order.pattern.loading == "growth"
    assert math.isfinite(r.next_order.kappa_energy_route)


@pytest.mark.parametrize("record, R, compression_apart", [("R2_L2", 2.0, True), ("R10_L2", 10.0, False)])
def test_far_surface_shift_is_the_finite_elements(record, R, compression_apart):
    # reason: an independent check of the grown film's u2 field (the depth term's field) against
    # the nonlinear FE (docs/data/growth_fe, D = 3, L = 2): the FE's far_shift / h**2 (u2 - u_r2
    # at (L/2, 0)) extrapolated to h -> 0 (quadratic in h over h <= 0.03, 9 points) is the
    # theory's far_surface_shift_coefficient within 1% (measured -0.26% and -0.36%); at R = 2
    # the bilayer compressed together is 3.5% off (the package's constants, as the FE), so the check tells the two apart there
    import json
    from pathlib import Path

    d = json.loads((Path(__file__).parents[2] / "docs/data/growth_fe" / f"{record}.json").read_text())
    pts = [p for p in d["branch"] if p["far_shift"] is not None and p["h"] <= 0.03]
    h = np.array([p["h"] for p in pts])
    fe = np.polyfit(h, np.array([p["far_shift"] for p in pts]) / h**2, 2)[-1]
    s, c = Substrate(R, 3.0), load_cached_constants()  # the constants the FE records used
    grown = next_order(2.0, s, constants=c, loading="growth").far_surface_shift_coefficient
    assert len(pts) >= 8 and abs(fe / grown - 1) < 0.01
    if compression_apart:
        together = next_order(2.0, s, constants=c).far_surface_shift_coefficient
        assert abs(fe / together - 1) > 0.03


def test_alpha_next_order_json_for_a_grown_film(capsys):
    # reason: the command gives the grown film's next order (issue 27 item 3), the same numbers
    # as the function (to the JSON's round trip, 1e-15)
    import json

    assert main(["alpha", "--support", "substrate", "--substrate-modulus", "10", "--substrate-depth",
                 "3", "--L", "2", "--loading", "growth", "--json", "--next-order"]) == 0
    row = json.loads(capsys.readouterr().out)
    row = row["results"][0]
    n = next_order(2.0, Substrate(10.0, 3.0), loading="growth")
    assert row["kappa"] == pytest.approx(n.kappa, rel=1e-15)
    assert row["kappa_energy_route"] == pytest.approx(n.kappa_energy_route, rel=1e-15)


@pytest.mark.parametrize("call, parameter", [
    (lambda: next_order(2.0, "bonded", constants=C, loading="growth"), "loading"),
    (lambda: next_order(2.0, Substrate(2.0), constants=C, loading="growth", cubic=True), "cubic"),
    (lambda: next_order(10.0, Substrate(0.3), constants=C, loading="growth"), "L"),
])
def test_refusals_name_the_parameter(call, parameter):
    # reason: growth needs a substrate; the outer cubic energy is the layered slab's; a period
    # at which the grown film has wrinkled at eps_c has no crease expansion
    with pytest.raises(ParameterError) as e:
        call()
    assert e.value.parameter == parameter
    assert np.isfinite(C.eps_c)


def test_simulate_records_of_a_grown_film_carry_the_theorys_next_order():
    # reason: the FE comparison (sulcasym.fe.fits.simulation_keys) takes the grown film's next
    # order: kappa_theory is next_order(..., loading='growth')'s (exactly), no refusal note, and
    # on a synthetic energy-route branch built with that kappa_E the constrained alpha returns
    # the branch's alpha (2.5, to 1e-3: the strain-free fit of an exact two-term law)
    from inner.slab import SimulationSpec
    from sulcasym.fe.fits import simulation_keys

    c = load_cached_constants()
    spec = SimulationSpec(support="bonded", L=2.0, substrate=(2.0, 3.0), loading="growth",
                          depth_strain=c.eps_c)
    n = next_order(2.0, Substrate(2.0, 3.0), constants=c, loading="growth")
    h = np.geomspace(0.003, 0.19, 16)
    e0 = c.eps_c + h**2 / (2 * 2.5) + n.kappa_energy_route * h**3
    k = simulation_keys(spec, c, h, c.eps_c + h**2 / 2.5 + n.kappa * h**3, e0)
    assert k["finite_depth_note"] == "" and k["kappa_theory"] == n.kappa
    assert k["kappa_energy_route_theory"] == n.kappa_energy_route
    assert k["alpha_fe_constrained_energy"] == pytest.approx(2.5, rel=1e-3)

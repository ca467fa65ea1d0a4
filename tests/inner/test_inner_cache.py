"""The committed inner constants: provenance, plausibility, and a quick recomputation.

The literature values (eps_c ~ 0.354, Hong, Zhao & Suo 2009 / the paper's 35.3%; a = -1.17,
b = 1.21 from the paper) appear here only as test targets with stated tolerances.
"""

import json
import math

import pytest

from inner import cache
from outer.errors import ParameterError


@pytest.fixture(scope="module")
def data():
    return cache.load()


def test_cache_has_values_uncertainties_and_provenance(data):
    # reason: the CLI contract (`sulcasym inner --json`) and the theory read these keys
    for key in ("eps_c", "a", "b", "tip_pressure_log_coefficient"):
        assert math.isfinite(data[key]) and data["uncertainty"][key] > 0
    prov = data["provenance"]
    assert prov["mode"] == "full" and prov["seconds"] < 15 * 60
    assert {"numpy", "scipy", "scikit-fem"} <= set(prov["versions"])
    assert len(data["convergence"]) >= 2


def test_eps_c_two_ways_and_literature(data):
    # reason: branch fit and energy zero are independent estimates of the same eps_c; both
    # must agree within the combined uncertainty and within 0.002 of the literature 0.354
    u = data["uncertainty"]
    assert abs(data["eps_c"] - data["eps_c_energy"]) <= u["eps_c"] + u["eps_c_energy"]
    assert abs(data["eps_c"] - 0.354) < 0.002


def test_tip_pressure_coefficient_matches_the_local_solution(data):
    # reason: the folded tip is locally the angle-doubling map (inner.sulcus.tip_local), whose
    # equilibrium forces p = c ln r with c = -3/2 exactly (derived there with sympy); the FE
    # fit of the pressure over two decades must agree within twice its stated uncertainty
    from inner.sulcus.tip_local import tip_pressure_coefficient

    c_local = tip_pressure_coefficient()
    assert c_local == pytest.approx(-1.5, abs=1e-12)
    c_fe, u = data["tip_pressure_log_coefficient"], data["uncertainty"]["tip_pressure_log_coefficient"]
    assert abs(c_fe - c_local) < 2 * u, (c_fe, u)


def test_quick_recompute_agrees_with_cache(tmp_path, data):
    # reason: the coarse (quick) pipeline must reproduce the committed full-mesh values within
    # the sum of both stated uncertainties (it takes about a minute on 2 cores)
    q = cache.recompute(quick=True, path=tmp_path / "quick.json")
    assert q["provenance"]["seconds"] < 180
    for key in ("eps_c", "a", "b", "tip_pressure_log_coefficient", "kappa3", "lambda4"):
        tol = q["uncertainty"][key] + data["uncertainty"][key]
        assert abs(q[key] - data[key]) <= tol, (key, q[key], data[key], tol)


def test_dipole_from_energy_slope_matches_reciprocity(data):
    # reason: the energy slope d(dE)/d eps is the reciprocity flux through the outer (Dirichlet)
    # boundary, the annulus integral the same flux at |Y| = 12-48; path independence => equal
    # to within the observed annulus drift (~1%) for the largest domain (R/h = 200)
    from inner.sulcus.multipole import dipole_from_energy_slope

    row = data["convergence"][-1]
    i = min(range(len(row["branch"])), key=lambda j: row["branch"][j]["h"])
    a_k = dipole_from_energy_slope(row["energy_slope_over_h2"][i], row["branch"][i]["eps"])
    h = row["branch"][i]["h"]
    a_ann = [m["a"] for m in row["multipoles"] if m["h"] == h and m["annulus"][0] >= 8]
    assert all(abs(a_k - x) < 0.01 * abs(x) for x in a_ann), (a_k, a_ann)


@pytest.mark.parametrize("field,value", [("kappa3", 1e3), ("lambda4", "8.5"), ("kappa3", True)])
def test_cache_refuses_a_bad_higher_order_constant(tmp_path, data, field, value):
    # reason: kappa3 and lambda4 are schema fields like the others: out of range, a string or a
    # bool is refused, naming the file and the field
    bad = dict(data, **{field: value})
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(ParameterError, match=field):
        cache.load(path)

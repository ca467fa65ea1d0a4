"""The committed inner constants: provenance, plausibility, and a quick recomputation.

The literature values (eps_c ~ 0.354, Hong, Zhao & Suo 2009 / the paper's 35.3%; a = -1.17,
b = 1.21 from the paper) appear here only as test targets with stated tolerances.
"""

import math

import pytest

from inner import cache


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


def test_quick_recompute_agrees_with_cache(tmp_path, data):
    # reason: the coarse (quick) pipeline must reproduce the committed full-mesh values within
    # the sum of both stated uncertainties (it takes about a minute on 2 cores)
    q = cache.recompute(quick=True, path=tmp_path / "quick.json")
    assert q["provenance"]["seconds"] < 180
    for key in ("eps_c", "a", "b", "tip_pressure_log_coefficient"):
        tol = q["uncertainty"][key] + data["uncertainty"][key]
        assert abs(q[key] - data[key]) <= tol, (key, q[key], data[key], tol)

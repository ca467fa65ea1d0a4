"""``sulcasym depth`` and ``alpha --higher-order`` with the package cache (kappa3, lambda4 in it)."""

import json

import pytest

from sulcasym.cli import main
from sulcasym.constants import load_cached_constants


def _json(capsys, argv):
    status = main(argv + ["--json"])
    return status, json.loads(capsys.readouterr().out)


def test_depth_and_strain_are_inverse(capsys):
    # reason: --h gives the strain at a depth, --eps the depth at that strain: the pair must
    # return the depth to the bisection's accuracy (1e-9 relative), with an error estimate
    s, a = _json(capsys, ["depth", "--support", "sliding", "--L", "2", "--h", "0.03"])
    assert s == 0 and a["eps_error"] > 0 and a["h_max"] == pytest.approx(0.05, rel=1e-12)
    s, b = _json(capsys, ["depth", "--support", "sliding", "--L", "2", "--eps", repr(a["eps"])])
    assert s == 0 and b["stable"] and b["h"] == pytest.approx(0.03, rel=1e-9) and b["h_error"] > 0


def test_beyond_the_range_is_refused_naming_it(capsys):
    # reason: the law is not extrapolated: exit 2, one line naming --eps and the range
    assert main(["depth", "--support", "sliding", "--L", "2", "--eps", "0.36"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--eps" in err[0] and "h <= 0.05" in err[0]


def test_subcritical_reports_fold_and_jump(capsys):
    # reason: a subcritical pattern's fold and jump come with whether they are in the range
    s, d = _json(capsys, ["depth", "--support", "free", "--L", "2.4", "--h", "0.02"])
    assert s == 0 and d["nature"] == "subcritical"
    assert d["fold"]["h"] < d["jump"]["h"] and d["fold"]["within_range"] is False


def test_higher_order_json_needs_no_constant_by_hand(capsys):
    # reason: alpha --json --higher-order must carry every constant of the law (kappa3, lambda4
    # from the cache, with their uncertainties) besides the per-period coefficients
    c = load_cached_constants()
    s, d = _json(capsys, ["alpha", "--support", "sliding", "--L", "2", "--higher-order"])
    assert s == 0 and d["kappa3"] == c.kappa3 and d["lambda4"] == c.lambda4
    assert d["uncertainty"]["kappa3"] > 0 and d["uncertainty"]["lambda4"] > 0
    row = d["results"][0]
    for key in ("alpha", "b", "surface_shift", "quadrupole_strain", "degree3_amplitude", "cubic_energy_coefficient",
                "degree4_amplitude", "h_max"):
        assert isinstance(row[key], float), key

"""CLI ``--support substrate``: JSON equal to the library's numbers, refusals with exit 2.

Scaling: film thickness 1, film modulus 1. The inner-constant cache is replaced by a temporary
file with test constants (plumbing tests, not the inner FE).
"""

import json

import pytest

from outer.substrate import Substrate, wrinkling_strain
from sulcasym.cli import main
from sulcasym.constants import InnerConstants
from sulcasym.theory import alpha, select_wavelength

C = InnerConstants(eps_c=0.3525, a=-1.06)


@pytest.fixture
def cache(cache_file):
    return cache_file(C)


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_thresholds_substrate_reports_the_wrinkling_strain_of_the_period(capsys):
    # buckling_strain is the wrinkling strain at L over the 8 harmonics the command searches
    d = _json(capsys, ["thresholds", "--support", "substrate", "--substrate-modulus", "0.5",
                       "--L", "10", "--json"])
    assert d["buckling_strain"] == wrinkling_strain(Substrate(0.5), 10.0, n_max=8)
    assert d["lowest_over_periods"]["eps"] <= d["buckling_strain"]  # the minimum over all L


def test_alpha_and_wavelength_substrate_equal_the_library(cache, capsys):
    # same computation through the CLI: exact equality of the JSON floats
    s = Substrate(5.0, 3.0)
    d = _json(capsys, ["alpha", "--support", "substrate", "--substrate-modulus", "5",
                       "--substrate-depth", "3", "--L", "2", "--json"])
    r = alpha(2.0, s, "one", C)
    assert d["results"][0]["alpha"] == r.alpha
    assert d["results"][0]["reduced_energy"] == r.reduced_energy
    w = _json(capsys, ["wavelength", "--support", "substrate", "--substrate-modulus", "5",
                       "--substrate-depth", "3", "--json"])
    assert w["L"] == select_wavelength(s, "one", C).L


@pytest.mark.parametrize("argv, words", [
    (["alpha", "--support", "substrate", "--L", "2"], "needs --substrate-modulus"),
    (["alpha", "--support", "sliding", "--substrate-modulus", "2", "--L", "2"],
     "needs --support substrate"),
    (["alpha", "--support", "substrate", "--substrate-modulus", "0.3", "--L", "6"],
     "wrinkles at eps"),
    (["wavelength", "--support", "substrate", "--substrate-modulus", "0.5"],
     "alpha changes sign"),
    (["alpha", "--support", "substrate", "--substrate-modulus", "2", "--faces", "both",
      "--L", "2"], "top face only"),
    (["simulate", "--support", "substrate", "--substrate-modulus", "2", "--L", "2",
      "--quick", "--out", "unused"], "give the substrate depth"),
    (["simulate", "--support", "substrate", "--substrate-modulus", "0.3", "--substrate-depth",
      "3", "--L", "6", "--quick", "--out", "unused"], "wrinkles at eps"),
])
def test_substrate_refusals_exit_2_with_a_sentence(cache, capsys, argv, words):
    # the library's ParameterError becomes one line on stderr and exit status 2
    assert main(argv) == 2
    assert words in capsys.readouterr().err


@pytest.mark.parametrize("flag, value, name", [
    ("--substrate-modulus", "-1", "--substrate-modulus"),
    ("--substrate-modulus", "nan", "--substrate-modulus"),
    ("--substrate-modulus", "1e-9", "1e-06 <= R <= 10000"),
    ("--substrate-depth", "0", "--substrate-depth"),
    ("--substrate-depth", "1e-9", "0.001 <= D <= 1000"),
])
def test_invalid_substrate_parameters_exit_2_naming_them(cache, capsys, flag, value, name):
    argv = ["alpha", "--support", "substrate", "--substrate-modulus", "2", "--L", "2"]
    assert main(argv + [flag, value]) == 2  # exit status 2, no SystemExit and no traceback
    assert name in capsys.readouterr().err


@pytest.mark.parametrize("loading", ["compression", "growth"])
def test_simulate_refuses_a_substrate_deeper_than_the_fe_meshes(capsys, tmp_path, loading):
    # reason: the FE meshes the whole layer (dofs grow linearly with D: 3.3e5 at D = 100) while
    # a layer deeper than 10 is a half-space to 1e-10, so D > 50 is refused before any work,
    # in one line naming --substrate-depth; D = 50 is still planned
    argv = ["simulate", "--support", "substrate", "--substrate-modulus", "2", "--loading", loading,
            "--L", "2", "--out", str(tmp_path / "o"), "--dry-run", "--substrate-depth"]
    assert main(argv + ["500"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--substrate-depth" in err[0] and "50" in err[0]
    assert main(argv + ["50"]) == 0

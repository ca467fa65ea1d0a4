"""Phase diagram of a film on a substrate (:mod:`sulcasym.theory.phase_diagram`) and its CLI.

Scaling: film thickness 1, film modulus 1. The CLI reads a temporary inner-constant cache with
test constants, so these tests check the plumbing and the consistency of the rows with the
library functions, not the inner FE.
"""

import json

import pytest

from outer.substrate import Substrate, critical_wrinkling
from sulcasym.cli import main
from sulcasym.constants import InnerConstants
from sulcasym.theory.phase_diagram import phase_row
from sulcasym.theory import select_wavelength
from sulcasym.theory.film import alpha_poles

C = InnerConstants(eps_c=0.3525, a=-1.06)
ROW_KEYS = {"R", "first_instability", "strain", "alpha", "L_star", "nature"}


@pytest.fixture
def cache(cache_file):
    return cache_file(C)


def test_stiff_substrate_row_creases_first_at_the_selected_period():
    # R = 5: no wrinkling below Biot's strain, so creases come first at eps_c; the row's
    # period and alpha are those of select_wavelength (same computation, exact equality)
    r = phase_row(5.0, None, C)
    sel = select_wavelength(Substrate(5.0), "one", C)
    assert r.first_instability == "crease" and r.strain == C.eps_c
    assert r.L_star == sel.L and r.alpha == sel.alpha and r.nature == "supercritical"
    assert r.L_wrinkle is None  # the first linear instability is Biot's, at zero wavelength


def test_soft_substrate_row_wrinkles_first_and_reports_the_alpha_pole():
    # R = 0.3 < R*: the bilayer wrinkles at its minimal wrinkling strain (below eps_c); the
    # creases of the stable window have a pole of alpha, reported as L* with no alpha
    r = phase_row(0.3, 3.0, C)
    w = critical_wrinkling(Substrate(0.3, 3.0))
    assert r.first_instability == "wrinkle" and r.strain == w.eps < C.eps_c
    assert r.nature == "indeterminate" and r.alpha is None
    assert r.L_star == alpha_poles(Substrate(0.3, 3.0), C)[0]
    assert r.window[0] <= r.L_star <= r.window[1]


def test_cli_phase_diagram_json_and_figure(cache, capsys, tmp_path):
    # JSON contract: R_star and rows with the keys; R* separates the wrinkle rows
    # from the crease rows; --out writes a PNG
    out = tmp_path / "pd.png"
    assert main(["phase-diagram", "--ratios", "2", "0.3", "--substrate-depth", "3",
                 "--out", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert ROW_KEYS <= set(d["rows"][0]) and "R_star" in d
    assert [r["R"] for r in d["rows"]] == [0.3, 2.0]
    assert [r["first_instability"] for r in d["rows"]] == ["wrinkle", "crease"]
    assert 0.3 < d["R_star"] < 2.0
    assert out.stat().st_size > 10_000 and out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("flag, value, name", [
    ("--substrate-depth", "0", "0.001 <= D <= 1000"),
    ("--substrate-depth", "1e-9", "0.001 <= D <= 1000"),
    ("--substrate-depth", "nan", "D = nan"),
    ("--substrate-depth", "-2", "--substrate-depth"),
    ("--ratios", "0", "1e-06 <= R <= 10000"),
    ("--ratios", "1e-9", "1e-06 <= R <= 10000"),
    ("--ratios", "nan", "R = nan"),
])
def test_cli_phase_diagram_rejects_invalid_parameters(cache, capsys, flag, value, name):
    # exit status 2 and one sentence naming the parameter (argparse usage error)
    assert main(["phase-diagram", flag, value]) == 2  # exit status 2, no SystemExit and no traceback
    assert name in capsys.readouterr().err

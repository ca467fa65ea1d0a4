"""CLI: JSON contracts, exit codes, and that the CLI reports what the library computes.

The theory commands read the inner-constant cache; here it is replaced by a temporary file
with test constants (``EPS_TEST`` is the literature eps_c used only as a test input), so these
tests check the CLI plumbing, not the inner FE.
"""

import json
import math
import subprocess
import sys

import pytest

from outer.biot import eps_biot
from inner import cache as cache_module
from sulcasym.cli import main
from sulcasym.constants import InnerConstants
from sulcasym.theory import alpha, select_wavelength

EPS_TEST, A_TEST = 0.354, -1.0


@pytest.fixture
def cache(tmp_path, monkeypatch):
    path = tmp_path / "inner_constants.json"
    path.write_text(json.dumps({"eps_c": EPS_TEST, "a": A_TEST, "b": 1.0,
                                "uncertainty": {}, "provenance": {"test": True}}))
    monkeypatch.setattr(cache_module, "default_path", lambda: path)
    return InnerConstants(EPS_TEST, A_TEST)


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_thresholds_json(capsys):
    d = _json(capsys, ["thresholds", "--support", "free", "--L", "2.4", "--json"])
    # eps_biot is the root of Biot's cubic (tested to 1e-12 elsewhere); same float here
    assert d["eps_biot"] == pytest.approx(eps_biot(), abs=1e-15)
    # free slab, L = 2.4: flexural buckling that the paper rounds to 38.7%
    assert d["buckling_strain"] == pytest.approx(0.387, abs=1e-3)
    assert d["buckling_mode"]["family"] == "flexural"
    d = _json(capsys, ["thresholds", "--support", "sliding", "--L", "2.4", "--json"])
    assert d["buckling_strain"] is None  # supported slabs: nothing below Biot


@pytest.mark.parametrize("argv", [
    ["thresholds", "--support", "free", "--L", "0"],
    ["thresholds", "--support", "free", "--L", "nan"],
    ["thresholds", "--support", "glued", "--L", "1"],
    ["alpha", "--support", "sliding", "--L", "-2"],
])
def test_bad_input_exits_nonzero_naming_parameter(argv, capsys):
    # reason: a usage error is returned as status 2 with one line on stderr (no usage dump)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "--L" in err or "--support" in err


def test_alpha_json_matches_library(cache, capsys):
    d = _json(capsys, ["alpha", "--support", "sliding", "--L", "1.5", "2.5", "--json"])
    assert d["eps_c"] == EPS_TEST and d["a"] == A_TEST
    assert d["support"] == "sliding" and d["faces"] == "one"
    assert [r["L"] for r in d["results"]] == [1.5, 2.5]
    for r in d["results"]:
        lib = alpha(r["L"], "sliding", "one", cache)
        assert r["alpha"] == pytest.approx(lib.alpha, rel=1e-14)
        assert r["reduced_energy"] == pytest.approx(lib.reduced_energy, rel=1e-14)


def test_alpha_csv(cache, capsys):
    assert main(["alpha", "--support", "bonded", "--L", "2", "--csv"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "L,alpha,reduced_energy,nature"
    *values, nature = lines[1].split(",")
    L, a, e = map(float, values)
    assert nature == ("supercritical" if a > 0 else "subcritical")
    assert a == pytest.approx(alpha(2.0, "bonded", "one", cache).alpha, rel=1e-14)


def test_alpha_refuses_buckled_free_slab(cache, capsys):
    # flat free slab of period 3 is flexurally unstable at eps_c: refuse, exit 2
    assert main(["alpha", "--support", "free", "--L", "3"]) == 2
    assert "unstable" in capsys.readouterr().err


def test_wavelength_json_and_text(cache, capsys):
    d = _json(capsys, ["wavelength", "--support", "sliding", "--json"])
    lib = select_wavelength("sliding", "one", cache)
    assert d["L"] == pytest.approx(lib.L, rel=1e-12)
    assert d["L_eulerian"] == pytest.approx((1 - EPS_TEST) * lib.L, rel=1e-12)
    for key in ("alpha", "reduced_energy", "eps_c", "a"):
        assert math.isfinite(d[key])
    assert main(["wavelength", "--support", "sliding"]) == 0
    text = capsys.readouterr().out
    assert f"{lib.L:.4f}" in text and "supercritical" in text


def test_plot_writes_png(cache, tmp_path, capsys):
    out = tmp_path / "alpha.png"
    assert main(["plot", "alpha", "--support", "sliding", "--out", str(out),
                 "--points", "30"]) == 0
    # a PNG file starts with its 8-byte signature; a real figure is several kB
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_missing_cache_is_a_clear_error(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cache_module, "default_path", lambda: tmp_path / "none.json")
    assert main(["alpha", "--support", "sliding", "--L", "2"]) == 2
    assert "sulcasym inner --recompute" in capsys.readouterr().err


def test_python_m_entry_point():
    r = subprocess.run([sys.executable, "-m", "sulcasym", "thresholds", "--support", "bonded",
                        "--L", "1", "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["buckling_strain"] is None


def test_alpha_higher_order_keys_are_the_librarys(cache, capsys):
    # reason: --higher-order must report what next_order(..., cubic=True) computes (C_J, S_4,
    # to round-off) and the derived log coefficients; without --json, or for a film, it must be
    # refused with exit 2 and one sentence naming the option (never silently dropped)
    from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient
    from sulcasym.theory.next_order import next_order

    d = _json(capsys, ["alpha", "--support", "free", "--faces", "both", "--L", "1", "--json", "--higher-order"])
    n = next_order(1.0, "free", "both", cache, cubic=True)
    r = d["results"][0]
    assert r["cubic_energy_coefficient"] == pytest.approx(n.cubic_energy_coefficient, rel=1e-12)
    assert r["degree4_amplitude"] == pytest.approx(n.degree4_amplitude, rel=1e-12)
    assert d["degree3_log_slope"] == pytest.approx(degree3_log_slope(cache.a, cache.eps_c), rel=1e-12)
    assert d["degree4_log_coefficient"] == pytest.approx(degree4_log_coefficient(1.0, cache.eps_c), rel=1e-12)
    for argv in (["alpha", "--support", "free", "--L", "1", "--higher-order"],
                 ["alpha", "--support", "substrate", "--substrate-modulus", "0.5", "--L", "2", "--json",
                  "--higher-order"]):
        assert main(argv) == 2
        assert "--higher-order" in capsys.readouterr().err


def test_the_parser_and_alpha_leave_the_heavy_libraries_unloaded():
    # reason: `sulcasym --help` and `alpha` are formula evaluations; sympy (0.35 s of import),
    # scipy.sparse and scikit-fem (0.4 s) belong to the derivations and the FE only
    # (benchmarks/theory_speed.py times the commands)
    import subprocess
    import sys

    heavy = ("sympy", "scipy.sparse", "skfem")
    code = ("import sys, contextlib, io\n"
            "from sulcasym.cli import build_parser, main\n"
            "build_parser().format_help()\n"
            f"print(sorted(m for m in {heavy!r} if m in sys.modules))\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    main(['alpha', '--support', 'sliding', '--L', '2', '--json'])\n"
            f"print(sorted(m for m in {heavy!r} if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == ["[]", "[]"], out.stdout

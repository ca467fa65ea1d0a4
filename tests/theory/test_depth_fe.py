"""The depth law against the converged finite-element branches of docs/data: every point with
h <= 0.05 of every support and face case within the law's own error estimate (plus the FE's
own, measured)."""

import json
from pathlib import Path

import numpy as np
import pytest

from sulcasym.constants import load_cached_constants
from sulcasym.theory import alpha
from sulcasym.theory.depth import record_check

DATA = Path(__file__).resolve().parents[2] / "docs" / "data"
MESHES = DATA / "slab_L2_meshes"
RECORDS = {  # every support and face case: sliding, bonded, free one face, free both faces
    "sliding L=2": MESHES / "n8" / "slab_sliding_one_L2_lr0.json",
    "bonded L=2": DATA / "depth_fe" / "bonded_L2_one.json",
    "free L=2.4, one face": DATA / "depth_fe" / "free_L2.4_one.json",
    "free L=2.4, both faces": DATA / "depth_fe" / "free_L2.4_both.json",
}


def _load(path):
    return json.loads(Path(path).read_text())


def _check(path, constants):
    rec = _load(path)
    return record_check(rec, alpha(rec["L"], rec["support"], rec["faces"], constants).crease_law)


@pytest.fixture(scope="module")
def constants():
    return load_cached_constants()


def fe_mesh_error() -> float:
    """The FE's own relative error of the leading term: the spread of the energy route's alpha
    over the four meshes of the sliding slab at L = 2 (docs/data/slab_L2_meshes), over the
    theory's alpha."""
    recs = [_load(p) for p in sorted(MESHES.glob("*/slab_sliding_one_L2_lr0.json"))]
    a = np.array([r["alpha_fe_energy"] for r in recs])
    return float(np.ptp(a) / recs[0]["alpha_theory"])


@pytest.mark.parametrize("case", sorted(RECORDS))
def test_energy_route_within_the_error_estimate(constants, case):
    # reason: the law's error estimate (the last term kept, the largest left out, the constants'
    # spread) must hold every FE point with h <= 0.05; the FE's own error is added, the spread of
    # its alpha over four meshes (1.8% of the leading term h^2/(2 alpha): the default mesh's
    # alpha is 1.3-1.9% high, docs/next_order.md). The FE offset is its tip mesh's threshold
    # (inner/data/slab_tip_thresholds.json) or, for a tip mesh of its own, one fitted constant.
    chk = _check(RECORDS[case], constants)
    assert chk.h.size >= 8 and chk.h.max() > 0.04  # the branch covers the range
    fe = fe_mesh_error() * chk.unit / 2
    ratio = np.abs(chk.residual) / (chk.error + fe)
    assert np.all(ratio <= 1.0), (case, np.round(chk.h, 4), np.round(ratio, 2))


def test_finest_mesh_within_the_law_alone(constants):
    # reason: on the finest tip mesh (n_seg = 12, alpha within 0.2% of the theory) the FE's own
    # error is below the law's, so the law's estimate alone must hold every point h <= 0.05
    chk = _check(MESHES / "n12" / "slab_sliding_one_L2_lr0.json", constants)
    assert chk.worst_ratio <= 1.0, (np.round(chk.h, 4), np.round(np.abs(chk.residual) / chk.error, 2))


@pytest.mark.parametrize("case", sorted(RECORDS))
def test_depth_error_in_depth_units(constants, case):
    # reason: the same check read as depth: h(eps_0) of the law against the FE's h, within the
    # estimate divided by d eps_0/dh (a first-order conversion, so 10% slack on the bound)
    chk = _check(RECORDS[case], constants)
    fe = fe_mesh_error() * chk.unit / 2 * chk.depth_error / chk.error  # / |d eps_0/dh|
    assert np.all(np.abs(chk.depth_residual) <= 1.1 * (chk.depth_error + fe)), case


NARROW = sorted((DATA / "narrow_cells").glob("sliding_L*.json"))


@pytest.mark.parametrize("path", NARROW, ids=lambda p: p.stem)
def test_narrow_cells_within_the_error_estimate(constants, path):
    # reason: in narrow sliding cells (L = 0.5 .. 1) the range is h <= min(0.05, L/18); there every
    # FE point must lie within the law's estimate plus the FE's own error (as for the wide cells
    # above); the branch must reach the range's end
    chk = _check(path, constants)
    assert chk.h.size >= 8 and chk.h.max() > 0.8 * min(0.05, _load(path)["L"] / 18)
    fe = fe_mesh_error() * chk.unit / 2
    assert np.all(np.abs(chk.residual) <= chk.error + fe), (path.stem, np.round(np.abs(chk.residual) / (chk.error + fe), 2))


def test_narrow_cell_residual_is_a_function_of_h_over_L(constants):
    # reason: a sliding cell with L <= 1 is a row of creases on a half-space (its bottom e^-6 ..
    # e^-12 away), so the residual in units of h^2/|alpha| depends on h/L alone: at h/L = 0.05
    # and 0.08 the four cells agree to 0.01 (measured spread 0.001-0.004; the FE's own error is
    # 0.009 in this unit), while at one depth, h = 0.04, they differ by over 2.5x (0.019 at L = 1,
    # 0.083 at L = 0.5). The offset is fitted to the law over the range (record_check).
    at = {}
    for path in NARROW:
        rec = _load(path)
        law = alpha(rec["L"], "sliding", "one", constants).crease_law
        offset = record_check(rec, law).offset
        h, e = _branch(rec)
        assert h.max() / rec["L"] > 0.08  # the branch covers the points compared
        res = (e - offset - law.energy_zero_strain(h)) / (h**2 / abs(law.alpha))
        at[rec["L"]] = [float(np.interp(v, h / rec["L"], res)) for v in (0.05, 0.08)] + [float(np.interp(0.04, h, res))]
    v = np.array(list(at.values()))
    assert np.ptp(v[:, 0]) < 0.01 and np.ptp(v[:, 1]) < 0.01, at
    assert at[0.5][2] > 2.5 * at[1.0][2], at


def _branch(rec):
    h = np.array([q.get("h", np.nan) for q in rec["branch"]], dtype=float)
    e = np.array([np.nan if q.get("eps_energy_zero") is None else q["eps_energy_zero"] for q in rec["branch"]], dtype=float)
    ok = np.isfinite(h) & np.isfinite(e)
    return h[ok], e[ok]


@pytest.mark.parametrize("name", ["R0.5_full", "R0.5_L2.2_full", "R5_full"])
def test_film_near_the_pole_within_the_law_with_every_term(constants, name):
    # reason: near the pole of alpha (R = 0.5: L/L_p = 0.84, 0.92) the h^4, h^5 terms are 6-15% and
    # 3-7% of h^2/|alpha| at h = 0.05 and simulate's fit (eps_c free, h to 0.1) is 13.6% / 24.5%
    # high; the law with every computed term (the film's cell's outer cubic energy) holds every FE
    # point h <= 0.05 to 2% of h^2/|alpha| (measured 0.6-1.3%, the FE's own error 0.9%), where the
    # leading order alone is off by 6-15% at R = 0.5 (offset: one constant fitted to the law)
    from inner.sulcus.far_field_response import degree3_log_slope, degree4_log_coefficient
    from outer.substrate import Substrate
    from sulcasym.theory.depth import CreaseLaw, energy_route_check
    from sulcasym.theory.next_order import next_order, with_cubic

    d = _load(DATA / "substrate_fe" / f"{name}.json")
    n = with_cubic(next_order(d["L"], Substrate(d["R"], d["D"]), "one", constants), constants)
    law = CreaseLaw(n, constants, degree3_log_slope(constants.a, constants.eps_c),
                    degree4_log_coefficient(constants.b, constants.eps_c))
    h, e = _branch(d)
    m = h <= 0.05
    chk = energy_route_check(law, h[m], e[m], offset=None)
    assert chk.h.size >= 8
    assert np.max(np.abs(chk.residual) / chk.unit) < 0.02, np.round(chk.residual / chk.unit, 3)
    lead = e[m] - chk.offset - constants.eps_c - law._terms(h[m])["leading"]
    if d["R"] < 1:
        assert np.max(np.abs(lead) / chk.unit) > 0.05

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

"""The depth law (sulcasym.theory.depth): the branch from the energy route, the inversion, the
fold and jump of a subcritical pattern, the range and the refusals."""

import math
from dataclasses import replace

import numpy as np
import pytest

from outer.errors import ParameterError
from sulcasym.constants import load_cached_constants
from sulcasym.theory import alpha
from sulcasym.theory.depth import depth_limit

CASES = [("sliding", 2.0, "one"), ("bonded", 2.0, "one"), ("free", 1.0, "both"), ("free", 2.4, "one")]


@pytest.fixture(scope="module")
def constants():
    return load_cached_constants()


@pytest.mark.parametrize("support,L,faces", CASES)
def test_depth_inverts_strain(constants, support, L, faces):
    # reason: depth() bisects the branch 80 times from a 4000-point grid; strain(h) then depth
    # of that strain must return h to 1e-9 relative (the bisection's floor is far below)
    r = alpha(L, support, faces, constants)
    for h in (0.004, 0.02, 0.045):
        d = r.depth(r.strain(h).eps)
        cands = [d.h] + ([d.barrier_h] if math.isfinite(d.barrier_h) else [])
        assert min(abs(x - h) for x in cands) <= 1e-9 * h, (support, L, faces, h, cands)


@pytest.mark.parametrize("support,L,faces", CASES)
def test_two_term_branch_is_the_resummed_next_order(constants, support, L, faces):
    # reason: the branch rule eps - eps_c = F + h_in F'(h) / (2 h_in'(h)) applied to the two
    # terms of the energy route must give NextOrderResult.branch_strain(resummed=True),
    # h_in**2/alpha + (5/2) b Mq h_in**3, derived independently; centred differences with step
    # 1e-5 h leave a relative error ~1e-10, so 1e-8 of the leading term
    law = alpha(L, support, faces, constants).crease_law
    h = np.array([0.003, 0.01, 0.03, 0.05])
    two = law._branch_of(lambda y: law._terms(y)["leading"] + law._terms(y)["quadrupole"], h)
    ref = law.next_order.branch_strain(h, 0.0, resummed=True)
    assert np.allclose(two, ref, rtol=0, atol=1e-8 * np.max(h**2 / abs(law.alpha))), (two, ref)


def test_subcritical_fold_and_jump(constants):
    # reason: the fold is the least strain of the branch (its slope vanishes there, to the grid's
    # resolution: 4000 points in log h, a step of 0.3%), the jump a root of eps = eps_c; both
    # lie beyond h = 0.05 for the unsupported slab at L = 2.4 and are flagged so
    law = alpha(2.4, "free", "one", constants).crease_law
    f, j = law.fold(), law.jump()
    assert f is not None and j is not None and f.h < j.h
    d = 0.003 * f.h
    slope = (law.branch_strain(np.array([f.h + d])) - law.branch_strain(np.array([f.h - d])))[0] / (2 * d)
    scale = abs(law.branch_strain(np.array([f.h]))[0] - constants.eps_c) / f.h
    assert abs(slope) < 0.02 * scale, (slope, scale)
    assert abs(law.branch_strain(np.array([j.h]))[0] - constants.eps_c) < 1e-12
    assert not f.within_range and not j.within_range
    assert alpha(2.0, "sliding", "one", constants).crease_law.fold() is None


def test_error_estimate_grows_with_depth(constants):
    # reason: every part of the estimate is a power h**3 .. h**5 of the depth (or the constants'
    # spread times such a power), so relative to the leading term it must grow with h
    law = alpha(2.0, "sliding", "one", constants).crease_law
    h = np.array([0.005, 0.01, 0.02, 0.04])
    tr, co = law.errors(h)
    rel = (tr + co) / (h**2 / law.alpha)
    assert np.all(np.diff(rel) > 0), rel


def test_refusals_name_the_parameter(constants):
    # reason: beyond the range, below eps_c on a supercritical branch, and constants without
    # kappa3 are refused with ParameterError naming what to change
    r = alpha(2.0, "sliding", "one", constants)
    with pytest.raises(ParameterError, match=r"h <= 0.05") as e:
        r.strain(0.06)
    assert e.value.parameter == "h"
    with pytest.raises(ParameterError, match=r"eps_c") as e:
        r.depth(constants.eps_c - 1e-4)
    assert e.value.parameter == "eps"
    with pytest.raises(ParameterError, match=r"beyond the law's range") as e:
        r.depth(0.4)
    assert e.value.parameter == "eps"
    bare = replace(constants, kappa3=float("nan"))
    with pytest.raises(ParameterError, match=r"kappa3") as e:
        _ = alpha(2.0, "sliding", "one", bare).crease_law
    assert e.value.parameter == "constants"
    with pytest.raises(ParameterError, match=r"slabs"):
        _ = alpha(2.0, support=__import__("outer.substrate", fromlist=["Substrate"]).Substrate(2.0),
                  constants=constants).crease_law


def test_narrow_cells_have_a_shorter_range(constants):
    # reason: the range is min(0.05, L/18): in narrow cells the FE residual is a function of h/L
    # and reaches 4% of h^2/|alpha| at h/L = 0.056 (docs/data/next_order/narrow_cells.md); the
    # switch to h <= 0.05 is at L = 0.9 (exact arithmetic, 1e-12)
    law = alpha(0.5, "sliding", "one", constants).crease_law
    assert law.h_max == pytest.approx(0.5 / 18, rel=1e-12)
    assert depth_limit(0.9) == pytest.approx(0.05, rel=1e-12) and depth_limit(1.0) == 0.05
    with pytest.raises(ParameterError, match=r"h <= 0.0277778 at L = 0.5"):
        law.strain(0.03)


def test_narrow_cell_estimate_is_not_cancelled(constants):
    # reason: at L = 0.5 the h^4 term's parts cancel (its sum changes sign between h = 0.03 and
    # 0.04, h/L = 0.06 .. 0.08), the finite elements' residual does not; the estimate uses the
    # parts' size, so it is at least h/l (l = L/2) times the largest part at every depth
    # (1e-9: the same arithmetic)
    law = alpha(0.5, "sliding", "one", constants).crease_law
    n, c = law.next_order, constants
    h = np.geomspace(0.005, 0.05, 40)
    quartic = n.quartic_term(h, c.kappa3, law.c1)
    assert quartic[0] > 0 > quartic[-1]
    tr, _ = law.errors(h, route="energy")
    largest_part = max(abs(n.cubic_energy_coefficient), 0.5 * abs(n.degree3_amplitude) * abs(c.kappa3)) * h**4
    assert np.all(tr >= largest_part * h / (0.5 * n.pattern.L) * (1 - 1e-9))


@pytest.mark.parametrize("support,L,faces", CASES[:2])
def test_eps_c_uncertainty_moves_the_depth_as_the_branch_says(constants, support, L, faces):
    # reason: eps_c's own uncertainty shifts the whole branch in strain, so the depth at a
    # strain moves by eps_c_error / (d eps / d h): the branch strains at h -+ h_eps_c_error must
    # differ by twice eps_c_error (to the branch's curvature, 2e-2 relative at these depths)
    r = alpha(L, support, faces, constants)
    d = r.depth(r.strain(0.02).eps)
    dh, de = d.h_eps_c_error, d.at_depth.eps_c_error
    assert de > 0 and dh > 0
    spread = r.strain(d.h + dh).eps - r.strain(d.h - dh).eps
    assert spread == pytest.approx(2 * de, rel=2e-2)

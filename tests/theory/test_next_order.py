"""The O(h) corrections of the matching theory (sulcasym.theory.next_order): closed forms, symmetries,
gauge, and the energy-route algebra."""

import numpy as np
import pytest

from outer.halfspace import homogeneous_solution
from outer.layer import Source, source_field
from sulcasym.constants import InnerConstants, load_cached_constants
from sulcasym.theory.next_order import next_order
from outer.pattern import Pattern
from sulcasym.theory import alpha


@pytest.fixture(scope="module")
def constants():
    return load_cached_constants()


def _dipole_area_flux(eps: float, rho: float = 2.0, n: int = 2001) -> float:
    """``C`` of the half-space dipole's surface displacement ``u2 = C delta(X1)``: by
    incompressibility ``div (u1/lam, lam u2) = 0``, so ``lam C`` is minus the flux of that field
    out through a half circle (trapezoid on the arc, endpoints included)."""
    lam = 1.0 - eps
    th = np.linspace(-np.pi, 0.0, n)
    X = rho * np.stack([np.cos(th), np.sin(th)])
    u = homogeneous_solution(-1, X, eps).u
    wn = (u[0] / lam * np.cos(th) + lam * u[1] * np.sin(th)) * rho
    return float(-np.sum(0.5 * (wn[1:] + wn[:-1]) * np.diff(th)) / lam)


def test_narrow_cell_surface_shift_is_the_folds_area(constants):
    # reason: a narrow sliding cell is a periodic row on a half-space (slab corrections
    # ~exp(-4 pi H/L) < 1e-10 at L = 0.25); the mean of u2 vanishes with the dipole's concentrated
    # surface displacement C delta(X1) counted, so the regular u2 at the sulcus is -C/L exactly.
    # C from the flux through an arc (independent of the spectral solver); trapezoid error of a
    # smooth periodic-like integrand on 2000 intervals < 1e-9 relative
    C = _dipole_area_flux(constants.eps_c)
    for L in (0.25, 0.4):
        r = next_order(L, "sliding", constants=constants)
        assert r.surface_shift * L == pytest.approx(-C, rel=1e-8)


def test_narrow_cell_has_no_quadrupole_term(constants):
    # reason: the regular surface strain of a periodic row of quadrupoles on a half-space is
    # proportional to zeta(-2) = 0 (outer.lattice); only slab corrections exp(-4 pi/L) remain
    r = next_order(0.25, "sliding", constants=constants)
    assert abs(r.quadrupole_strain) < 1e-9
    assert r.kappa == pytest.approx(r.kappa_depth, rel=1e-8)


def test_both_faces_pin_is_a_symmetry_point(constants):
    # reason: the both-faces pattern is symmetric under the point reflection about (L/4, -1/2)
    # (u2 -> -u2), so the FE's pin and the spectral gauge (zero mean u2) agree there to rounding
    p = Pattern("free", 2.4, "both")
    X = np.array([[0.6], [-0.5]])
    u2 = sum(source_field(X, s, p.slab, constants.eps_c, p.L)["u2"][0] for s in p.sources())
    assert abs(u2) < 1e-10


def test_kappa_parts_and_energy_route_algebra(constants):
    # reason: from E/N = m a (x delta - A x^2/2 - B x^(5/2)), x = h_in^2, h_in = h (1 + a R h):
    # the branch has kappa = 2 a R/alpha + 5/2 b Mq and the energy zero kappa_E = a R/alpha + b Mq;
    # check both against a direct numerical solve of the two conditions at small h
    # (error O(h^4)/h^3 -> relative ~1e-4 at h = 1e-4, tolerance 1e-3), and the linearity in b
    r = next_order(3.0, "sliding", constants=constants)
    A, B, aR = 1.0 / r.alpha, constants.b * r.quadrupole_strain, constants.a * r.surface_shift
    h = 1e-4
    h_in = h * (1 + aR * h)
    delta_branch = A * h_in**2 + 2.5 * B * h_in**3  # dE/dh_in = 0
    delta_zero = A * h_in**2 / 2 + B * h_in**3  # E = 0
    assert (delta_branch - h**2 * A) / h**3 == pytest.approx(r.kappa, rel=1e-3)
    assert (delta_zero - h**2 * A / 2) / h**3 == pytest.approx(r.kappa_energy_route, rel=1e-3)
    assert r.kappa_with(constants.b) == pytest.approx(r.kappa, rel=1e-12)
    assert r.kappa_with(0.0) == pytest.approx(r.kappa_depth, rel=1e-12)


def test_theory_result_carries_kappa(constants):
    # reason: the public API returns kappa with alpha and it is the next_order value
    res = alpha(2.0, "sliding", constants=constants)
    assert res.kappa == pytest.approx(next_order(2.0, "sliding", constants=constants).kappa, rel=1e-10)
    assert np.isfinite(res.kappa)


def test_missing_b_leaves_only_the_depth_term():
    # reason: constants without b (user-supplied) still give the gauge term; quadrupole parts NaN
    c = InnerConstants(eps_c=0.3525, a=-1.058)
    r = next_order(2.0, "sliding", constants=c)
    assert np.isfinite(r.kappa_depth) and np.isnan(r.kappa_quadrupole) and np.isnan(r.kappa)


def test_alpha_json_carries_kappa(capsys, constants):
    # reason: `sulcasym alpha --json --next-order` gives kappa per L, the library's value (same
    # numbers); without --next-order the JSON has none of its keys (it is not computed)
    import json

    from sulcasym.cli import main

    assert main(["alpha", "--support", "bonded", "--L", "2", "--json"]) == 0
    assert "kappa" not in json.loads(capsys.readouterr().out)["results"][0]
    assert main(["alpha", "--support", "bonded", "--L", "2", "--json", "--next-order"]) == 0
    row = json.loads(capsys.readouterr().out)["results"][0]
    r = next_order(2.0, "bonded", constants=constants)
    assert row["kappa"] == pytest.approx(r.kappa, rel=1e-12)
    assert row["kappa_energy_route"] == pytest.approx(r.kappa_energy_route, rel=1e-12)
    assert row["degree3_amplitude"] == pytest.approx(r.degree3_amplitude, rel=1e-12)
    assert "x_r" in row["depth_gauge"]


def test_common_offset_fit_recovers_a_shared_tip_offset():
    # reason: branches on one tip mesh share an eps_c error; the joint fit must recover it and
    # each branch's alpha and cubic from synthetic data (exact model, no noise: to 1e-6),
    # where a per-branch fit with its own eps_c cannot tell them apart; held cubic and a common
    # b reproduce the inputs too
    from sulcasym.fe.fits import fit_common_offset

    rng = np.random.default_rng(1)
    delta, ec = 3.0e-6, 0.3525
    truth = [(2.3, 0.40, 0.30, -0.2), (1.6, 0.85, 0.55, -0.7), (0.7, 2.0, 2.0, 0.0)]  # alpha, kE, depth_E, Mq
    br = []
    for al, kE, kd, mq in truth:
        h = np.sort(rng.uniform(0.003, 0.15, 18))
        e0 = ec + delta + h**2 / (2 * al) * (1 + 2 * al * kE * h - 3.0 * h**2)
        br.append((h, e0, al, kE))
    for mode in ("free", "theory"):
        f = fit_common_offset(br, ec, (0.003, 0.15), powers=(2,), kappa=mode)
        assert abs(f["offset"] - delta) < 1e-6 * delta
        assert all(abs(e[0] + 3.0) < 1e-5 for e in f["extra"])  # the h^2 coefficient, per branch
        for (al, kE, *_), a_fe, k_fe in zip(truth, f["alpha_fe"], f["kappa_fe"]):
            assert abs(a_fe / al - 1) < 1e-6 and abs(k_fe - kE) < 1e-6
    # one b for all: kE = kd + b Mq with b = 0.2 for the two branches with a lever
    br2 = [(h, ec + delta + h**2 / (2 * al) * (1 + 2 * al * (kd + 0.2 * mq) * h), al, 0.0)
           for (h, _, al, _), (_, _, kd, mq) in zip(br, truth)]
    f = fit_common_offset(br2, ec, (0.003, 0.15), powers=(), kappa="b", b_parts=[(t[2], t[3]) for t in truth])
    assert abs(f["b"] - 0.2) < 1e-6 and abs(f["offset"] - delta) < 1e-6 * delta


def test_resolved_fits_recover_the_cubic_under_large_higher_orders():
    # reason: the FE's branches carry h^4, h^5, h^6 terms as large as the cubic at h ~ 0.05
    # (relative -45 h^2 + 400 h^3 - 2500 h^4, the sizes measured at sliding L = 8); a fit without
    # them folds them into kappa (here: off by more than 0.2 of a kappa of ~0.5); the resolved
    # fits (extra powers by AICc) must recover alpha to 0.2% and kappa_E to 0.1 in every window
    # and the common b to 0.1 (measured on this model: 0.13%, 0.09, 0.05) from
    # noisy synthetic branches (independent noise 3e-4 of h^2/(2 alpha), the FE's floor; the
    # FE's own residuals share a mesh pattern instead, which this test does not model)
    from sulcasym.fe.fits import aicc, fit_common_offset, resolved_fits

    rng = np.random.default_rng(7)
    ec, delta, b = 0.3525, -5e-7, -0.5
    truth = [(2.3, 0.31, -0.45), (1.6, 0.57, -0.76), (2.27, 0.32, -0.18)]  # alpha, depth_E, Mq
    br = []
    for al, kd, mq in truth:
        h = np.geomspace(0.003, 0.2, 22)
        kE = kd + b * mq
        rel = 1 + 2 * al * kE * h - 45.0 * h**2 + 400.0 * h**3 - 2500.0 * h**4
        e0 = ec + delta + h**2 / (2 * al) * (rel + 3e-4 * rng.standard_normal(h.size))
        br.append((h, e0, al, kE))
    plain = fit_common_offset(br, ec, (0.003, 0.1), powers=(), kappa="free")
    assert max(abs(k - t[3]) for k, t in zip(plain["kappa_fe"], br)) > 0.2
    fits = resolved_fits(lambda w, n: fit_common_offset(br, ec, w, tuple(range(2, 2 + n)), "free"))
    assert len(fits) == 4 and all(f["n_extra"] >= 1 for f in fits)
    for f in fits:
        for (al, _, _), a_fe, k_fe, (_, _, _, kE) in zip(truth, f["fit"]["alpha_fe"], f["fit"]["kappa_fe"], br):
            assert abs(a_fe / al - 1) < 2e-3 and abs(k_fe - kE) < 0.1
    parts = [(kd, mq) for _, kd, mq in truth]
    for f in resolved_fits(lambda w, n: fit_common_offset(br, ec, w, tuple(range(2, 2 + n)), "b", b_parts=parts)):
        assert abs(f["fit"]["b"] - b) < 0.1
    assert aicc({"n": 4, "n_par": 3, "rms": 1e-3}) == float("inf")  # no degrees of freedom left


def test_common_offset_refuses_a_branch_too_thin_for_its_parameters():
    # reason: a resolved fit with many extra powers must not be fitted to a branch with fewer
    # points than its own parameters (+2): a clear ValueError that resolved_fits skips
    from sulcasym.fe.fits import fit_common_offset

    h = np.geomspace(0.003, 0.05, 5)
    br = [(h, 0.3525 + h**2 / 4.6, 2.3, 0.4)] * 2
    with pytest.raises(ValueError, match="fewer than"):
        fit_common_offset(br, 0.3525, (0.003, 0.05), powers=(2, 3, 4), kappa="free")


def test_branch_difference_cancels_the_tip_offset_and_recovers_the_cubics():
    # reason: two branches on one tip mesh share its eps_c error exactly, so their difference at
    # the shared depths has no constant; the resolved difference fit (extra powers by AICc) must
    # recover the difference of 1/(2 alpha) to 0.5% and of kappa_E to 0.15 (measured on this
    # model: at most 0.31% and 0.08 over the four windows) from branches with the FE's higher
    # orders and noise 3e-4 of h^2/(2 alpha) (the FE's floor); the shared offset 5e-7 is 37% of
    # the difference's leading term at h = 0.003, so a pairing that did not cancel it would fail
    from sulcasym.fe.fits import difference_fit, resolved_fits, shared_depth_difference

    rng = np.random.default_rng(3)
    ec, delta = 0.3525, -5e-7
    h = np.geomspace(0.003, 0.2, 24)

    def branch(al, kE, c4, hh):
        rel = 1 + 2 * al * kE * hh + c4 * hh**2 + 300.0 * hh**3
        return ec + delta + hh**2 / (2 * al) * (rel + 3e-4 * rng.standard_normal(hh.size))

    a1, k1, a2, k2 = 0.87, 0.95, 0.69, 1.94
    y1 = branch(a1, k1, -40.0, h)
    keep = np.ones(h.size, bool)
    keep[[5, 11]] = False  # the second branch missed two depths; the pairing must skip them
    y2 = branch(a2, k2, -60.0, h[keep])
    hd, d = shared_depth_difference(h, y1, h[keep], y2)
    assert hd.size == keep.sum() and np.all(np.isin(hd, h[keep]))
    D, K = 1 / (2 * a1) - 1 / (2 * a2), k1 - k2
    fits = resolved_fits(lambda w, n: difference_fit(hd, d, w, n))
    assert len(fits) == 4
    for f in fits:
        assert abs(f["fit"]["D"] / D - 1) < 5e-3 and abs(f["fit"]["K"] - K) < 0.15
    # offsets that do not cancel (another tip mesh): the fit with a free constant finds them,
    # to 10% (measured: 1-5% for a difference of 2e-7)
    for f in resolved_fits(lambda w, n: difference_fit(hd, d + 2e-7, w, n, constant=True)):
        assert abs(f["fit"]["offset"] / 2e-7 - 1) < 0.1
    with pytest.raises(ValueError, match="shared"):
        shared_depth_difference(h, y1, h[:3] * 1.01, y2[:3])


def test_bottom_face_sources_are_mirror_images_of_top_face_sources():
    # reason: the both-faces theory couples the top crease to the bottom creases' dipoles and
    # quadrupoles through fields of bottom-face sources; on a symmetric (unsupported) slab they
    # must be the mirror images X2 -> -1 - X2 of the top-face fields: u1 and u1,1 equal, u2
    # opposite, to round-off (1e-9 of the field)
    p = Pattern(support="free", L=1.0, faces="both")
    X = np.array([[0.3, 0.1, 0.45], [-0.2, -0.45, -0.05]])
    Xm = np.array([X[0], -1.0 - X[1]])
    for kind in ("dipole", "quadrupole"):
        top = source_field(X, Source(0.0, "top", kind, 1.0), p.slab, 0.35252, 1.0)
        bot = source_field(Xm, Source(0.0, "bottom", kind, 1.0), p.slab, 0.35252, 1.0)
        for name, sign in (("u1", 1.0), ("u11", 1.0), ("u2", -1.0)):
            scale = np.max(np.abs(top[name]))
            assert np.max(np.abs(bot[name] - sign * top[name])) < 1e-9 * scale, (kind, name)


@pytest.mark.parametrize("support, L, faces", [("free", 1.0, "both"), ("sliding", 0.5, "one"), ("bonded", 4.0, "one")])
def test_degree3_amplitude_is_the_cubic_of_the_surface_displacement(constants, support, L, faces):
    # reason: the degree-3 amplitude comes from the spectral solver's u1,111 component at the
    # sulcus (own regular part plus every other dipole); independently, the cubic coefficient
    # of the tangential surface displacement u1(X1, 0) near the sulcus over that of F_3 (whose
    # u1 on the face is f X1**3, the only degree with a cubic there) must give the same. A
    # least-squares odd quintic on |X1| <= w = 0.03 min(L, 1) leaves the septic term, of
    # relative size ~ (3!/7!) (k w)**4 ~ 1e-6 with k = 2 pi / L (measured 9e-7 at L = 0.5):
    # 1e-5 relative asked
    p = Pattern(support=support, L=L, faces=faces)
    srcs = p.sources()
    xs = np.linspace(-0.03, 0.03, 13) * min(L, 1.0)
    X = np.array([srcs[0].x1 + xs, np.zeros_like(xs)])
    u1 = sum(source_field(X, Source(s.x1, s.face, s.kind, 1.0), p.slab, constants.eps_c, p.L,
                          singular=(i != 0))["u1"] for i, s in enumerate(srcs))
    cubic = np.polyfit(xs, u1, 5)[2]
    f = homogeneous_solution(3, np.array([1.0, 0.0]), constants.eps_c).u[0]
    r = next_order(L, support, faces, constants=constants)
    assert r.degree3_amplitude == pytest.approx(constants.a * cubic / f, rel=1e-5)
    assert r.quartic_energy_route(-2.0) == pytest.approx(-r.degree3_amplitude, rel=1e-12)


def test_degree3_term_algebra(constants):
    # reason: (S_3/2) (c0 + c1/4 + c1 ln(l/h)) h**4 exactly (closed form): at h = l only c0 +
    # c1/4 is left, with c1 = 0 it is quartic_energy_route(c0), and its log slope d/d ln(1/h)
    # of term/h**4 is c1 S_3 / 2; linear in (c0, c1) to round-off
    r = next_order(1.0, "free", "both", constants=constants)
    h = np.array([0.01, 0.02, 0.05])
    assert r.degree3_term(0.5, 3.0, -1.8, 0.5) == pytest.approx(0.5 * r.degree3_amplitude * 2.55 * 0.5**4, rel=1e-14)
    assert r.degree3_term(0.02, 3.0, 0.0, 0.5) == pytest.approx(r.quartic_energy_route(3.0) * 0.02**4, rel=1e-14)
    t = r.degree3_term(h, 3.0, -1.8, 0.5) / h**4
    slope = np.diff(t) / np.diff(np.log(1 / h))
    assert np.allclose(slope, 0.5 * r.degree3_amplitude * -1.8, rtol=1e-12)
    both = r.degree3_term(h, 3.0, -1.8, 0.5)
    parts = r.degree3_term(h, 3.0, 0.0, 0.5) + r.degree3_term(h, 0.0, -1.8, 0.5)
    assert np.allclose(both, parts, rtol=1e-13)

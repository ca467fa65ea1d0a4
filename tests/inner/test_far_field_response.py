"""The isolated sulcus in a prescribed degree-2 far field (inner.sulcus.far_field_response): the
threshold shift that the quadrupole b predicts (sulcasym.theory.next_order, term (ii))."""

import numpy as np
import pytest

from inner.sulcus.far_field_response import DrivenSulcusDomain, degree2_coupling, degree2_threshold_slope
from outer.fe.mesh import QuarterDiscSpec
from outer.halfspace import homogeneous_solution


def test_degree2_field_is_quadratic_and_symmetric():
    # reason: F_2 is a homogeneous polynomial of degree 2, so the centred second difference of
    # u2 along the surface is exact up to rounding at any step, and u1 is odd in X1 (the field
    # respects the mirror, so it can be imposed with u1 = 0 on the mirror)
    c1, c2 = degree2_coupling(0.35, d=1e-2), degree2_coupling(0.35, d=1e-3)
    assert c1 == pytest.approx(c2, rel=1e-6)
    X = np.array([[0.3, -0.3], [-0.2, -0.2]])
    u = homogeneous_solution(2, X, 0.35).u
    assert u[0, 0] == pytest.approx(-u[0, 1], rel=1e-12) and u[1, 0] == pytest.approx(u[1, 1], rel=1e-12)


def test_driven_domain_carries_the_field_on_the_arc():
    # reason: the arc data must be A(eps) X + S F_2(X) exactly, both in the initial guess and in
    # the Dirichlet values the Newton solve imposes (constraints holding the
    # homogeneous values only would make the driven branches equal the undriven ones to 1e-15);
    # with the field following the strain, its eps-derivative is in dvalues (centred difference
    # of a smooth field: 1e-8)
    spec = QuarterDiscSpec(R=1.0, r_min=1e-2, n_theta=4, aspect=1.5)
    base = super(DrivenSulcusDomain, DrivenSulcusDomain(spec, 0.0, 2, 0.35))
    for eps_ref in (0.35, None):
        dom = DrivenSulcusDomain(spec, 0.02, 2, eps_ref)
        far = dom.far_nodes
        e = 0.351
        F = 0.02 * homogeneous_solution(2, dom.space.node_x[:, far], 0.35 if eps_ref else e).u
        z = dom.reference_field(e) - super(DrivenSulcusDomain, dom).reference_field(e)
        assert np.allclose(z[2 * far], F[0], atol=1e-14) and np.allclose(z[2 * far + 1], F[1], atol=1e-14)
        c, c0 = dom.constraints(), base.constraints()
        imposed = np.zeros(dom.space.n)
        imposed[c.dirichlet] = c.values(e) - c0.values(e)
        assert np.allclose(imposed[2 * far], F[0], atol=1e-14) and np.allclose(imposed[2 * far + 1], F[1], atol=1e-14)
        dF = np.zeros(dom.space.n)
        dF[c.dirichlet] = c.dvalues(e) - c0.dvalues(e)
        if eps_ref is None:
            G = 0.02 * (homogeneous_solution(2, dom.space.node_x[:, far], e + 1e-4).u
                        - homogeneous_solution(2, dom.space.node_x[:, far], e - 1e-4).u) / 2e-4
            assert np.allclose(dF[2 * far], G[0], atol=1e-8) and np.allclose(dF[2 * far + 1], G[1], atol=1e-8)
            assert np.abs(G).max() > 1e-4  # the field does depend on eps
        else:
            assert np.abs(dF).max() == 0.0


@pytest.mark.slow
def test_threshold_shift_in_a_degree2_field_has_the_quadrupole_slope():
    # reason: E(h) = h^2 [m a delta + m_q b c_2 S h] predicts that the branch moves by
    # k1 S h with k1 = -(3/2) m_q b c_2 / (m a) = -0.088 for b = -0.38 (+0.28 for the paper's
    # b = +1.21). The arc field follows the strain (F_2(X; eps): a fixed F_2(X; eps_c) leaves a
    # mismatch whose strain mimics the signal, measured -0.2 instead). Odd part in S (removes the
    # S^2 response of the flat disc), fitted as k1 + k2 h over h = 0.02..0.05 (the finite domain
    # adds O(S h^2)). Measured on 6 sectors, S = 0.03: k1 = -0.100, k2 = +1.2, i.e.
    # b = -0.44. Tolerance 0.035 on k1 (+-0.15 in b, the h-trend's extrapolation): confirms the
    # size and sign of the inner b and the 3/2 of the derivation, and excludes the paper's value.
    # ~4 CPU-minutes.
    from inner.sulcus.far_field_response import response_branches
    from sulcasym.constants import load_cached_constants

    c = load_cached_constants()
    spec = QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=6, aspect=1.5)
    br = response_branches(spec, [0.03], depths=(0.05, 0.04, 0.03, 0.025, 0.02), eps_ref=None)
    k1, k2 = br.slope(0.03)
    pred = degree2_threshold_slope(c.a, c.b, c.eps_c)
    assert k1 < 0
    assert abs(k1 - pred) < 0.035


def test_degree3_angular_integral_is_converged_and_the_log_slope_is_its_formula():
    # reason: the integrand of I is smooth and periodic in the mirror-extended angle, so the
    # trapezoid rule converges geometrically: 41 and 2001 nodes must agree to 1e-10 relative;
    # c1 = 2 a I / m is the closed form of the derivation (round-off)
    from inner.sulcus.far_field_response import degree3_angular_integral, degree3_log_slope
    from outer.layer import moment_per_amplitude

    eps, a = 0.3525, -1.058
    I = degree3_angular_integral(eps, n=2001)
    assert degree3_angular_integral(eps, n=41) == pytest.approx(I, rel=1e-10)
    assert degree3_log_slope(a, eps) == pytest.approx(2 * a * I / moment_per_amplitude(eps), rel=1e-14)


def test_degree3_log_slope_agrees_with_the_measured_one():
    # reason: the derived c1 = 2 a I / m (-1.89) against the inner solver's, measured by
    # validation/inner_degree3_response.py in discs of three radii (committed data: -1.80 on 8
    # sectors at S R^2 = 0.01; -1.70 on 6 sectors, -1.98 at twice the amplitude without its
    # outlier, about -1.74 extrapolated to S -> 0). Tolerance 12%: the measured spread over those
    # variants is -1.70 .. -2.0 about the prediction
    import json
    import pathlib

    from inner.sulcus.far_field_response import degree3_log_slope
    from sulcasym.constants import load_cached_constants

    c = load_cached_constants()
    path = pathlib.Path(__file__).parents[2] / "docs" / "data" / "next_order" / "degree3_response.json"
    measured = json.loads(path.read_text())["fits"]["S R^2 = 0.01"]["c1"]
    assert measured == pytest.approx(degree3_log_slope(c.a, c.eps_c), rel=0.12)


@pytest.mark.slow
def test_threshold_shift_in_a_degree3_field_has_the_derived_log_slope():
    # reason: the branch shift per S h^2 in a degree-3 field is c0 + c1 ln(R/h) with the derived
    # c1 = 2 a I / m = -1.89; one disc (R = 1, 8 sectors, S = 0.01) over h = 0.015 .. 0.05 gave
    # -1.83. Tolerance 15%: one disc spans only ln(0.05/0.015) = 1.2 in the
    # logarithm, and the amplitude moves c1 by ~10%. ~1 CPU-minute
    from inner.sulcus.far_field_response import degree3_log_slope, response_branches
    from sulcasym.constants import load_cached_constants

    c = load_cached_constants()
    spec = QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=8, aspect=1.5)
    seed = QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5)
    h = np.array([0.05, 0.04, 0.03, 0.02, 0.015])
    br = response_branches(spec, [0.01], depths=tuple(h), degree=3, eps_ref=None, seed_spec=seed)
    y = br.odd_shift(0.01) / (0.01 * h**2)
    c1 = np.polyfit(np.log(1.0 / h), y, 1)[0]
    assert c1 == pytest.approx(degree3_log_slope(c.a, c.eps_c), rel=0.15)


def test_transparent_arc_carries_the_dipole_on_the_prescribed_nodes():
    # reason: with arc_dipole D the prescribed values gain D F_-1(X; eps) on every prescribed
    # node but the tip (there the depth is prescribed and F_-1 is singular); on the mirror axis
    # u1 of F_-1 vanishes, so the mirror condition is kept. Exact data: 1e-14
    spec = QuarterDiscSpec(R=1.0, r_min=1e-2, n_theta=4, aspect=1.5)
    dom = DrivenSulcusDomain(spec, 0.01, 3, None)
    e = 0.351
    c0 = dom.constraints()
    v0 = c0.values(e)
    dom.arc_dipole = 0.003
    c = dom.constraints()
    dd = c.dirichlet
    X = dom.space.node_x[:, dd // 2]
    away = np.hypot(X[0], X[1]) > 1e-12
    F = homogeneous_solution(-1, X[:, away], e).u[(dd % 2)[away], np.arange(away.sum())]
    diff = c.values(e) - v0
    assert np.allclose(diff[away], 0.003 * F, rtol=0, atol=1e-14)
    assert np.all(diff[~away] == 0.0)
    far = np.isin(dd // 2, dom.far_nodes)
    assert np.abs(diff[far]).max() > 1e-3  # the arc does carry it


def _disc_terms(n_theta=8):
    from inner.sulcus.domain import SulcusDomain
    from inner.sulcus.far_field_response import disc_image_integrals

    return disc_image_integrals(SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=n_theta, aspect=1.5)), 0.35252)


def test_disc_image_integrals_are_mesh_converged_and_pinned():
    # reason: X1, X2 are integrals of bounded fields over the unit disc on the inner solver's
    # graded mesh; 6, 8 and 12 sectors agreed to 5e-4 (-1.0662 / -1.1834 on 8).
    # Tolerances: 2e-3 between meshes; 3e-3 against the values the docs and the committed
    # kappa_3 use (a sign, a factor or a dropped mirror doubling moves them by 100%)
    six, eight = _disc_terms(6), _disc_terms(8)
    assert six == pytest.approx(eight, rel=2e-3)
    assert eight == pytest.approx((-1.06619, -1.18336), rel=3e-3)


def test_kappa3_from_disc_reproduces_the_committed_values():
    # reason: the conversion c0 -> kappa_3 = c0 + c1/4 - (2a/m)[(2 - theta) X1 - (1 - theta) X2]
    # with the committed disc fits (c0 at the derived c1, depths h: +3.384 clamped, +3.658 transparent)
    # and the disc terms gave +2.161 and +2.342 (hand check: 2a/m = -0.7902,
    # corrections -0.750 and -0.843). Tolerance 1e-3 (the inputs' rounding)
    from inner.sulcus.far_field_response import degree3_log_slope, kappa3_from_disc

    a, eps = -1.058, 0.35252
    c1 = degree3_log_slope(a, eps)
    X1, X2 = -1.06619, -1.18336
    assert kappa3_from_disc(3.384, c1, a, eps, X1, X2, 0.0) == pytest.approx(2.161, abs=1e-3)
    assert kappa3_from_disc(3.658, c1, a, eps, X1, X2, 1.0) == pytest.approx(2.342, abs=1e-3)


def _committed_kappa3(name, theta, refer=True):
    """kappa_3 recomputed from a committed disc run (odd part at S R^2 = 0.01, c0 at the derived
    c1, depths referred to the crease's local surface unless ``refer`` is False)."""
    import json
    import pathlib

    from inner.sulcus.far_field_response import degree3_log_slope, disc_c0, kappa3_from_disc

    data = json.loads((pathlib.Path(__file__).parents[2] / "docs" / "data" / "next_order" / name).read_text())
    a, eps = data["a"], data["eps_c"]
    c1 = degree3_log_slope(a, eps)
    t = data["disc_terms"]
    rows = [(R, data["depths"], run["odd_over_S_h2 at S R^2 = 0.01"]) for R, run in data["runs"].items()]
    c0 = disc_c0(rows, c1, a, t["d0"] if refer else 0.0, theta if refer else 1.0)
    return kappa3_from_disc(c0, c1, a, eps, t["X1"], t["X2"], theta), data


def test_clamped_and_transparent_discs_give_one_kappa3():
    # reason: kappa_3 is the crease's own constant; recomputed from the committed branches the
    # clamped and transparent discs gave +2.30 and +2.34. Tolerance 8%: c0 carries
    # the fits' rms of 0.1-0.25. The file's own value must be this recomputation (2e-3)
    k0, d0 = _committed_kappa3("degree3_response.json", 0.0)
    k1, _ = _committed_kappa3("degree3_response_transparent.json", 1.0)
    assert k0 == pytest.approx(k1, rel=0.08)
    assert k0 == pytest.approx(d0["fits"]["S R^2 = 0.01"]["kappa3"], abs=2e-3)


def test_kappa3_does_not_depend_on_the_arc_once_depths_are_referred():
    # reason: with theta a h^2 F_-1 on the arc (theta = 0, 1, 2, 4 at R = 1) the disc terms and
    # the image's translation of the crease are the whole set-up dependence, so kappa_3 must not
    # trend with theta. Measured: slope +0.00 per unit theta with the depths
    # referred to h_in, +0.14 without (disc terms alone). Tolerance 0.06 per unit theta, half
    # the unreferred slope (theta = 4 is the noisiest run, rms 0.47)
    runs = [("degree3_response_theta0.json", 0.0), ("degree3_response_transparent.json", 1.0),
            ("degree3_response_theta2.json", 2.0), ("degree3_response_theta4.json", 4.0)]
    th = np.array([t for _, t in runs])
    k = np.array([_committed_kappa3(n, t)[0] for n, t in runs])
    raw = np.array([_committed_kappa3(n, t, refer=False)[0] for n, t in runs])
    assert abs(np.polyfit(th, k, 1)[0]) < 0.06
    assert np.polyfit(th, raw, 1)[0] > 0.06  # the bias the referral removes is there


def test_degree4_log_is_the_annulus_integral_and_the_disc_terms_are_pinned():
    # reason: the degree-4 response's logarithm is claimed to be the (dipole, quadrupole,
    # degree-4) cubic term, homogeneous of degree -2: its integral over the half annulus
    # 0.1 < r < 0.4 (polar Gauss rule, independent of the trapezoid in theta) must be J_q
    # ln 4 to 1e-8, and l4 = b J_q / m (+1.303 at b = -0.382; a sign or the factor 6 moves it
    # by 100%). The disc's dipole term Y4 = int 3 T(F, F, F_4) over the unit disc is the
    # angular integral times R = 1 (integrand ~ r^-1; the mesh quadrature misses the tip
    # region: 0.3% on 8 sectors); P and Q_d are pinned to 1% at the values the docs quote
    # (-1.462, +1.269 on 12 sectors; -1.459, +1.270 on 8), 6 and 8 sectors agreeing to 3e-3.
    from inner.sulcus.domain import SulcusDomain
    from inner.sulcus.far_field_response import (degree4_disc_terms, degree4_log_coefficient,
                                                 degree4_quadrupole_angular_integral)
    from outer.cubic import trilinear
    from outer.layer import moment_per_amplitude

    eps, a, b = 0.35252, -1.058, -0.382
    Jq = degree4_quadrupole_angular_integral(eps)
    xr, wr = np.polynomial.legendre.leggauss(24)
    xt, wt = np.polynomial.legendre.leggauss(64)
    r = 0.25 + 0.15 * xr
    th = -0.5 * np.pi + 0.5 * np.pi * xt
    R, T = np.meshgrid(r, th, indexing="ij")
    X = np.stack([(R * np.cos(T)).ravel(), (R * np.sin(T)).ravel()])
    f = [homogeneous_solution(k, X, eps) for k in (-1, -2, 4)]
    val = 6.0 * trilinear(*[(x.grad, x.q) for x in f]).reshape(R.shape)
    annulus = float(np.einsum("i,j,ij->", 0.15 * wr * r, 0.5 * np.pi * wt, val))
    assert annulus == pytest.approx(Jq * np.log(4.0), rel=1e-8)
    assert degree4_log_coefficient(b, eps) == pytest.approx(b * Jq / moment_per_amplitude(eps), rel=1e-12)
    assert degree4_log_coefficient(b, eps) == pytest.approx(1.303, abs=0.01)
    th = np.linspace(-np.pi, 0.0, 2001)
    Xc = np.stack([np.cos(th), np.sin(th)])
    fc = [homogeneous_solution(k, Xc, eps) for k in (-1, -1, 4)]
    ang = float(np.trapezoid(3.0 * trilinear(*[(x.grad, x.q) for x in fc]), th))
    terms = [degree4_disc_terms(SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=n, aspect=1.5)), eps, a, b)
             for n in (6, 8)]
    assert terms[1]["Y4"] == pytest.approx(ang, rel=5e-3)
    for k in ("P", "Q_d"):
        assert terms[0][k] == pytest.approx(terms[1][k], rel=3e-3)
    assert terms[1]["P"] == pytest.approx(-1.459, rel=1e-2) and terms[1]["Q_d"] == pytest.approx(1.270, rel=1e-2)


def test_degree4_fit_recovers_a_known_constant_and_the_committed_value():
    # reason: lambda4 is read from the disc's branch through degree4_response_fit, whose model
    # is odd/(S h^2) = P + (5/2) lambda4 h - (l4/2) h (5 ln(1/h) - 1) + Q_d h (written out here
    # independently). A synthetic branch with lambda4 = 6 must give 6 back to 1e-9 both with P
    # held and free (a factor 2 for 5/2 or a flipped log sign gives 7.5 or more). The committed
    # run (docs/data/next_order/degree4_response.json) refitted must reproduce its own 8.53 at
    # S R^3 = 0.01, h >= 0.015 (1e-6), and S R^3 = 0.005 must agree with 0.01 to 0.2 (the
    # amplitude-converged reading the docs quote; measured 8.63 against 8.53).
    import json
    import pathlib

    from inner.sulcus.far_field_response import degree4_response_fit

    h = np.array([0.05, 0.04, 0.035, 0.03, 0.025, 0.02, 0.015])
    P, Qd, l4, lam = -1.46, 1.27, 1.30, 6.0
    y = P + 2.5 * lam * h - 0.5 * l4 * h * (5.0 * np.log(1.0 / h) - 1.0) + Qd * h
    f = degree4_response_fit(h, y, l4, P, Qd, 0.015)
    assert f["lambda4"] == pytest.approx(lam, abs=1e-9) and f["lambda4_P_free"] == pytest.approx(lam, abs=1e-9)
    assert f["P_fit"] == pytest.approx(P, abs=1e-9) and f["rms"] < 1e-12
    d = json.loads((pathlib.Path(__file__).parents[2] / "docs" / "data" / "next_order"
                    / "degree4_response.json").read_text())
    hd, t = np.array(d["depths"]), d["disc_terms"]
    eps = {float(k): np.array(v) for k, v in d["eps"].items()}

    def refit(S):
        y = 0.5 * (eps[S] - eps[-S]) / (S * hd**2)
        return degree4_response_fit(hd, y, d["l4"], t["P"], t["Q_d"], 0.015)["lambda4"]

    stored = next(r["lambda4"] for r in d["fits"]["S R^3 = 0.01"] if r["h_min"] == 0.015)
    assert refit(0.01) == pytest.approx(stored, abs=1e-6) and stored == pytest.approx(8.53, abs=0.01)
    assert abs(refit(0.005) - refit(0.01)) < 0.2


def test_degree4_lambda4_does_not_depend_on_the_arc():
    # reason: the clamped arc (theta = 0) has the dipole's image, its own disc terms P, Q_d and
    # the image's translation of the crease (depths referred to h_in); the transparent one has
    # none of these. Refitted from the committed branches (S R^3 = 0.01, h >= 0.015, P held),
    # lambda4 must be the same with them accounted for: measured 8.62 against 8.53. Tolerance
    # 0.25: without the referral the clamped value is 8.15 (0.38 off), with the transparent P
    # held instead of P(theta = 0) about 10.5; both must fail it
    import json
    import pathlib

    from inner.sulcus.far_field_response import degree4_response_fit
    from sulcasym.constants import load_cached_constants

    base = pathlib.Path(__file__).parents[2] / "docs" / "data" / "next_order"
    a = load_cached_constants().a  # the run's a (validation/inner_degree4_response.py reads the cache)

    def lam(name, theta, refer=True, P=None):
        d = json.loads((base / name).read_text())
        h, t, S = np.array(d["depths"]), d["disc_terms"], 0.01
        eps = {float(k): np.array(v) for k, v in d["eps"].items()}
        h_in = h * (1.0 + (1.0 - theta) * a * t.get("d0", 0.0) * h) if refer else h
        y = 0.5 * (eps[S] - eps[-S]) / (S * h_in**2)
        return degree4_response_fit(h_in, y, d["l4"], t["P"] if P is None else P, t["Q_d"], 0.015)["lambda4"]

    transparent = lam("degree4_response.json", 1.0)
    clamped = lam("degree4_response_theta0.json", 0.0)
    assert clamped == pytest.approx(transparent, abs=0.25)
    assert abs(lam("degree4_response_theta0.json", 0.0, refer=False) - transparent) > 0.25
    assert abs(lam("degree4_response_theta0.json", 0.0, P=-1.4619) - transparent) > 0.25

"""The exact spectral layer solver (:mod:`outer.layer`): field equations, boundary conditions,
symmetries, reciprocity and limits, each checked numerically with a tolerance and a reason.

Scaling: slab thickness 1, shear modulus 1, reference coordinates (top face ``X2 = 0``).
"""

import numpy as np
import pytest
from scipy.integrate import quad

import outer.layer as layer
from outer.errors import ParameterError
from outer.layer import (
    Source,
    field,
    interaction_matrix,
    moment_per_amplitude,
    regular_at_source,
    regular_surface_strain,
    source_field,
)
from outer.modes import Layer, Slab

EPS = 0.354  # a test strain near eps_c; any 0 < eps < eps_B must work
LAM = 1.0 - EPS
P0 = LAM**-2

#: (slab, L, face, kind): every support, periodic and isolated, both faces of the free slab.
CASES = [
    (Slab("sliding"), 2.7, "top", "dipole"),
    (Slab("sliding"), None, "top", "quadrupole"),
    (Slab("bonded"), 3.0, "top", "quadrupole"),
    (Slab("bonded"), None, "top", "dipole"),
    (Slab("free"), 2.0, "top", "dipole"),
    (Slab("free"), 2.0, "bottom", "quadrupole"),
    (Slab("free"), 2.0, "bottom", "dipole"),
    # a film (modulus 1) on a layer of modulus 3, loaded on the stiff layer's free face
    (Slab("free", layers=(Layer(0.4, 1.0), Layer(0.6, 3.0))), 2.0, "bottom", "dipole"),
]
IDS = [f"{s.bottom}{len(s.layers)}-L{L}-{f}-{k}" for s, L, f, k in CASES]


def _at(X1, X2, src, slab, L, singular=True, eps=EPS):
    X = np.array(np.broadcast_arrays(np.atleast_1d(np.asarray(X1, float)),
                                     np.atleast_1d(np.asarray(X2, float))))
    return source_field(X, src, slab, eps, L, singular=singular)


def _d(fun, h=1e-3):
    """Fourth-order central difference of ``fun(h)`` at 0 (error ~ h**4 f^(5) / 30)."""
    return (-fun(2 * h) + 8 * fun(h) - 8 * fun(-h) + fun(-2 * h)) / (12 * h)


def _modulus(slab, X2):
    """Shear modulus of the layer holding each point (points off the interfaces)."""
    z = slab.interfaces()
    i = np.clip(np.searchsorted(-z[1:], -np.atleast_1d(X2)), 0, len(slab.layers) - 1)
    return np.array([ly.modulus for ly in slab.layers])[i]


def _stress(f, mu=1.0):
    """``dS = mu (grad u - p0 cof(grad u)) - q cof A`` (theory notes section 4; ``q`` is in
    units of the top modulus, as the solver returns it), shape (2, 2, N)."""
    G = f.grad
    cof = np.array([[G[1, 1], -G[1, 0]], [-G[0, 1], G[0, 0]]])
    return mu * (G - P0 * cof) - f["q"] * np.array([[1 / LAM, 0], [0, LAM]])[..., None]


# ---------------------------------------------------------------- field equations inside


@pytest.mark.parametrize("slab, L, face, kind", CASES, ids=IDS)
def test_gradients_are_derivatives_of_displacement(slab, L, face, kind):
    # The solver returns u and its gradient from separate modal factors; 4th-order differences
    # of u (h = 1e-3, error ~1e-12 x field derivatives of order 1e2 here) must reproduce them.
    src = Source(0.1, face, kind)
    X1, X2 = np.array([0.47, -0.35, 0.9]), np.array([-0.41, -0.62, -0.2])
    f = _at(X1, X2, src, slab, L)
    scale = np.max(np.abs(f.grad))
    pairs = [("u11", "u1", 0), ("u12", "u1", 1), ("u21", "u2", 0), ("u22", "u2", 1),
             ("u111", "u11", 0), ("u1111", "u111", 0)]
    for name, base, axis in pairs:
        def g(h, base=base, axis=axis):
            return _at(X1 + h * (axis == 0), X2 + h * (axis == 1), src, slab, L)[base]
        # u1,111 is a derivative more than the gradient: relative to its own size where larger
        err = np.max(np.abs(_d(g) - f[name])) / max(scale, float(np.max(np.abs(f[name]))))
        assert err < 1e-8, f"{name} vs FD of {base}: relative error {err:.2e}"


@pytest.mark.parametrize("slab, L, face, kind", CASES, ids=IDS)
def test_constraint_and_equilibrium(slab, L, face, kind):
    src = Source(-0.2, face, kind)
    X1, X2 = np.array([0.31, -0.75, 0.6, 1.3]), np.array([-0.3, -0.5, -0.77, -0.15])
    f = _at(X1, X2, src, slab, L)
    scale = np.max(np.abs(f.grad))
    # incompressibility cof A : grad u = u11/lam + lam u22 holds mode by mode: round-off
    con = np.max(np.abs(f["u11"] / LAM + LAM * f["u22"])) / scale
    assert con < 1e-13, f"constraint residual {con:.2e}"
    # equilibrium div dS = 0 from 4th-order differences of the stresses built from grad and q
    mu = _modulus(slab, X2)
    div = (_d(lambda h: _stress(_at(X1 + h, X2, src, slab, L), mu)[:, 0])
           + _d(lambda h: _stress(_at(X1, X2 + h, src, slab, L), mu)[:, 1]))
    err = np.max(np.abs(div)) / np.max(np.abs(_stress(f, mu)))
    assert err < 1e-7, f"equilibrium residual (relative, FD-limited) {err:.2e}"


# ---------------------------------------------------------------- boundary conditions


@pytest.mark.parametrize("slab, L, face, kind", CASES, ids=IDS)
def test_boundary_conditions(slab, L, face, kind):
    src = Source(0.0, face, kind)
    X1 = np.linspace(0.3, 1.0, 6)  # away from the source (and from its images for L >= 2)
    top, bot = _at(X1, 0.0, src, slab, L), _at(X1, -1.0, src, slab, L)
    scale = np.max(np.abs(_stress(_at(X1, -0.5, src, slab, L), _modulus(slab, -0.5))))
    St = _stress(top, _modulus(slab, 0.0))[:, 1]  # dS . e2 on the two faces
    Sb = _stress(bot, _modulus(slab, -1.0))[:, 1]
    # the loaded or unloaded free faces: traction-free to round-off of the mode sums
    assert np.max(np.abs(St)) / scale < 1e-11, "top face not traction-free"
    if slab.bottom == "free":
        assert np.max(np.abs(Sb)) / scale < 1e-11, "free bottom face not traction-free"
    elif slab.bottom == "sliding":
        assert np.max(np.abs(bot["u2"])) < 1e-13, "sliding bottom: u2 must vanish"
        assert np.max(np.abs(Sb[0])) / scale < 1e-11, "sliding bottom: shear must vanish"
    else:
        assert np.max(np.abs(bot.u)) < 1e-13, "bonded bottom: u must vanish"


def test_sources_need_a_free_face_and_points_inside():
    with pytest.raises(ParameterError):
        source_field(np.array([[0.0], [-1.0]]), Source(0.0, "bottom"), Slab("sliding"), EPS)
    with pytest.raises(ParameterError):
        source_field(np.array([[0.0], [-1.5]]), Source(0.0, "top"), Slab("sliding"), EPS)
    with pytest.raises(ParameterError):
        Source(0.0, "side")
    with pytest.raises(ParameterError):
        regular_surface_strain(Slab("sliding"), EPS, -2.0)


# ---------------------------------------------------------------- reciprocity (Betti)


@pytest.mark.parametrize("slab, L", [(Slab("sliding"), 3.1), (Slab("sliding"), None),
                                     (Slab("bonded"), None), (Slab("free"), 2.0)])
def test_dipole_reciprocity(slab, L):
    # Betti: the work of dipole j's load on i's field, P_i u11(i; j) with equal moments per
    # amplitude on both faces (the bottom load is the mirror image), is symmetric. (Here it
    # also follows from the mirror symmetries; see the asymmetric slab below.)
    srcs = [Source(0.0, "top"), Source(0.83, "top")]
    if slab.bottom == "free":
        srcs += [Source(0.3, "bottom"), Source(-0.6, "bottom")]
    M = interaction_matrix(srcs, slab, EPS, L)
    err = np.max(np.abs(M - M.T)) / np.max(np.abs(M))
    assert err < 1e-12, f"interaction matrix asymmetric by {err:.2e}"
    assert np.min(np.abs(M[~np.eye(len(srcs), dtype=bool)])) > 1e-3, "trivial coupling"


@pytest.mark.parametrize("L", [2.0, 3.3])
def test_dipole_reciprocity_across_an_asymmetric_slab(L):
    # On one face (and across a mid-plane symmetric slab) the symmetry of M follows from the
    # mirror symmetries alone; a two-layer free slab (moduli 1 and 3) makes top <-> bottom
    # reciprocity a genuine test. Moments per amplitude scale with the loaded layer's modulus,
    # so G = M / mu_j (per unit moment) is the symmetric matrix.
    slab = Slab("free", layers=(Layer(0.4, 1.0), Layer(0.6, 3.0)))
    srcs = [Source(0.0, "top"), Source(0.3, "bottom"), Source(-0.75, "bottom"), Source(1.1, "top")]
    mu = np.array([slab.layers[0 if s.face == "top" else -1].modulus for s in srcs])
    G = interaction_matrix(srcs, slab, EPS, L) / mu[None, :]
    err = np.max(np.abs(G - G.T)) / np.max(np.abs(G))
    assert err < 1e-12, f"asymmetric by {err:.2e}:\n{G}"
    assert abs(G[0, 1]) > 1e-2, "no coupling across the slab"


@pytest.mark.parametrize("slab, L", [(Slab("free"), 2.0), (Slab("sliding"), None)])
def test_mixed_reciprocity_dipole_quadrupole(slab, L):
    # Work conjugates of unit moments: dipole (T1 = -P delta') <-> +u1,1; top quadrupole
    # (T2 = -Q delta'') <-> -u2,11, bottom quadrupole (mirror load T2 = +Q delta'') <-> +u2,11.
    # u2,11 from a 4th-order difference of u21 along the face (relative error ~1e-10).
    faces = ["top", "bottom"] if slab.bottom == "free" else ["top"]
    srcs = [Source(0.0, "top", "dipole"), Source(0.7, faces[-1], "quadrupole"),
            Source(-0.45, "top", "quadrupole")]
    n = len(srcs)
    G = np.zeros((n, n))
    for j, sj in enumerate(srcs):
        per_moment = 1.0 / moment_per_amplitude(EPS, sj.kind)
        for i, si in enumerate(srcs):
            if i == j:
                continue
            y = slab.face_X2(si.face)
            if si.kind == "dipole":
                G[i, j] = _at(si.x1, y, sj, slab, L)["u11"][0]
            else:
                sign = -1.0 if si.face == "top" else 1.0
                G[i, j] = sign * _d(lambda h: _at(si.x1 + h, y, sj, slab, L)["u21"])[0]
            G[i, j] *= per_moment
    err = np.max(np.abs(G - G.T)) / np.max(np.abs(G))
    assert err < 1e-8, f"dipole/quadrupole reciprocity violated by {err:.2e}:\n{G}"


# ---------------------------------------------------------------- symmetries


@pytest.mark.parametrize("slab, L, face, kind", CASES, ids=IDS)
def test_mirror_about_the_source(slab, L, face, kind):
    # Mirror-symmetric sources: u1 odd, u2 even in X1 - s (exact mode by mode: round-off).
    s = 0.25
    x, X2 = np.array([0.4, 0.77, 0.15]), np.array([-0.3, -0.9, -0.55])
    a = _at(s + x, X2, Source(s, face, kind), slab, L)
    b = _at(s - x, X2, Source(s, face, kind), slab, L)
    scale = np.max(np.abs(a.u))
    assert np.max(np.abs(a["u1"] + b["u1"])) / scale < 1e-13
    assert np.max(np.abs(a["u2"] - b["u2"])) / scale < 1e-13


@pytest.mark.parametrize("kind", ["dipole", "quadrupole"])
def test_top_bottom_mirror_of_free_slab(kind):
    # A free-free slab is symmetric about X2 = -1/2: the bottom source's field is the mirror
    # image (u1 even, u2 odd under X2 -> -1 - X2) of the top source's field.
    X1, X2 = np.array([0.2, 0.6, 0.9]), np.array([-0.1, -0.45, -0.8])
    t = _at(X1, X2, Source(0.0, "top", kind), Slab("free"), 2.0)
    b = _at(X1, -1.0 - X2, Source(0.0, "bottom", kind), Slab("free"), 2.0)
    scale = np.max(np.abs(t.u))
    for name, sign in [("u1", 1), ("u2", -1), ("u11", 1), ("u12", -1), ("u22", 1), ("q", 1), ("u1111", 1)]:
        err = np.max(np.abs(t[name] - sign * b[name])) / max(scale, float(np.max(np.abs(t[name]))))
        assert err < 1e-12, f"{name}: mirror mismatch {err:.2e}"


@pytest.mark.parametrize("slab, L, face, kind", CASES[:5], ids=IDS[:5])
def test_translation(slab, L, face, kind):
    # A source at X1 = s gives the translate of the field of the source at 0 (exact).
    s = 0.61
    X1, X2 = np.array([0.1, -0.5, 1.4]), np.array([-0.2, -0.6, -0.95])
    a = _at(X1 + s, X2, Source(s, face, kind), slab, L)
    b = _at(X1, X2, Source(0.0, face, kind), slab, L)
    for name in layer.COMPONENTS:
        assert np.max(np.abs(a[name] - b[name])) < 1e-12 * np.max(np.abs(b[name])) + 1e-14


def test_superposition_and_amplitude():
    X = np.array([[0.3, -0.2], [-0.4, -0.7]])
    slab = Slab("sliding")
    s1, s2 = Source(0.0, amplitude=-1.17), Source(0.9, kind="quadrupole", amplitude=1.21)
    f = field(X, [s1, s2], slab, EPS, 2.5)
    g1 = source_field(X, Source(0.0), slab, EPS, 2.5)
    g2 = source_field(X, Source(0.9, kind="quadrupole"), slab, EPS, 2.5)
    # linearity in the amplitudes: round-off
    assert np.max(np.abs(f.u - (-1.17 * g1.u + 1.21 * g2.u))) < 1e-14


# ---------------------------------------------------------------- singular and regular parts


@pytest.mark.parametrize("kind, deg", [("dipole", 1), ("quadrupole", 2)])
def test_singular_normalisation(kind, deg):
    # amplitude 1 means u(0, -r) ~ (0, r**-deg) as r -> 0; the rest is the bounded regular
    # part, so r**deg u2 - 1 = O(r**deg) and u1(0, -r) = 0 by symmetry.
    slab = Slab("sliding")
    for r in [1e-2, 1e-3, 1e-4]:
        f = _at(0.0, -r, Source(0.0, "top", kind), slab, 2.0)
        assert abs(f["u1"][0]) < 1e-12 * r**-deg
        assert abs(f["u2"][0] * r**deg - 1.0) < 2.0 * r**deg, (r, f["u2"][0] * r**deg)


@pytest.mark.parametrize("slab, L, face, kind", CASES, ids=IDS)
def test_regular_part_is_smooth_and_matches_regular_at_source(slab, L, face, kind):
    # singular=False removes only the source's own isolated half-space field: what remains is
    # smooth, so it tends to regular_at_source linearly in the distance d (slope bounded).
    src = Source(0.0, face, kind)
    y0, inward = slab.face_X2(face), (-1.0 if face == "top" else 1.0)
    reg = regular_at_source(src, slab, EPS, L)
    errs = []
    for d in [1e-2, 1e-3, 1e-4, 1e-6]:
        f = _at(0.3 * d, y0 + inward * d, src, slab, L, singular=False)
        errs.append(max(abs(f[n][0] - reg[n]) for n in reg))
    slope = errs[-2] / 1e-4  # a leftover singular part would make the errors grow instead
    assert errs[-1] < 2.0 * slope * 1e-6 + 1e-11, f"not O(d): {errs}"
    assert errs[1] / errs[0] < 0.15 and errs[2] / errs[1] < 0.15, errs


def test_regular_strain_of_stacked_layers_and_modulus_scaling():
    # two identical layers of thickness 1/2 are one layer; a uniform modulus 2 leaves the
    # displacement per amplitude unchanged and doubles q (pressure in units of the top modulus).
    one, two = Slab("sliding"), Slab("sliding", layers=(Layer(0.5), Layer(0.5)))
    a, b = regular_surface_strain(one, EPS, 2.0), regular_surface_strain(two, EPS, 2.0)
    assert abs(a - b) < 1e-12, (a, b)
    X = np.array([[0.3, 0.8], [-0.2, -0.9]])
    for face in ["top", "bottom"]:
        f = source_field(X, Source(0.0, face), Slab("free"), EPS, 2.0)
        g = source_field(X, Source(0.0, face), Slab("free", layers=(Layer(1.0, 2.0),)), EPS, 2.0)
        assert np.max(np.abs(f.u - g.u)) < 1e-12 and np.max(np.abs(2 * f["q"] - g["q"])) < 1e-11


@pytest.mark.parametrize("slab, L, face, kind", [
    (Slab("sliding"), 2.5, "top", "dipole"), (Slab("sliding"), None, "top", "quadrupole"),
    (Slab("free"), 2.0, "top", "quadrupole"), (Slab("free"), 2.0, "bottom", "dipole"),
    (Slab("free"), 2.0, "bottom", "quadrupole")])
def test_two_stacked_layers_equal_one(slab, L, face, kind):
    # Same material in two layers (thickness 1/2 each): the interface conditions are continuity,
    # so the fields must agree everywhere, including points in the layer away from the source.
    two = Slab(slab.bottom, slab.top, (Layer(0.5), Layer(0.5)))
    X1 = np.array([0.3, 0.7, 1.0, 0.2, 0.45])
    X2 = np.array([-0.2, -0.7, -0.5, -1.0, -0.05])
    a, b = _at(X1, X2, Source(0.0, face, kind), slab, L), _at(X1, X2, Source(0.0, face, kind),
                                                             two, L)
    for name in layer.COMPONENTS:
        err = np.max(np.abs(a[name] - b[name])) / np.max(np.abs(a[name]))
        # near the loaded face (X2 = -1, 0.2 from a bottom source) the field is a difference of
        # O(1e2) terms and u111 ~ r**-4: allow 1e-9 relative
        assert err < 1e-9, f"{name}: one layer vs two differ by {err:.2e}"


def test_stiff_substrate_approaches_bonded_film():
    # A film of thickness 1/2 on a substrate 1e6 times stiffer behaves like the bonded film:
    # the substrate's compliance is O(1/modulus).
    film = Slab("bonded", layers=(Layer(0.5),))
    stack = Slab("bonded", layers=(Layer(0.5), Layer(0.5, 1e6)))
    a, b = regular_surface_strain(film, EPS, 1.5), regular_surface_strain(stack, EPS, 1.5)
    assert abs(a - b) < 1e-5 * abs(a), (a, b)


# ---------------------------------------------------------------- limits


def test_isolated_halfspace_part_matches_halfspace_module():
    hs = pytest.importorskip("outer.halfspace")
    # source_field(singular) - source_field(regular) in the isolated case is exactly the
    # closed-form half-space field; it must equal the independent homogeneous solutions.
    X = np.array([[0.3, 0.0, -0.7, 1.2, 0.05], [-0.5, -1.0, -0.9, -0.3, -0.02]])
    for kind, degree in [("dipole", -1), ("quadrupole", -2)]:
        src, slab = Source(0.0, "top", kind), Slab("sliding")
        f = source_field(X, src, slab, EPS, None)
        g = source_field(X, src, slab, EPS, None, singular=False)
        ref = hs.homogeneous_solution(degree, X, EPS)
        scale = np.max(np.abs(ref.grad))
        assert np.max(np.abs((f.u - g.u) - ref.u)) < 1e-13 * scale
        assert np.max(np.abs((f.grad - g.grad) - ref.grad)) < 1e-13 * scale
        assert np.max(np.abs((f["q"] - g["q"]) - ref.q)) < 1e-13 * scale
    # moments, same conventions in both modules (dipole t1 = -P delta', quadrupole
    # t2 = -Q delta''): two derivations (modal integral here, closed form there)
    assert abs(moment_per_amplitude(EPS) - hs.dipole_moment_per_amplitude(EPS)) < 1e-13
    assert abs(moment_per_amplitude(EPS, "quadrupole")
               - hs.quadrupole_moment_per_amplitude(EPS)) < 1e-13


@pytest.mark.parametrize("kind, degree", [("dipole", -1), ("quadrupole", -2)])
def test_thick_layer_approaches_halfspace(kind, degree):
    # A slab of thickness H seen at unit depth is a half-space plus corrections: the dipole's
    # strain correction (regular strain of order 1/H**2) and the quadrupole's (1/H**3).
    hs = pytest.importorskip("outer.halfspace")
    X = np.array([[0.3, 0.0, -0.7, 1.2], [-0.5, -1.0, -0.9, -0.3]])
    ref = hs.homogeneous_solution(degree, X, EPS)
    Hs = np.array([10.0, 20.0, 40.0])
    errs = []
    for H in Hs:
        f = source_field(X, Source(0.0, "top", kind), Slab("sliding", layers=(Layer(H),)),
                         EPS, None)
        errs.append(np.max(np.abs(f.grad - ref.grad)))
    rate = np.polyfit(np.log(Hs), np.log(errs), 1)[0]
    expected = -2.0 if kind == "dipole" else -3.0
    assert abs(rate - expected) < 0.15, f"thick-layer rate {rate:.3f}, errors {errs}"


def test_sliding_periodic_to_isolated_has_the_membrane_1_over_L_term():
    # An isolated dipole of moment P lengthens a sliding slab by P / E (membrane stiffness of
    # the prestressed slab: dS11 = (1 + 3 lam**-4) e for a uniform increment e with free top).
    # With the mean strain held fixed the periodic cell compensates by -P / (E L):
    # (u11_reg(L) - u11_reg(inf)) L -> -P / (1 + 3 lam**-4), the remainder exponentially small.
    slab = Slab("sliding")
    r_inf = regular_surface_strain(slab, EPS, None)
    limit = -moment_per_amplitude(EPS) / (1 + 3 * LAM**-4)
    for L in [20.0, 40.0, 80.0]:
        got = (regular_surface_strain(slab, EPS, L) - r_inf) * L
        assert abs(got - limit) < 1e-8, (L, got, limit)


def test_bonded_periodic_to_isolated_is_exponential():
    # A bonded slab holds its length: the images' influence decays exponentially in L.
    slab = Slab("bonded")
    r_inf = regular_surface_strain(slab, EPS, None)
    d = [abs(regular_surface_strain(slab, EPS, L) - r_inf) for L in (10.0, 20.0, 80.0)]
    assert d[1] < 0.1 * d[0] and d[2] < 1e-11, d


def test_isolated_quadrature_converges(monkeypatch):
    # Reference: adaptive quadrature (scipy.quad) of the same modal remainder. The remainder
    # is smooth and decays like exp(-2 k), so the built-in Gauss-Legendre panels must match.
    slab, src = Slab("sliding"), Source(0.0, "top", "dipole")
    X = np.array([[0.0, 0.4, 1.7], [0.0, -0.3, -0.6]])
    base = source_field(X, src, slab, EPS, None, singular=False)
    reg = regular_at_source(src, slab, EPS, None)

    def fine(L, H, xmax=0.0):
        # 40 Gauss-Legendre panels of 32 points on a geometric-then-uniform grid to k = 80
        edges = np.concatenate([[0.0], np.geomspace(1e-5, 1.0, 20), np.linspace(1.0, 80.0, 41)[1:]])
        x, w = np.polynomial.legendre.leggauss(32)
        k = np.concatenate([0.5 * (b - a) * x + 0.5 * (a + b) for a, b in zip(edges[:-1], edges[1:])])
        wk = np.concatenate([0.5 * (b - a) * w / np.pi for a, b in zip(edges[:-1], edges[1:])])
        return k, wk

    monkeypatch.setattr(layer, "_quadrature", fine)
    ref = source_field(X, src, slab, EPS, None, singular=False)
    ref_reg = regular_at_source(src, slab, EPS, None)
    for name in layer.COMPONENTS:
        # u1,111 carries k**4, which amplifies the round-off of the modal remainder (the
        # k <= 80 reference drifts by ~1e-8 between cutoffs 25 and 120; measured differences
        # up to 7.8e-10 on values ~1): 1e-8 relative to the largest value; the others 1e-11
        scale = max(1.0, float(np.max(np.abs(ref[name])))) if name == "u1111" else 1.0
        tol = 1e-8 * scale if name == "u1111" else 1e-11
        assert np.max(np.abs(base[name] - ref[name])) < tol, name
        assert abs(reg[name] - ref_reg[name]) < tol, name
    # and scipy.quad of the modal integrand of u11 at the source point, per unit moment
    lam = LAM

    def integrand(k):
        c = layer._modal_difference(np.array([k]), lam, slab, "top", "dipole")[0]
        m = layer.basis_exponents(np.array(k), lam)
        comp = layer.component_factors(k, m, lam)["u11"]
        ph = np.exp(m * (0.0 - np.array([0.0, 0.0, -1.0, -1.0])))
        return float(np.sum(c * comp * ph)) / np.pi

    # beyond k ~ 20 the remainder (~exp(-2k)) is below the round-off of the subtraction
    val = quad(integrand, 0, 20, limit=100, epsabs=1e-12, epsrel=1e-11)[0]
    # isolated: the half-space part contributes nothing to the regular part at the source
    assert abs(val * moment_per_amplitude(EPS) - reg["u11"]) < 1e-10, (val, reg["u11"])


def test_isolated_far_field_membrane_and_decay():
    # Far from an isolated dipole the sliding slab is a membrane: u1 -> +-Delta/2 with the
    # length change Delta = P / (1 + 3 lam**-4) (same stiffness as in the 1/L test), at every
    # depth; a bonded slab holds its length and its field decays exponentially. Points at
    # |X1| = 30, 50 also test the isolated quadrature where k |X1| oscillates fast.
    half = moment_per_amplitude(EPS) / (1 + 3 * LAM**-4) / 2
    X1 = np.array([30.0, -30.0, 50.0, 50.0])
    X2 = np.array([0.0, -0.5, -1.0, -0.3])
    f = _at(X1, X2, Source(0.0), Slab("sliding"), None)
    assert np.max(np.abs(f["u1"] - np.sign(X1) * half)) < 1e-12, (f["u1"], half)
    assert np.max(np.abs(f["u11"])) < 1e-12
    g = _at(X1, X2, Source(0.0), Slab("bonded"), None)
    # measured decay ~exp(-0.35 |X1|): 5e-6 at 30, 5e-9 at 50 (a leftover 1/k mode would not)
    assert np.max(np.abs(g.u[:, :2])) < 1e-4 and np.max(np.abs(g.u[:, 3])) < 1e-2 * np.max(
        np.abs(g.u[:, 0])), g.u

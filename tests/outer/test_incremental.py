"""Incremental operators against the nonlinear nominal stress and their own sympy derivation."""

import numpy as np
import pytest
import sympy as sp

from outer.errors import ParameterError
from outer.incremental import (
    cofactor,
    constraint,
    derive_incremental_operators,
    face_traction,
    incremental_moduli,
    incremental_stress,
    nominal_stress,
)
from outer.prestress import HomogeneousState

EPS = [0.2, 0.354, 0.45]


def _random_increment(shape=(7,), seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(2, 2) + shape), rng.normal(size=shape)


@pytest.mark.parametrize("eps", EPS)
def test_matches_symbolic_derivation(eps):
    # Same algebra by two routes (sympy linearisation vs hand-written numpy): round-off only.
    d = derive_incremental_operators()
    G, q = _random_increment()
    subs_fn = sp.lambdify([d["lam"], *d["grad"], d["q"]], d["dS"], "numpy")
    ref = np.array(subs_fn(1 - eps, G[0, 0], G[0, 1], G[1, 0], G[1, 1], q), dtype=float)
    assert np.max(abs(incremental_stress(G, q, eps) - ref)) < 1e-13


@pytest.mark.parametrize("eps", EPS)
def test_central_difference_of_nonlinear_stress(eps):
    # S(F, p) = F - p cof F is quadratic in (F, p) jointly (cof is linear in 2D), so the central
    # difference is exact up to round-off ~ 1e-16 / h; the forward difference is off by exactly
    # -h q cof(G), the only second-order term: checking both pins the linearisation completely.
    st = HomogeneousState(eps)
    G, q = _random_increment()
    A = st.A[:, :, None]
    h = 1e-3
    plus = nominal_stress(A + h * G, st.p0 + h * q)
    minus = nominal_stress(A - h * G, st.p0 - h * q)
    base = nominal_stress(A + 0 * G, st.p0 + 0 * q)
    dS = incremental_stress(G, q, eps)
    assert np.max(abs((plus - minus) / (2 * h) - dS)) < 1e-10
    forward_error = (plus - base) / h - dS
    assert np.max(abs(forward_error - (-h * q * cofactor(G)))) < 1e-10
    assert np.max(abs(forward_error)) > 1e-4  # the h-term is really there (test can fail)


@pytest.mark.parametrize("eps", EPS)
def test_constraint_is_derivative_of_det(eps):
    # det(A + hG) = 1 + h cofA:G + h^2 det G: central differences exact to round-off.
    st = HomogeneousState(eps)
    G, _ = _random_increment()
    h = 1e-3

    def det(F):
        return F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]

    A = st.A[:, :, None]
    fd = (det(A + h * G) - det(A - h * G)) / (2 * h)
    assert np.max(abs(fd - constraint(G, eps))) < 1e-11


@pytest.mark.parametrize("eps", EPS)
def test_moduli_tensor_and_major_symmetry(eps):
    # C : G - q cofA must reproduce dS; C_ijkl = C_klij is what makes Betti reciprocity hold.
    C = incremental_moduli(eps)
    G, q = _random_increment()
    cofA = HomogeneousState(eps).cofA
    dS = np.einsum("ijkl,kl...->ij...", C, G) - q * cofA[:, :, None]
    assert np.max(abs(dS - incremental_stress(G, q, eps))) < 1e-13
    assert np.max(abs(C - C.transpose(2, 3, 0, 1))) == 0.0
    sym = derive_incremental_operators()
    Cs = np.array(sp.lambdify(sym["lam"], sym["moduli"])(1 - eps), dtype=float)
    assert np.max(abs(Cs - C)) < 1e-14


@pytest.mark.parametrize("eps", EPS)
def test_homogeneous_state_traction_free(eps):
    # S(A, p0) e2 = 0 exactly (p0 = lam^-2), and the increment of the homogeneous path
    # u = (lam^2 X1, -X2), q = -2/lam is an admissible, traction-free increment.
    st = HomogeneousState(eps)
    S0 = nominal_stress(st.A, st.p0)
    assert np.max(abs(S0[:, 1])) < 1e-15
    assert abs(S0[0, 0]) > 0.1  # the lateral stress is compressive and not zero
    G = np.diag([st.lam**2, -1.0])
    assert abs(constraint(G, eps)) < 1e-15
    assert np.max(abs(face_traction(G, -2 / st.lam, eps, [0.0, 1.0]))) < 1e-14
    sym = derive_incremental_operators()
    assert sym["base_traction_e2"] == sp.zeros(2, 1)
    assert sp.simplify(sym["cofA"] - sp.diag(1 / sym["lam"], sym["lam"])) == sp.zeros(2, 2)


@pytest.mark.parametrize("eps", EPS)
def test_superposed_rotation(eps):
    # A rigid rotation of the prestressed state, x = (I + t W) A X, has dS = W S(A, p0) exactly:
    # an objectivity check of the incremental moduli including the prestress.
    st = HomogeneousState(eps)
    W = np.array([[0.0, -1.0], [1.0, 0.0]])
    G = W @ st.A
    dS = incremental_stress(G, 0.0, eps)
    assert np.max(abs(dS - W @ nominal_stress(st.A, st.p0))) < 1e-14


def test_face_traction_broadcasts_normals():
    # A field of normals (2, n) and a single normal (2,) give the same dS.n: round-off only.
    G, q = _random_increment((5,))
    n = np.array([0.6, -0.8])
    t1 = face_traction(G, q, 0.3, n)
    t2 = face_traction(G, q, 0.3, np.repeat(n[:, None], 5, axis=1))
    assert t1.shape == (2, 5)
    assert np.max(abs(t1 - t2)) == 0.0
    dS = incremental_stress(G, q, 0.3)
    assert np.max(abs(t1 - (dS[:, 0] * n[0] + dS[:, 1] * n[1]))) < 1e-15


@pytest.mark.parametrize("bad", [0.0, -0.1, 1.0, float("nan")])
def test_rejects_bad_strain(bad):
    with pytest.raises(ParameterError, match="eps"):
        incremental_stress(np.zeros((2, 2)), 0.0, bad)

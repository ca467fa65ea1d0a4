"""Closed-form lattice sums (:mod:`outer.lattice`) against direct mode sums, real-space image
sums of the isolated source, adaptive quadrature and high-precision polylogarithms."""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad

from outer.lattice import (
    ZETA_NEG,
    lattice_sum,
    lattice_sum_regular,
    polylog_neg,
    regular_lattice_sum,
)

L = 2.3
X = np.array([0.3, -0.7, 1.1, 0.05])
D = np.array([0.05, 0.2, 0.6, 0.01])  # depth mu*d > 0
PT = [(p, trig) for p in range(5) for trig in ("sin", "cos")]


def _direct(p, trig, x, d, L, n_max):
    n = np.arange(1, n_max + 1)
    k = 2 * np.pi * n / L
    tr = np.sin if trig == "sin" else np.cos
    return np.array([(2 / L) * np.sum(k**p * np.exp(-k * di) * tr(k * xi))
                     for xi, di in zip(x, d)])


@pytest.mark.parametrize("p, trig", PT)
def test_periodic_closed_form_equals_mode_sum(p, trig):
    # The modes decay like exp(-k d); 40000 of them reach exp(-2 pi 4e4 * 0.01 / 2.3) ~ 1e-475.
    direct = _direct(p, trig, X, D, L, 40000)
    cf = lattice_sum(p, trig, X, D, L)
    scale = np.max(np.abs(cf))
    assert np.max(np.abs(direct - cf)) < 1e-13 * scale * 10**p, (direct, cf)


@pytest.mark.parametrize("p, trig", PT)
def test_isolated_closed_form_equals_integral(p, trig):
    # (1/pi) int_0^inf k**p exp(-k d) trig(k x) dk = (p!/pi) {Im, Re} (i/(x + i d))**(p+1)
    tr = np.sin if trig == "sin" else np.cos
    for x, d in [(0.3, 0.5), (-0.7, 0.2), (1.1, 1.3)]:
        # the integrand is below 1e-17 beyond k = 60 / d
        val = quad(lambda k: k**p * np.exp(-k * d) * tr(k * x) / np.pi, 0, 60 / d,
                   epsabs=1e-12, epsrel=1e-11, limit=400)[0]
        cf = float(lattice_sum(p, trig, x, d, None))
        assert abs(val - cf) < 1e-10 * max(1.0, abs(cf)), (x, d, val, cf)


def _images(p, trig, x, d, L, N):
    m = np.arange(-N, N + 1)
    return np.array([np.sum(lattice_sum(p, trig, xi - m * L, di, None)) for xi, di in zip(x, d)])


@pytest.mark.parametrize("p, trig", [pt for pt in PT if pt[0] >= 1])
def test_periodic_equals_image_sum_absolutely_convergent(p, trig):
    # For p >= 1 the isolated field decays like |x|**-(p+1): the symmetric image sum converges
    # absolutely, its tail beyond N is O(N**-p) (and for odd tails O(N**-(p+1))). The zero mode
    # k = 0 carries no weight (k**p = 0), so the image sum is the zero-mean periodic sum.
    cf = lattice_sum(p, trig, X, D, L)
    errs = [np.max(np.abs(_images(p, trig, X, D, L, N) - cf)) for N in (1000, 4000)]
    # tail bound 2 (p!/pi) sum_{m>N} (m L - 3)**-(p+1), plus round-off of the big central terms
    roundoff = 1e-14 * np.max(np.abs(cf))
    bound = 2 * math.factorial(p) / np.pi * 4.0 / (p * (1000 * L) ** p) + roundoff
    assert errs[0] < bound, (errs, bound)
    assert errs[1] < errs[0] / 3.9 or errs[1] < roundoff, f"tail does not shrink: {errs}"


def test_image_sums_conditionally_convergent_p0():
    # p = 0: sin images ~ 1/(pi (x - mL)); pairs m, -m sum to 2x/(pi (x**2 - m**2 L**2)), so the
    # symmetric partial sum misses ~ -2x / (pi L**2 N). cos images are Poisson kernels of unit
    # mass: their sum is the periodic zero-mean sum plus the k = 0 mode 1/L, tail ~ 2d/(pi L**2 N).
    N = 20000
    sin = _images(0, "sin", X, D, L, N) - 2 * X / (np.pi * L**2 * (N + 0.5))
    cos = _images(0, "cos", X, D, L, N) + 2 * D / (np.pi * L**2 * (N + 0.5))
    assert np.max(np.abs(sin - lattice_sum(0, "sin", X, D, L))) < 1e-9
    assert np.max(np.abs(cos - (lattice_sum(0, "cos", X, D, L) + 1 / L))) < 1e-9


@pytest.mark.parametrize("p", range(5))
def test_polylog_closed_forms(p):
    # against mpmath's polylog (30 digits; the direct float sum loses ~1e-8 at p = 4, |w| = 0.95)
    w = np.array([0.3, -0.8 + 0.1j, 0.6 * np.exp(2.5j), 0.95j])
    with mp.workdps(30):
        exact = np.array([complex(mp.polylog(-p, mp.mpc(wi.real, wi.imag))) for wi in w])
    assert np.max(np.abs(polylog_neg(p, w) - exact)) < 1e-12 * np.max(np.abs(exact))
    with pytest.raises(ValueError):
        polylog_neg(5, w)


def test_zeta_values():
    # zeta(-p) = -B_{p+1}/(p+1): -1/2, -1/12, 0, 1/120, 0
    for p, z in enumerate(ZETA_NEG):
        assert abs(z - float(mp.zeta(-p))) < 1e-16


@pytest.mark.parametrize("p, trig", PT)
def test_regular_sum_is_the_limit_at_the_source(p, trig):
    # periodic - isolated is analytic at the source: it tends to regular_lattice_sum like O(h)
    # (the next Taylor term zeta(-p-1) t); evaluated stably by lattice_sum_regular.
    reg = regular_lattice_sum(p, trig, L)
    errs = []
    for h in [1e-2, 1e-3, 1e-4, 1e-5]:
        errs.append(abs(float(lattice_sum_regular(p, trig, 0.3 * h, h, L)) - reg))
    c1 = (2 / L) * (2 * np.pi / L) ** (p + 1) * max(abs(float(mp.zeta(-p - 1))), 1e-3)
    for e, h in zip(errs, [1e-2, 1e-3, 1e-4, 1e-5]):
        assert e < 3 * c1 * h + 1e-15, (errs, c1)
    if trig == "sin":
        assert reg == 0.0  # odd about the source
    # the naive difference agrees where it is accurate: at |zeta| ~ 0.1 it loses about
    # (p + 1) * 2 digits (isolated ~ 1e4 for p = 3, and 1 - w ~ 0.3 in the polylog)
    naive = float(lattice_sum(p, trig, 0.03, 0.1, L) - lattice_sum(p, trig, 0.03, 0.1, None))
    assert abs(naive - float(lattice_sum_regular(p, trig, 0.03, 0.1, L))) < 1e-9


@pytest.mark.parametrize("p, trig", PT)
def test_regular_sum_against_mpmath(p, trig):
    # 40-digit polylog minus the isolated source, near the source (series branch) and away
    # from it (direct branch), including points near the next image x ~ L.
    mp.mp.dps = 40
    for x, d in [(3e-5, 1e-4), (0.01, 0.02), (0.3, 0.2), (0.5, 0.1), (0.7, 0.01), (2.0, 0.3)]:
        z = mp.mpf(x) + 1j * mp.mpf(d)
        w = mp.exp(2j * mp.pi * z / L)
        ex = (2 / mp.mpf(L)) * (2 * mp.pi / L) ** p * mp.polylog(-p, w) \
            - mp.factorial(p) / mp.pi * (1j / z) ** (p + 1)
        ex = float(ex.imag if trig == "sin" else ex.real)
        got = float(lattice_sum_regular(p, trig, x, d, L))
        assert abs(got - ex) < 1e-13 * max(1.0, abs(ex)), (x, d, got, ex)
    assert float(lattice_sum_regular(p, trig, 0.3, 0.2, None)) == 0.0  # isolated: nothing left
    assert regular_lattice_sum(p, trig, None) == 0.0

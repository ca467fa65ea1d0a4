"""The quadrupole extraction (inner.sulcus.quadrupole): the annulus extrapolation recovers b from
b + C/rho + D/rho^2, and the reciprocity post-processing is exact on interpolated fields."""

import numpy as np
import pytest

from inner.sulcus.multipole import reciprocity_coefficients
from inner.sulcus.quadrupole import dipole_state, extrapolate_quadrupole, quadrupole_by_annulus
from inner.sulcus.domain import SulcusDomain
from outer.fe.mesh import QuarterDiscSpec


@pytest.fixture(scope="module")
def dom():
    return SulcusDomain(QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=6, aspect=1.5))


def test_extrapolation_recovers_b_from_the_nonlinear_drift():
    # reason: on rows following the model exactly every fit with the D term returns b, and
    # those without it are biased by D/rho^2 only; the median over fit choices is within 0.01
    # of b for a drift of the measured size (C ~ 3, D ~ -3) and the fit range is below 0.05
    rho = np.array([3.0, 4, 6, 8, 12, 16, 24, 32, 48, 64])
    rows = [{"rho": r, "b_corrected": -0.38 + 3.0 / r - 3.0 / r**2} for r in rho]
    ex = extrapolate_quadrupole(rows)
    assert ex["b"] == pytest.approx(-0.38, abs=0.01)
    assert ex["b_fit_range"] < 0.05
    assert all(abs(f["b"] + 0.38) < 1e-10 for f in ex["fits"] if f["model"] == "C+D")


def test_extrapolation_refuses_too_few_annuli():
    # reason: a small domain leaves too few annuli for any fit: a clear error, not a number
    with pytest.raises(ValueError, match="too few annuli"):
        extrapolate_quadrupole([{"rho": 4.0, "b_corrected": 0.1}, {"rho": 6.0, "b_corrected": 0.0}])


def test_reciprocity_is_exact_on_interpolated_multipoles(dom):
    # reason: on the exact dipole field interpolated onto the mesh (no solve) the dipole
    # integral must return 1 and the quadrupole integral leak < 0.05 per unit a for annuli up
    # to rho = 16 (measured on this n_theta = 6 mesh: up to 0.026; it is what
    # quadrupole_by_annulus subtracts, against a nonlinear drift of ~0.4 in b); the
    # leak-corrected b of a pure dipole then vanishes up to (a - 1) x leak, < 1e-3 of a
    h, eps = 1e-3, 0.3525
    st = dipole_state(dom, h, eps)
    for rho in (4.0, 8.0, 16.0):
        rc = reciprocity_coefficients(dom, st, rho, 4 * rho)
        assert rc["a"] / 1e-5 == pytest.approx(1.0, abs=2e-3)
        assert abs(rc["b"] / 1e-5) < 0.05
    rows = quadrupole_by_annulus(dom, st, depth_ratio=1.0, radii=(4.0, 8.0, 16.0))
    assert max(abs(r["b_corrected"]) for r in rows) < 1e-3 * 1e-5

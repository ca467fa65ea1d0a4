"""Brent's bounded minimisation (outer.minimize) against scipy's, point for point."""

import math

import pytest

from outer.errors import ConvergenceError
from outer.minimize import minimize_bounded

FUNCTIONS = {
    "parabola": lambda x: (x - 1.3) ** 2,
    "cosine": lambda x: math.cos(x) + 0.1 * x,
    "cusp": lambda x: abs(x - 0.7) ** 1.5,
    "quartic": lambda x: x**4 - 3 * x**2 + x,
    "exp": lambda x: math.exp(x) - 2 * x,
    "sinc": lambda x: -math.sin(3 * x) / x,
}


@pytest.mark.parametrize("name", sorted(FUNCTIONS))
@pytest.mark.parametrize("bounds", [(0.1, 2.0), (0.1, 3.0), (0.5, 0.9), (1.0, 5.0)])
@pytest.mark.parametrize("xatol", [1e-5, 1e-6, 1e-10])
def test_the_same_points_as_scipy(name, bounds, xatol):
    # reason: select_wavelength's L* must be unchanged to the last bit by the replacement of
    # scipy.optimize.minimize_scalar(method="bounded") (whose import costs 0.4-0.5 s): the same
    # minimiser and the same number of evaluations, exactly
    from scipy.optimize import minimize_scalar

    f = FUNCTIONS[name]
    ref = minimize_scalar(f, bounds=bounds, method="bounded", options={"xatol": xatol, "maxiter": 500})
    x, fx, n = minimize_bounded(f, *bounds, xatol=xatol, maxiter=500)
    assert (x, fx, n) == (ref.x, ref.fun, ref.nfev)


def test_an_iteration_that_does_not_converge_raises_with_its_history():
    # reason: bounded iterations raise with their history (3 evaluations cannot reach 1e-12)
    with pytest.raises(ConvergenceError) as e:
        minimize_bounded(math.cos, 0.0, 6.0, xatol=1e-12, maxiter=3)
    assert len(e.value.history) == 3 and e.value.history[0] == 6.0

"""The next-order coefficients of creases in a film on a substrate (sulcasym.theory.next_order.next_order
with a Substrate as the support)."""

import pytest

from outer.errors import ParameterError
from outer.substrate import Substrate
from sulcasym.theory.next_order import next_order
from sulcasym.theory import alpha


def test_stiff_substrate_tends_to_bonded_slab():
    # R -> infinity with finite D: the substrate is a rigid base under the film. At R = 1e4 the
    # substrate's compliance enters at relative order 1/R = 1e-4 (measured: alpha 6e-5, kappa 8e-5
    # relative), so 1e-3 separates the limit from a wrong coefficient.
    film = next_order(2.0, Substrate(1e4, 3.0))
    slab = next_order(2.0, "bonded")
    for name in ("alpha", "kappa", "kappa_energy_route", "surface_shift", "quadrupole_strain"):
        assert getattr(film, name) == pytest.approx(getattr(slab, name), rel=1e-3), name


def test_next_order_alpha_is_the_leading_order_alpha():
    # the same bifurcation system as alpha(): equal to round-off (1e-10)
    sub = Substrate(5.0, 3.0)
    assert next_order(2.0, sub).alpha == pytest.approx(alpha(2.0, sub).alpha, rel=1e-10)


def test_wrinkled_period_is_refused():
    # R = 0.1 on a half-space wrinkles at 0.105 < eps_c for periods beyond ~3 (docs/substrate.md)
    with pytest.raises(ParameterError, match="wrinkles"):
        next_order(10.0, Substrate(0.1, None))

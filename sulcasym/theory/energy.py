"""Energy of a sulcus pattern near threshold, and the reduced energy ``Delta E~(L)``.

Scaling: energies per unit out-of-plane length in units of ``mu H**2`` (shear modulus times
squared reference thickness); ``Delta E~ = lim E / (L delta**2)``.

Notes
-----
Sulcus ``j`` of depth ``h_j`` is, to the outer region, a surface force dipole of moment ``P_j =
m a h_j**2``, where ``m`` is the moment per unit field amplitude
(:func:`outer.layer.moment_per_amplitude`) and ``a`` the inner dipole strength. The core energy
of a scale-free sulcus at ``eps_c`` cancels (paper Eq. inner_energy), so the energy per period
relative to the flat slab at the same strain is the outer energy of the dipoles: their work
against the uniform increment (surface strain ``-delta``) and their mutual interaction through
the regular fields::

    E = sum_i P_i delta - 1/2 sum_ij P_i G_ij P_j,     G_ij = M_ij / m,

with ``M`` the surface-strain interaction matrix of unit-amplitude dipoles (symmetric by
reciprocity). Then ``dE/d(h_i**2) = -m a (residual strain at i)``: the stationary points of
``E`` in the ``h_i**2`` are exactly the solutions of the bifurcation equations, and there
``E = 1/2 m a delta sum_i h_i**2 = 1/2 m a delta**2 sum_i alpha_i``, so::

    Delta E~(L) = m a sum_i alpha_i / (2 L).

``a`` cancels (``alpha ~ 1/a``); ``Delta E~ < 0`` for a supercritical pattern (``alpha > 0``,
contractile dipoles ``m a < 0``), ``> 0`` (an energy barrier) for a subcritical one.

A second route to the same number, which does not model the sulcus as a load: along an
equilibrium branch with displacement control, ``d(Delta E)/d eps`` is the change of the work
of the end forces, and by Betti's theorem (between the dipole field and the uniform increment)
the end-force change caused by a dipole of moment ``P`` is such that ``d(Delta E)/d eps =
sum_i P_i``. Integrating along ``h_i**2 = alpha_i delta`` from ``eps_c`` (where ``Delta E = 0``,
Eq. inner_energy) gives ``Delta E = 1/2 m a delta**2 sum alpha_i`` again. The moment ``m`` per
unit amplitude is the Betti moment (checked against the half-space field in
``tests/outer/test_halfspace.py``).
"""

from __future__ import annotations

import numpy as np

from outer.errors import ParameterError
from outer.layer import moment_per_amplitude

from .bifurcation import BifurcationSystem

__all__ = ["pattern_energy", "energy_gradient", "reduced_energy_of", "refuse_sign_change"]


def pattern_energy(system: BifurcationSystem, h2, delta: float) -> float:
    """Outer energy per period of dipoles of depths ``h2`` at ``delta`` (see module notes)."""
    c = system.constants
    m = moment_per_amplitude(c.eps_c)
    P = m * c.a * np.asarray(h2, dtype=float)
    G = system.M / m
    return float(np.sum(P) * delta - 0.5 * P @ G @ P)


def energy_gradient(system: BifurcationSystem, h2, delta: float) -> np.ndarray:
    """``dE / d(h_i**2)`` in closed form: ``-m a`` times the residual strain."""
    m = moment_per_amplitude(system.constants.eps_c)
    return -m * system.constants.a * system.residual_strain(h2, delta)


def reduced_energy_of(system: BifurcationSystem, L: float) -> float:
    """``Delta E~ = m a sum(alpha) / (2 L)`` at the equilibrium of the bifurcation equations."""
    c = system.constants
    m = moment_per_amplitude(c.eps_c)
    return float(m * c.a * np.sum(system.depths_squared_per_delta()) / (2.0 * L))


def refuse_sign_change(grid, alphas, what: str, advice: str, parameter: str | None = None) -> None:
    """Raise :class:`ParameterError` if ``alphas`` (``alpha`` on the period ``grid``) changes
    sign: between the two signs ``|alpha|`` passes through infinity, the sulci are neither super-
    nor subcritical at this order and ``Delta E~`` is unbounded, so no period can be selected.
    ``what`` names the slab, ``advice`` says what to do instead."""
    signs = np.sign(alphas)
    if np.any(signs != signs[0]):
        j = int(np.argmax(signs != signs[0]))
        raise ParameterError(
            f"alpha changes sign between L = {grid[j - 1]:.4g} and L = {grid[j]:.4g} for "
            f"{what}: the sulci there are neither super- nor subcritical at this order "
            f"(h**2 / delta diverges) and Delta E~ is unbounded, so no period is selected; "
            f"{advice}", parameter=parameter)

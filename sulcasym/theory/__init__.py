"""The matching theory: the bifurcation equations of a sulcus pattern, its energy, the next
order in the depth, the selected wavelength, and the phase diagram of a film on a substrate.

Scaling: lengths by the reference thickness of the top layer (slab or film); ``L`` is the
reference period, ``(1 - eps_c) L`` the Eulerian one; ``h**2 = alpha (eps - eps_c)``.

Modules: :mod:`~sulcasym.theory.bifurcation` (the linear system for the depths),
:mod:`~sulcasym.theory.energy` (the reduced energy), :mod:`~sulcasym.theory.patterns`
(``alpha(L)`` of a periodic pattern), :mod:`~sulcasym.theory.wavelength` (the period selected at
onset), :mod:`~sulcasym.theory.next_order` (``eps - eps_c = h**2/alpha + kappa h**3 + ...``),
:mod:`~sulcasym.theory.film` (the batched curve and the poles of a film),
:mod:`~sulcasym.theory.phase_diagram` (creases or wrinkles first) and
:mod:`~sulcasym.theory.thresholds` (the linear thresholds of the flat layer).

Examples
--------
>>> from sulcasym.constants import InnerConstants
>>> from sulcasym.theory import select_wavelength
>>> w = select_wavelength("bonded", constants=InnerConstants(eps_c=0.35, a=-1.0))
>>> 1.0 < w.L < 3.0 and w.nature
'supercritical'
"""

from outer.problem import L_RANGE

from .patterns import PatternResult, alpha, alpha_curve, longest_stable_period, reduced_energy
from .thresholds import LinearThresholds, linear_thresholds
from .wavelength import NoSelection, WavelengthResult, select_wavelength

__all__ = ["L_RANGE", "PatternResult", "WavelengthResult", "NoSelection", "LinearThresholds",
           "alpha", "reduced_energy", "alpha_curve", "longest_stable_period", "select_wavelength",
           "linear_thresholds"]

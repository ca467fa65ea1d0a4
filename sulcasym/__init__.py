"""sulcasym: scale and nature of sulcus (crease) patterns in compressed soft layers.

Composes :mod:`outer` (linear incremental theory) and :mod:`inner` (the isolated sulcus and the
slab FE) into the matching theory of Hohlfeld & Mahadevan (PRL 109, 025701, 2012). Lengths by
the reference thickness of the top layer, stresses by its shear modulus.

The names a user needs (loaded on first use, so ``import sulcasym`` and the theory commands
stay light):

- the problem: :class:`Problem` (support, faces, loading, material), :class:`Substrate` (a film
  on a substrate, a support like ``'sliding'``, ``'bonded'`` and ``'free'``), :class:`Pattern`;
- theory (:mod:`sulcasym.theory`): :func:`alpha`, :func:`reduced_energy`, :func:`alpha_curve`,
  :func:`select_wavelength` (:class:`NoSelection` when the energy is lowest on an edge),
  :func:`linear_thresholds`, :func:`longest_stable_period`, :func:`phase_diagram`;
- inner constants: :class:`InnerConstants`, :func:`load_cached_constants`;
- the nonlinear FE and its comparison with the theory (:mod:`sulcasym.fe`):
  :class:`SimulationSpec`, :func:`simulation_spec`, :func:`simulate`, :func:`compare`,
  :func:`run_comparison`, :class:`BuckledSpec`, :func:`buckled_branch`;
- errors: :class:`SulcasymError`, :class:`ParameterError`, :class:`ConvergenceError`.

Examples
--------
>>> import sulcasym
>>> sulcasym.Pattern("free", 2.4, "both").faces
'both'
>>> sulcasym.Problem(sulcasym.Substrate(2.0)).support_name
'substrate'
"""

from importlib import import_module

from outer.errors import ConvergenceError, ParameterError, SulcasymError

__version__ = "0.1.0"

_EXPORTS = {
    "alpha": "sulcasym.theory", "reduced_energy": "sulcasym.theory", "alpha_curve": "sulcasym.theory",
    "select_wavelength": "sulcasym.theory", "longest_stable_period": "sulcasym.theory",
    "linear_thresholds": "sulcasym.theory", "PatternResult": "sulcasym.theory",
    "WavelengthResult": "sulcasym.theory", "NoSelection": "sulcasym.theory",
    "LinearThresholds": "sulcasym.theory", "phase_diagram": "sulcasym.theory.phase_diagram",
    "InnerConstants": "sulcasym.constants", "load_cached_constants": "sulcasym.constants",
    "compare": "sulcasym.fe", "run_comparison": "sulcasym.fe", "simulation_spec": "sulcasym.fe",
    "Problem": "outer.problem", "Pattern": "outer.pattern", "Substrate": "outer.substrate",
    "SimulationSpec": "inner.slab", "SimulationResult": "inner.slab", "simulate": "inner.slab",
    "BuckledSpec": "inner.slab", "BuckledResult": "inner.slab", "buckled_branch": "inner.slab",
}

__all__ = sorted(["ConvergenceError", "ParameterError", "SulcasymError", "__version__", *_EXPORTS])


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'sulcasym' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))

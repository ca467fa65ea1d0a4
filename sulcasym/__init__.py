"""sulcasym: scale and nature of sulcus patterns in compressed elastomer slabs.

Composes :mod:`outer` (linear incremental theory) and :mod:`inner` (the isolated sulcus and the
slab FE) into the matching theory of Hohlfeld & Mahadevan (PRL 109, 025701, 2012).
Lengths by the reference slab thickness, stresses by the shear modulus.

The names a user needs (loaded on first use, so ``import sulcasym`` and the theory commands
stay light):

- theory: :func:`alpha`, :func:`reduced_energy`, :func:`alpha_curve`, :func:`select_wavelength`,
  :func:`longest_stable_period` (:mod:`sulcasym.theory`), on a :class:`Pattern`;
- inner constants: :class:`InnerConstants`, :func:`load_cached_constants`;
- the slab FE and its comparison with the theory: :class:`SimulationSpec`, :func:`simulate`,
  :func:`compare`, :func:`run_comparison`, :class:`BuckledSpec`, :func:`buckled_branch`;
- errors: :class:`SulcasymError`, :class:`ParameterError`, :class:`ConvergenceError`.

Examples
--------
>>> import sulcasym
>>> sulcasym.Pattern("free", 2.4, "both").faces
'both'
"""

from importlib import import_module

from outer.errors import ConvergenceError, ParameterError, SulcasymError

__version__ = "0.1.0"

_EXPORTS = {
    "alpha": "sulcasym.theory", "reduced_energy": "sulcasym.theory", "alpha_curve": "sulcasym.theory",
    "select_wavelength": "sulcasym.theory", "longest_stable_period": "sulcasym.theory",
    "PatternResult": "sulcasym.theory", "WavelengthResult": "sulcasym.theory",
    "InnerConstants": "sulcasym.constants", "load_cached_constants": "sulcasym.constants",
    "compare": "sulcasym.simulation", "run_comparison": "sulcasym.simulation",
    "Pattern": "outer.pattern",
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

"""inner: nonlinear finite-strain FE of the neo-Hookean solid, for two problems on one core.

Scaling: shear modulus 1, reference coordinates; lengths by the domain radius (sulcus) or the
slab thickness (slab cell), see each module.

Subpackages
-----------
- :mod:`inner.core` -- the material and the one Newton solver both problems use.
- :mod:`inner.sulcus` -- the inner problem: the isolated sulcus and the constants ``eps_c``,
  ``a``, ``b`` (cached by :mod:`inner.cache`).
- :mod:`inner.slab` -- the periodic slab cell: the FE reference the theory is checked against.

``inner.sulcus`` and ``inner.slab`` never import each other. The names below are loaded on
first use, so ``import inner`` stays cheap.
"""

from importlib import import_module

_EXPORTS = {
    "NeoHookeMixed": "inner.core", "NewtonOptions": "inner.core", "NewtonResult": "inner.core",
    "Constraints": "inner.core", "ContactSet": "inner.core", "State": "inner.core", "newton": "inner.core",
    "SulcusDomain": "inner.sulcus", "SulcusState": "inner.sulcus", "ComputeSettings": "inner.sulcus",
    "compute_inner_constants": "inner.sulcus",
    "SlabCell": "inner.slab", "CellState": "inner.slab", "SlabMeshSpec": "inner.slab",
    "SimulationSpec": "inner.slab", "SimulationResult": "inner.slab", "simulate": "inner.slab",
    "BuckledSpec": "inner.slab", "BuckledResult": "inner.slab", "buckled_branch": "inner.slab",
    "fit_alpha": "inner.slab", "fit_alpha_energy": "inner.slab", "AlphaFit": "inner.slab",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'inner' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)

"""The inner constants the matching theory needs, and where they came from.

Scaling: ``eps_c`` is a nominal strain; ``a`` and ``b`` are the dipole and quadrupole strengths
of the isolated sulcus normalised by its tip depth (``h = 1``), in units of the slab thickness.

The package's values are computed by the inner nonlinear FE (``sulcasym inner --recompute``) and
cached with provenance in ``inner/data/inner_constants.json``. The theory takes them as an
explicit :class:`InnerConstants` object so it can be evaluated with any other values.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from importlib import resources

from outer.biot import eps_biot
from outer.errors import ParameterError, SulcasymError

__all__ = ["InnerConstants", "cache_path", "load_cached_constants"]

CACHE_FILE = "inner_constants.json"


@dataclass(frozen=True)
class InnerConstants:
    """``eps_c`` (critical strain), ``a`` (dipole), ``b`` (quadrupole) and their provenance.

    Parameters
    ----------
    eps_c
        Critical nominal strain, ``0 < eps_c < eps_B``.
    a
        Dipole strength of the scale-free sulcus (nonzero).
    b
        Quadrupole strength (not used at the order of the theory implemented here).
    source
        Where the numbers came from (a file path, or ``'user'``).
    uncertainty
        Error estimates, keyed like the values.
    """

    eps_c: float
    a: float
    b: float = float("nan")
    source: str = "user"
    uncertainty: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        for name in ("eps_c", "a"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or math.isnan(value):
                raise ParameterError(f"InnerConstants.{name} = {value!r} must be a number")
        if not (0.0 < self.eps_c < eps_biot()):
            raise ParameterError(
                f"InnerConstants.eps_c = {self.eps_c!r} must satisfy 0 < eps_c < eps_B = "
                f"{eps_biot():.6f}")
        if self.a == 0.0:
            raise ParameterError("InnerConstants.a must be nonzero")


def cache_path():
    """Path of the packaged cache of inner constants (it may not exist yet)."""
    return resources.files("inner") / "data" / CACHE_FILE


def load_cached_constants() -> InnerConstants:
    """The inner constants computed by ``sulcasym inner --recompute``.

    Raises :class:`SulcasymError` if the cache has not been written: the package never falls
    back to literature values.
    """
    path = cache_path()
    if not path.is_file():
        raise SulcasymError(
            f"no cached inner constants at {path}; run `sulcasym inner --recompute` first")
    data = json.loads(path.read_text())
    return InnerConstants(
        eps_c=float(data["eps_c"]),
        a=float(data["a"]),
        b=float(data.get("b", float("nan"))),
        source=str(path),
        uncertainty=dict(data.get("uncertainty", {})),
    )

"""sulcasym: scale and nature of sulcus patterns in compressed elastomer slabs.

Composes :mod:`outer` (linear incremental theory) and :mod:`inner` (the isolated sulcus) into the
matching theory of Hohlfeld & Mahadevan (PRL 109, 025701, 2012).
"""

from outer.errors import ConvergenceError, ParameterError, SulcasymError

__version__ = "0.1.0"

__all__ = ["ConvergenceError", "ParameterError", "SulcasymError", "__version__"]

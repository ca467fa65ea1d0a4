"""Exception hierarchy shared by all sulcasym packages.

Every error raised on purpose derives from :class:`SulcasymError` and also from the builtin a
caller would expect (``ParameterError`` is a ``ValueError``), so both ``except`` styles work.
"""

from __future__ import annotations

__all__ = ["SulcasymError", "ParameterError", "ConvergenceError"]


class SulcasymError(Exception):
    """Base class of every error raised on purpose by sulcasym, inner and outer."""


class ParameterError(ValueError, SulcasymError):
    """An input outside its valid range; the message names the parameter and the range."""


class ConvergenceError(RuntimeError, SulcasymError):
    """A bounded iteration that did not converge.

    Parameters
    ----------
    message
        What failed.
    history
        The iteration history (e.g. residual norms), kept for diagnosis.
    """

    def __init__(self, message: str, history: object = None):
        super().__init__(message)
        self.history = history

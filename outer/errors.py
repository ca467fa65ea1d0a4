"""Exception hierarchy shared by all sulcasym packages.

Every error raised on purpose derives from :class:`SulcasymError` and also from the builtin a
caller would expect (``ParameterError`` is a ``ValueError``), so both ``except`` styles work.
"""

from __future__ import annotations

__all__ = ["SulcasymError", "ParameterError", "ConvergenceError"]


class SulcasymError(Exception):
    """Base class of every error raised on purpose by sulcasym, inner and outer."""


class ParameterError(ValueError, SulcasymError):
    """An input outside its valid range; the message names the parameter and the range.

    Parameters
    ----------
    message
        One sentence: the parameter, its value, the valid range and why.
    parameter
        The parameter's name (``'L'``, ``'a'``, ...), for machine-readable reports (the CLI's
        ``--json`` error object); ``None`` if the error is not about one parameter.
    """

    def __init__(self, message: str, parameter: str | None = None):
        super().__init__(message)
        self.parameter = parameter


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

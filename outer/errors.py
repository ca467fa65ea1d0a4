"""Exception hierarchy shared by all sulcasym packages.

Every error raised on purpose derives from :class:`SulcasymError` and also from the builtin a
caller would expect (``ParameterError`` is a ``ValueError``), so both ``except`` styles work.
"""

from __future__ import annotations

__all__ = ["SulcasymError", "ParameterError", "ConvergenceError", "convergence_chain"]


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


def _plain(value):
    """A JSON-safe copy of a history entry's value (numbers, strings, lists, dicts, None)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if value is None or isinstance(value, (bool, str)):
        return value
    try:
        f = float(value)
    except (TypeError, ValueError):
        return repr(value)
    return f if f == f and abs(f) != float("inf") else repr(f)  # NaN, inf: JSON has neither


def convergence_chain(exc: BaseException, last: int = 30) -> list[dict]:
    """The :class:`ConvergenceError` s behind ``exc`` (itself, then the ones it was raised while
    handling, e.g. a retry's first failure), each as ``{"message", "history"}`` with the last
    ``last`` history entries made JSON-safe; empty if there is none. For records of failed
    runs, so that a long run that fails leaves its diagnosis."""
    out, seen = [], set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        if isinstance(exc, ConvergenceError):
            h = exc.history
            tail = _plain(list(h)[-last:]) if isinstance(h, (list, tuple)) else _plain(h)
            out.append({"message": str(exc), "history": tail})
        exc = exc.__cause__ or exc.__context__
    return out

"""JSON of results: non-finite floats as ``null``, recursively (strict JSON has neither NaN
nor infinity)."""

from __future__ import annotations

import math

__all__ = ["json_safe"]


def json_safe(v):
    """``v`` with non-finite floats replaced by ``None`` (recursively through dicts, lists and
    tuples), for strict JSON.

    Examples
    --------
    >>> json_safe({"a": float("nan"), "b": [1.0, float("inf")]})
    {'a': None, 'b': [1.0, None]}
    """
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v

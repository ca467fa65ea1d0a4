"""Brent's minimisation of a function of one variable on a bounded interval.

The method of Brent (*Algorithms for Minimization without Derivatives*, 1973, ch. 5):
golden-section steps, replaced by a parabola through the three best points whenever that
parabola's step is inside the interval and shorter than half the step before last. The
interval shrinks until the best point is within ``2 tol1 - (b - a) / 2`` of its midpoint, with
``tol1 = sqrt(2.2e-16) |x| + xatol / 3``. The iteration is that of
``scipy.optimize.minimize_scalar(method="bounded")`` step for step (the same points, the same
result to the last bit; ``tests/outer/test_minimize.py`` checks it), without the 0.4-0.5 s that
importing ``scipy.optimize`` costs a command.
"""

from __future__ import annotations

import math

from .errors import ConvergenceError

__all__ = ["minimize_bounded"]

_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
_SQRT_EPS = math.sqrt(2.2e-16)


def minimize_bounded(f, a: float, b: float, xatol: float = 1e-5, maxiter: int = 500) -> tuple[float, float, int]:
    """The minimum of ``f`` on ``[a, b]``: ``(x, f(x), evaluations)``.

    Raises :class:`~outer.errors.ConvergenceError` (with the bracket widths as history) if the
    interval has not shrunk to ``xatol`` after ``maxiter`` evaluations.
    """
    x = w = v = a + _GOLDEN * (b - a)
    fx = fw = fv = f(x)
    d = e = 0.0
    n = 1
    history = [b - a]
    m = 0.5 * (a + b)
    tol1 = _SQRT_EPS * abs(x) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(x - m) > tol2 - 0.5 * (b - a):
        golden = True
        if abs(e) > tol1:  # a parabola through x, w, v
            golden = False
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, d
            if abs(p) < abs(0.5 * q * r) and q * (a - x) < p < q * (b - x):
                d = (p + 0.0) / q
                u = x + d
                if (u - a) < tol2 or (b - u) < tol2:  # not too close to an end
                    d = tol1 * (math.copysign(1.0, m - x) if m != x else 1.0)
            else:
                golden = True
        if golden:
            e = (a - x) if x >= m else (b - x)
            d = _GOLDEN * e
        u = x + (math.copysign(1.0, d) if d != 0 else 1.0) * max(abs(d), tol1)
        fu = f(u)
        n += 1
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
        history.append(b - a)
        m = 0.5 * (a + b)
        tol1 = _SQRT_EPS * abs(x) + xatol / 3.0
        tol2 = 2.0 * tol1
        if n >= maxiter:
            raise ConvergenceError(f"Brent's minimisation did not reach xatol = {xatol:g} in {maxiter} "
                                   "evaluations (bracket widths in history)", history)
    return x, fx, n

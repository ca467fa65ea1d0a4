"""Local (Silling-type) solution at the tip of a self-contacting crease: the analytic check of
the tip pressure coefficient ``c`` in ``p ~ c ln r``.

Scaling: shear modulus 1; reference polar coordinates ``(r, theta)`` about the tip.

Notes
-----
Near the tip the material half-plane (angle ``pi``) must fill the full neighbourhood of the
deformed tip (angle ``2 pi``) with the two surface rays folded onto the contact line. A
deformation with bounded gradient is homogeneous of degree one, ``x = r f(theta)``, and
incompressibility ``det F = |f|^2 phi' = 1`` with the polar angle ``phi`` of ``f`` running over
``2 pi`` while ``theta`` runs over ``pi``; the mirror-symmetric solution has ``phi' = 2`` and
``|f| = 1/sqrt(2)`` (angle doubling, principal stretches ``sqrt 2`` and ``1/sqrt 2``). For the
neo-Hookean solid, ``S = F - p cof F`` and ``div(cof F) = 0`` give the equilibrium
``Laplacian(x) = F^{-T} grad p``, i.e. ``grad p = F^T Laplacian(x)``. With
``Laplacian(r f) = (f + f'') / r``: the angular component ``f' . (f + f'')`` vanishes for this
``f`` and the radial one is ``f . (f + f'') / r``, so ``p = c ln r + const`` with::

    c = f . (f + f'') = |f|^2 (1 - phi'^2) = -3/2,

computed below with sympy from the map itself (no number is assumed).
"""

from __future__ import annotations

import sympy as sp

__all__ = ["angle_doubling_map", "tip_pressure_coefficient"]


def angle_doubling_map():
    """``(r, theta, x)``: the folded tip map ``x = (r / sqrt 2) (cos phi, sin phi)``,
    ``phi = 2 theta + pi/2``, on the reference half-plane ``-pi <= theta <= 0``."""
    r, th = sp.symbols("r theta", positive=True)
    phi = 2 * th + sp.pi / 2
    x = sp.Matrix([r / sp.sqrt(2) * sp.cos(phi), r / sp.sqrt(2) * sp.sin(phi)])
    return r, th, x


def tip_pressure_coefficient() -> float:
    """``c`` of ``p = c ln r + const`` for the angle-doubling tip (see the module notes).

    Raises ``AssertionError`` if the map fails to be isochoric, to fold both surface rays onto
    one line, or if the angular pressure gradient does not vanish (then ``p`` would not be
    ``c ln r``).
    """
    r, th, x = angle_doubling_map()
    X1, X2 = r * sp.cos(th), r * sp.sin(th)
    # F = dx/dX via the polar chain rule: columns dx/dX_J = dx/dr dr/dX_J + dx/dth dth/dX_J
    dr = sp.Matrix([[sp.diff(X1, r), sp.diff(X1, th)], [sp.diff(X2, r), sp.diff(X2, th)]])
    F = sp.simplify(sp.Matrix.hstack(x.diff(r), x.diff(th)) * dr.inv())
    assert sp.simplify(F.det() - 1) == 0, "the tip map must be isochoric"
    up = sp.simplify(x.subs(th, 0) - x.subs(th, -sp.pi))
    assert up == sp.zeros(2, 1), "both surface rays must fold onto the contact line"
    lap = sp.simplify(x.diff(r, 2) + x.diff(r) / r + x.diff(th, 2) / r**2)
    grad_p = sp.simplify(F.T * lap)  # Cartesian reference components
    er = sp.Matrix([sp.cos(th), sp.sin(th)])
    et = sp.Matrix([-sp.sin(th), sp.cos(th)])
    assert sp.simplify((et.T * grad_p)[0]) == 0, "the pressure must not vary with theta"
    c = sp.simplify(r * (er.T * grad_p)[0])
    assert c.free_symbols == set(), f"radial pressure gradient is not c/r: {c}"
    return float(c)

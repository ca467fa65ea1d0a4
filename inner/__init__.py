"""inner: nonlinear finite-strain FE of the isolated half-space sulcus; eps_c, a, b.

Scaling: shear modulus 1, reference coordinates; the computational unit is the domain radius
and the inner unit the tip depth (see each module).

Modules
-------
- :mod:`inner.neohooke` -- mixed u-p neo-Hookean energy, residual, tangent (vectorised).
- :mod:`inner.solver` -- reusable Newton core: line search, contact with ``x1 = 0``, damping,
  bordered (tip-depth) control.
- :mod:`inner.sulcus` -- the isolated-sulcus domain (quarter disc, far field ``A(eps) X``).
- :mod:`inner.isolated` -- nucleation, mesh transfer, branch following, ``eps_c`` two ways.
- :mod:`inner.multipole` -- dipole/quadrupole strengths (reciprocity, least squares), tip.
- :mod:`inner.compute`, :mod:`inner.cache` -- the full computation and its cached result.
"""

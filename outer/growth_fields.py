"""The grown film's top-face fields of rows of surface dipoles and quadrupoles: the interaction
interface of :mod:`outer.layer` for a film grown on an unstressed substrate.

Scaling: as :mod:`outer.growth` (lengths by the grown film thickness, stresses by the film's
modulus, ``X`` the grown film's reference coordinates, top face ``X2 = 0``, ``L`` the reference
period). Amplitudes as in :mod:`outer.layer`: a source of amplitude 1 has the moment
``m(eps, kind)`` of :func:`outer.layer.moment_per_amplitude` (film modulus 1).

Notes
-----
**Loads.** A periodic row of sources of ``kind`` (``w = 1`` dipole, ``2`` quadrupole) at ``X1 = s``
on the top face is the load ``(T1, T2) = m (2/L) k_n**w e_kind`` per mode ``k_n = 2 pi n / L``
(:mod:`outer.layer`: ``t1 = -P delta'``, ``t2 = -Q delta''``), ``e_dipole = (1, 0)``,
``e_quadrupole = (0, 1)``. The top face answers ``(U1, U2) = C(k) T`` with the compliance of
:func:`outer.growth.surface_compliance` (the impedance route) or of
:func:`outer.growth_modes.compliance` (mode matching with the substrate's stretch taken to 1).

**Components on the top face.** With ``u1 = U1 sin(k x)``, ``u2 = U2 cos(k x)``, ``x = X1 - s``,
the components of :data:`COMPONENTS` are ``sigma k**j U_r trig(k x)``: ``u1`` (``r = 1``,
``j = 0``, sin), ``u2`` (``r = 2``, ``j = 0``, cos), ``u11`` (``j = 1``, cos), ``u111`` (``j =
2``, ``sigma = -1``, sin), ``u1111`` (``j = 3``, ``sigma = -1``, cos), as in
:func:`outer.modes.component_factors`.

**Half-space subtraction.** The film's own half-space compliance is ``c / k`` with a constant
2x2 matrix ``c`` (:func:`halfspace_compliance`, from :func:`outer.layer.halfspace_coefficients`).
Subtracted mode by mode, it leaves a remainder that decays like ``exp(-2 k)`` (reflection from
the film's bottom; modes up to ``k = 48``), and its periodic sum is added back in closed form,
a lattice sum of power ``p = j + w - 1`` at depth 0 (:mod:`outer.lattice`)::

    f(x) = m sigma [ sum_n (2/L) k_n**(j + w) (C_r,kind(k_n) - c_r,kind / k_n) trig(k_n x)
                     + c_r,kind S_p(x) ],

``S_p(x)`` = :func:`outer.lattice.lattice_sum` ``(p, trig, x, 0, L)`` off the source (``x != 0``
mod ``L``), and at the source its regular part :func:`outer.lattice.regular_lattice_sum` (the
source's own isolated half-space field removed): the **regular part** of :mod:`outer.layer`.
``u11`` of a dipole row is :func:`outer.growth.regular_strain_from_compliance`. The formula is
the same for any top-face compliance; with that of the bilayer compressed together
(:func:`outer.stack.top_compliance` at equal stretches) it reproduces
:func:`outer.layer.interaction_matrices` (tested), which fixes its signs and lattice terms.

**Gauge.** The ``k = 0`` mode is omitted, as in :mod:`outer.layer`: the mean of ``u2`` over a
period vanishes (on a rigid base the ``k = 0`` mode of the incompressible bilayer is a rigid
translation, which the base removes), the gauge of :mod:`sulcasym.theory.next_order`.

Cost: one batched 4x4 solve per mode, about 1 ms per period and source kind.

Examples
--------
>>> from outer.substrate import Substrate
>>> film = GrownFilm(Substrate(2.0))
>>> from outer.layer import Source
>>> M = film.interaction_matrices([Source()], 0.35, 2.0, ("u11", "u2"))
>>> sorted(M), M["u11"].shape
(['u11', 'u2'], (1, 1))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .growth import surface_compliance
from .lattice import lattice_sum, regular_lattice_sum
from .layer import Source, halfspace_coefficients, moment_per_amplitude
from .modes import basis_exponents, component_factors
from .substrate import Substrate
from .validate import check_instance, check_period, check_strain

__all__ = ["GrownFilm", "COMPONENTS", "halfspace_compliance", "fields_from_compliance"]

#: Top-face components: (row of ``U``, power ``j`` of ``k``, sign, trigonometric type).
COMPONENTS = {"u1": (0, 0, 1.0, "sin"), "u2": (1, 0, 1.0, "cos"), "u11": (0, 1, 1.0, "cos"),
              "u111": (0, 2, -1.0, "sin"), "u1111": (0, 3, -1.0, "cos")}
_KIND = {"dipole": (0, 1), "quadrupole": (1, 2)}  # column of C (the loaded traction), w
_K_MODES = 48.0  # modal remainder ~ exp(-2 k) k**4: below 1e-33 at k = 48


def halfspace_compliance(eps: float) -> np.ndarray:
    """``c`` of the film's half-space top-face compliance ``C = c / k`` at strain ``eps``
    (2x2: rows ``(U1, U2)``, columns ``(T1, T2)``)."""
    lam = 1.0 - check_strain(eps)
    m = basis_exponents(np.array(1.0), lam)[:2]
    f = component_factors(1.0, m, lam)
    c = np.empty((2, 2))
    for kind, (col, _) in _KIND.items():
        coef = halfspace_coefficients(lam, kind)  # per unit load at k = 1
        c[0, col], c[1, col] = float(np.sum(coef * f["u1"])), float(np.sum(coef * f["u2"]))
    return c


def _components(components) -> tuple:
    components = tuple(components)
    bad = [c for c in components if c not in COMPONENTS]
    if bad or not components:
        raise ParameterError(f"components must be among {sorted(COMPONENTS)}, got {components!r}",
                             parameter="components")
    return components


def fields_from_compliance(compliance, eps: float, L: float, kind: str, x: float | None,
                           components=("u11",)) -> dict[str, float]:
    """Top-face components at offset ``x`` from a periodic row of unit sources of ``kind``
    (``x = None``: the regular part at the source), from a top-face compliance (module notes).

    ``compliance(k) -> C`` of shape ``(k.size, 2, 2)`` for the film (unit thickness and modulus)
    at the strain ``eps`` on its support; ``0 < eps < eps_B``; ``L`` a finite period.
    """
    eps = check_strain(eps)
    L = check_period(L)
    if kind not in _KIND:
        raise ParameterError(f"kind = {kind!r} is not 'dipole' or 'quadrupole'", parameter="kind")
    components = _components(components)
    col, w = _KIND[kind]
    k = 2 * np.pi * np.arange(1, int(math.ceil(_K_MODES * L / (2 * np.pi))) + 1) / L
    C = np.asarray(compliance(k))[:, :, col] - halfspace_compliance(eps)[:, col] / k[:, None]
    c_hs = halfspace_compliance(eps)[:, col]
    m = moment_per_amplitude(eps, kind)
    out = {}
    for name in components:
        r, j, sign, trig = COMPONENTS[name]
        p = j + w - 1
        if x is None:
            phase = np.ones_like(k) if trig == "cos" else np.zeros_like(k)
            lattice = regular_lattice_sum(p, trig, L)
        else:
            phase = np.cos(k * x) if trig == "cos" else np.sin(k * x)
            lattice = float(lattice_sum(p, trig, x, 0.0, L))
        modal = float(np.sum((2.0 / L) * k ** (j + w) * C[:, r] * phase))
        out[name] = m * sign * (modal + c_hs[r] * lattice)
    return out


@dataclass(frozen=True)
class GrownFilm:
    """The film grown on an unstressed substrate, as a source of the outer fields
    (the interaction interface of :mod:`outer.layer` on the top face; see the module notes).

    Parameters
    ----------
    substrate
        Modulus ratio and depth (:class:`outer.substrate.Substrate`).
    compliance
        ``compliance(k, eps, substrate)``: the top-face compliance; default the impedance route,
        :func:`outer.growth.surface_compliance` (:func:`outer.growth_modes.compliance` is the check).
    """

    substrate: Substrate
    compliance: object = surface_compliance

    def __post_init__(self):
        check_instance(self.substrate, "substrate", Substrate)
        if not callable(self.compliance):
            raise ParameterError("compliance must be a function (k, eps, substrate) -> C",
                                 parameter="compliance")

    def _fields(self, eps, L, kind, x, components):
        return fields_from_compliance(lambda k: self.compliance(k, eps, self.substrate), eps, L,
                                      kind, x, components)

    @staticmethod
    def _check_sources(sources) -> list[Source]:
        sources = list(sources)
        if not sources or not all(isinstance(s, Source) and s.face == "top" for s in sources):
            raise ParameterError("sources must be outer.layer.Source objects on the top face "
                                 "(a grown film's bottom is bonded to its substrate)",
                                 parameter="sources")
        return sources

    def interaction_matrices(self, sources, eps: float, L: float,
                             components=("u11",)) -> dict[str, np.ndarray]:
        """``{component: M}``, ``M[i, j]`` the component at source ``i``'s point due to the
        periodic row of unit sources ``j`` (diagonal: the regular part), as
        :func:`outer.layer.interaction_matrices`. Top-face sources, finite ``L``."""
        sources = self._check_sources(sources)
        components = _components(components)
        n = len(sources)
        out = {c: np.zeros((n, n)) for c in components}
        for j, sj in enumerate(sources):
            for i, si in enumerate(sources):
                x = None if i == j else (si.x1 - sj.x1)
                if x is not None and math.remainder(x, L) == 0.0:
                    raise ParameterError("sources on the same face must not coincide (mod L)",
                                         parameter="sources")
                f = self._fields(eps, L, sj.kind, x, components)
                for c in components:
                    out[c][i, j] = f[c]
        return out

    def interaction_matrix(self, sources, eps: float, L: float, component: str = "u11") -> np.ndarray:
        """:meth:`interaction_matrices` of one component."""
        return self.interaction_matrices(sources, eps, L, (component,))[component]

    def surface_field(self, x1: float, source: Source, eps: float, L: float,
                      components=("u2",)) -> dict[str, float]:
        """The components on the top face at ``X1 = x1`` (not a source point mod ``L``) due to
        the periodic row of ``source`` (its amplitude included)."""
        (source,) = self._check_sources([source])
        x = float(x1) - source.x1
        if not math.isfinite(x) or math.remainder(x, check_period(L)) == 0.0:
            raise ParameterError("x1 must be a finite point off the sources (mod L)", parameter="x1")
        f = self._fields(eps, L, source.kind, x, components)
        return {c: source.amplitude * v for c, v in f.items()}

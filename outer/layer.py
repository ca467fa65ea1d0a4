"""Exact spectral solver: prestressed slabs loaded by surface force dipoles and quadrupoles.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus of the top layer;
reference coordinates with the top face at ``X2 = 0``. ``L`` is the reference period (``None``:
an isolated source). Amplitudes are those of the singular half-space field: a dipole of
amplitude ``a`` on a face is singular like ``a f1(theta)/r`` there (``f1(-pi/2) = e2`` on the
top face, the mirror image on the bottom face), a quadrupole of amplitude ``b`` like
``b f2/r**2``.

Notes
-----
A dipole of moment ``P`` on a face is the tangential surface traction ``t1 = -P delta'(X1 -
s)`` (``t = dS . n`` with the outward normal): a pair of forces ``+-F`` at ``s +- d/2`` pointing
away from each other, ``P = F d``. A quadrupole of strength ``Q`` is the normal traction ``t2 =
-Q delta''(X1 - s)`` on the top face; on the bottom face the load is the mirror image of
the top one (``t1`` as above, ``t2 = +Q delta''``), so that a bottom source's field is the
mirror image of the top source's (amplitudes as defined above). A source on a face of a layer of
modulus ``mu_s`` has moment ``amplitude * mu_s * moment_per_amplitude(eps)``, so that its
singular part still has the stated amplitude. In the periodic cell (period ``L``, mean strain held fixed) the loads
expand in ``k_n = 2 pi n / L``, ``n >= 1`` (the zero mode carries no load and no mean strain)::

    t1 = (2P/L) sum k_n sin(k_n (X1 - s)),     t2 = (2Q/L) sum k_n**2 cos(k_n (X1 - s)),

and isolated sources replace ``(2/L) sum`` by ``(1/pi) int dk``. Each mode solves the
boundary-value system of :func:`outer.modes.bc_matrix` exactly. The half-space response of the
loaded face is subtracted mode by mode in every layer (the remainder decays like ``exp(-2 k H)``, so a few dozen
modes per unit ``k``-range suffice) and added back in closed form (:mod:`outer.lattice`).
This gives fields everywhere and, at a source point, the **regular part**: the field minus that
source's own singular half-space field.
"""

from __future__ import annotations

from dataclasses import dataclass, field as dc_field
import math
from functools import lru_cache

import numpy as np

from .errors import ParameterError
from .lattice import lattice_sum, lattice_sum_regular, regular_lattice_sum
from .modes import Slab, basis_exponents, bc_matrix, component_factors
from .prestress import check_period, check_strain

__all__ = [
    "Source",
    "LayerField",
    "halfspace_coefficients",
    "moment_per_amplitude",
    "source_field",
    "field",
    "regular_at_source",
    "interaction_matrix",
    "interaction_matrices",
    "regular_surface_strain",
    "regular_surface_strains",
    "COMPONENTS",
]

#: Components returned by the solver, with their trigonometric type in the even family.
COMPONENTS = {
    "u1": "sin", "u2": "cos", "u11": "cos", "u12": "sin", "u21": "sin", "u22": "cos",
    "q": "cos", "u111": "sin", "u1111": "cos",
}
#: Power of ``k`` of each component factor (see :func:`outer.modes.component_factors`).
_POWER = {"u1": 1, "u2": 1, "u11": 2, "u12": 2, "u21": 2, "u22": 2, "q": 2, "u111": 3, "u1111": 4}
#: Components that change sign under the mirror ``X2 -> -H - X2`` (``u2 -> -u2``).
_ODD_UNDER_REFLECTION = {"u2", "u12", "u21"}
#: Power ``w`` of ``k`` in the modal load weight of each source kind.
_KIND_POWER = {"dipole": 1, "quadrupole": 2}
_KMAX = 48.0  # modal remainder ~ exp(-k H) at worst: exp(-48) ~ 1e-21
_PANEL_PHASE = 40.0  # max growth of k |X1 - s| over one 48-point Gauss panel (isolated sources)


@dataclass(frozen=True)
class Source:
    """A surface source: ``kind`` ``'dipole'`` or ``'quadrupole'`` at ``X1 = x1`` on ``face``.

    ``amplitude`` is that of the singular half-space field (``a`` of ``a f1/r``).
    """

    x1: float = 0.0
    face: str = "top"
    kind: str = "dipole"
    amplitude: float = 1.0

    def __post_init__(self):
        if self.face not in ("top", "bottom"):
            raise ParameterError(f"Source.face = {self.face!r} is not 'top' or 'bottom'")
        if self.kind not in _KIND_POWER:
            raise ParameterError(f"Source.kind = {self.kind!r} is not 'dipole' or 'quadrupole'")
        if not (np.isfinite(self.x1) and np.isfinite(self.amplitude)):
            raise ParameterError("Source.x1 and Source.amplitude must be finite numbers")


@dataclass(frozen=True)
class LayerField:
    """Field components at points: each entry of ``values`` has the shape of the points."""

    values: dict = dc_field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    @property
    def u(self) -> np.ndarray:
        """Displacement, shape ``(2, ...)``."""
        return np.stack([self.values["u1"], self.values["u2"]])

    @property
    def grad(self) -> np.ndarray:
        """Displacement gradient ``grad[i, j] = du_i/dX_j``, shape ``(2, 2, ...)``."""
        v = self.values
        return np.stack([np.stack([v["u11"], v["u12"]]), np.stack([v["u21"], v["u22"]])])


def _check(slab: Slab, eps: float, L: float | None) -> tuple[float, float | None]:
    eps = check_strain(eps)
    return 1.0 - eps, _check_period_or_none(L)


def _check_period_or_none(L: float | None) -> float | None:
    """A validated finite period, or ``None`` for an isolated source (``None`` or ``inf``)."""
    if L is None:
        return None
    L = check_period(L, allow_inf=True)
    return None if np.isinf(L) else L


@lru_cache(maxsize=256)
def halfspace_coefficients(lam: float, kind: str) -> np.ndarray:
    """Basis amplitudes ``(c0, c1)`` of the loaded half-space at ``k = 1`` per unit moment.

    The half-space ``X2 < 0`` with the top-face load of ``kind`` of unit moment; at wavenumber
    ``k`` the amplitudes are ``c * k**(w - 2)`` (``w = 1`` dipole, ``2`` quadrupole).
    """
    k = np.array([1.0])
    M = bc_matrix(k, lam, Slab(bottom="free"))[0]
    A = M[:2, :2]  # top-face traction rows against the two top-decaying functions
    rhs = np.array([1.0, 0.0]) if kind == "dipole" else np.array([0.0, 1.0])
    return np.linalg.solve(A, rhs)


@lru_cache(maxsize=256)
def _halfspace_components(lam: float, kind: str) -> dict[str, np.ndarray]:
    """Per-basis constants of every component of the unit half-space source at ``k = 1``."""
    c = halfspace_coefficients(lam, kind)
    m = basis_exponents(np.array(1.0), lam)[:2]
    return {name: c * value for name, value in component_factors(1.0, m, lam).items()}


def _halfspace_component(lam: float, kind: str, name: str) -> np.ndarray:
    """Per-basis constant of component ``name`` of the unit half-space source at ``k = 1``."""
    return _halfspace_components(lam, kind)[name]


def moment_per_amplitude(eps: float, kind: str = "dipole") -> float:
    """Moment (``P`` or ``Q``) of the surface source whose half-space field has amplitude 1.

    The unit-moment half-space field has ``u2(0, -r) = g / r**(w)`` with ``g = (1/pi) sum_j
    c_j Gamma(w) U2_j / mu_j**w`` (from ``int_0^inf k**(w-1) exp(-mu k r) dk``); the amplitude
    is ``g * moment``, so the moment per unit amplitude is ``1/g``.
    """
    return _moment_per_amplitude(1.0 - check_strain(eps), kind)


@lru_cache(maxsize=256)
def _moment_per_amplitude(lam: float, kind: str) -> float:
    w = _KIND_POWER[kind]
    mu = np.array([1.0, lam**-2])
    u2 = _halfspace_component(lam, kind, "u2")  # k**(w-2) * k (U2 ~ k) -> k**(w-1)
    g = float(np.sum(u2 * math.factorial(w - 1) / mu**w) / np.pi)
    return 1.0 / g


def _quadrature(L: float | None, H: float, xmax: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Wavenumbers and weights: ``(2/L)`` at ``k_n`` or ``(1/pi)`` Gauss-Legendre panels.

    Isolated sources: 48-point panels, graded toward ``k = 0`` and split so that the phase
    ``k |X1 - s|`` grows by at most ``_PANEL_PHASE`` per panel at the farthest point ``xmax``
    (fixed panels lose accuracy beyond ``|X1 - s| ~ 15``).
    """
    kmax = _KMAX / H
    if L is not None:
        n = np.arange(1, int(np.ceil(kmax * L / (2 * np.pi))) + 1)
        k = 2 * np.pi * n / L
        return k, np.full(k.shape, 2.0 / L)
    edges = kmax * np.array([0.0, 1e-3, 1e-2, 0.04, 0.1, 0.25, 0.5, 1.0])
    x, wq = np.polynomial.legendre.leggauss(48)
    ks, ws = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        n_sub = max(1, int(np.ceil((b - a) * xmax / _PANEL_PHASE)))
        sub = np.linspace(a, b, n_sub + 1)
        for lo, hi in zip(sub[:-1], sub[1:]):
            ks.append(0.5 * (hi - lo) * x + 0.5 * (hi + lo))
            ws.append(0.5 * (hi - lo) * wq / np.pi)
    return np.concatenate(ks), np.concatenate(ws)


def _loaded_modulus(slab: Slab, face: str) -> float:
    """Shear modulus of the layer that carries the loaded face."""
    return slab.layers[0 if face == "top" else -1].modulus


def _modal_difference(k: np.ndarray, lam: float, slab: Slab, face: str, kind: str) -> np.ndarray:
    """Slab amplitudes minus the loaded face's half-space amplitudes, per unit moment.

    The half-space field of the loaded layer (modulus ``mu_s``) is subtracted in *every*
    layer, expressed in that layer's basis (factor ``exp(m z_i) <= 1``), because its closed
    form is added back at every point. On the bottom face the load is the mirror image of the
    top one (traction ``(T1, -T2)``), so that the field is the mirror image of the top field.
    """
    n = len(slab.layers)
    M = bc_matrix(k, lam, slab)
    w = _KIND_POWER[kind]
    row = 0 if face == "top" else 4 * n - 2
    if slab.support(face) != "free":
        raise ParameterError(f"sources need a traction-free face; the {face} face is "
                             f"{slab.support(face)}")
    rhs = np.zeros(k.shape + (4 * n,))
    mirror = -1.0 if (face == "bottom" and kind == "quadrupole") else 1.0
    rhs[:, row + (0 if kind == "dipole" else 1)] = mirror * k**w / k**2
    c = np.linalg.solve(M, rhs[..., None])[..., 0]
    chs = halfspace_coefficients(lam, kind)[None, :] * (k ** (w - 2))[:, None]
    chs = chs / _loaded_modulus(slab, face)
    m = basis_exponents(k, lam)  # (K, 4)
    z = slab.interfaces()
    for i in range(n):
        if face == "top":  # exp(m X2) = exp(m z_i) exp(m (X2 - z_i)), top-referred functions
            c[:, 4 * i:4 * i + 2] -= chs * np.exp(m[:, 0:2] * z[i])
        else:  # mirror image: bottom-referred functions, amplitude -c, referred to z_{i+1}
            c[:, 4 * i + 2:4 * i + 4] += chs * np.exp(m[:, 2:4] * (z[i + 1] - z[-1]))
    return c


def source_field(X: np.ndarray, source: Source, slab: Slab, eps: float, L: float | None = None,
                 *, singular: bool = True) -> LayerField:
    """Field of one source (and its periodic images) at reference points ``X`` (2, ...).

    With ``singular=False`` the source's own isolated half-space field is left out (its images'
    fields are kept), i.e. the regular part, which is smooth at the source point.
    """
    lam, L = _check(slab, eps, L)
    X = np.asarray(X, dtype=float)
    shape = X.shape[1:]
    X1 = X[0].ravel() - source.x1
    X2 = X[1].ravel()
    H = slab.thickness
    if np.any(X2 > 1e-12) or np.any(X2 < -H - 1e-12):
        raise ParameterError(f"points must lie in the slab -{H} <= X2 <= 0")
    z = slab.interfaces()
    layer_of = np.clip(np.searchsorted(-z[1:], -X2, side="left"), 0, len(slab.layers) - 1)
    xmax = float(np.max(np.abs(X1), initial=0.0))
    k, wk = _quadrature(L, min(ly.thickness for ly in slab.layers), xmax)
    c = _modal_difference(k, lam, slab, source.face, source.kind)
    m = basis_exponents(k, lam)
    mu_s = _loaded_modulus(slab, source.face)
    P = source.amplitude * _moment_per_amplitude(lam, source.kind) * mu_s
    mu_pt = np.array([ly.modulus for ly in slab.layers])[layer_of]
    comps = component_factors(k[:, None], m, lam)
    out = {}
    for name, trig in COMPONENTS.items():
        comp = comps[name]  # (K, 4)
        total = np.zeros(X1.shape)
        for i, layer in enumerate(slab.layers):
            sel = layer_of == i
            if not np.any(sel):
                continue
            ref = np.array([z[i], z[i], z[i + 1], z[i + 1]])
            phi = np.exp(m[:, None, :] * (X2[sel][None, :, None] - ref))  # (K, N, 4)
            amp = np.einsum("kj,knj->kn", c[:, 4 * i:4 * i + 4] * comp, phi)
            tr = np.sin if trig == "sin" else np.cos
            mu = slab.layers[i].modulus
            scale = mu if name == "q" else 1.0  # pressure increment in units of the top modulus
            total[sel] = scale * np.einsum("k,kn,kn->n", wk, amp, tr(np.outer(k, X1[sel])))
        hs = _halfspace_lattice(name, X1, X2, source, slab, lam, L, singular) / mu_s
        total += hs * (mu_pt if name == "q" else 1.0)
        out[name] = P * total.reshape(shape)
    return LayerField(out)


def _halfspace_lattice(name, X1, X2, source, slab, lam, L, singular):
    """Closed-form half-space part of a unit-moment source in a unit-modulus half-space."""
    w = _KIND_POWER[source.kind]
    p = _POWER[name] + w - 2
    trig = COMPONENTS[name]
    depth = -X2 if source.face == "top" else X2 + slab.thickness
    sign = -1.0 if (source.face == "bottom" and name in _ODD_UNDER_REFLECTION) else 1.0
    consts = _halfspace_component(lam, source.kind, name)
    total = np.zeros(X1.shape)
    for cj, mu in zip(consts, (1.0, lam**-2)):
        if singular:
            total += cj * lattice_sum(p, trig, X1, mu * depth, L)
        else:
            total += cj * lattice_sum_regular(p, trig, X1, mu * depth, L)
    return sign * total


def field(X: np.ndarray, sources, slab: Slab, eps: float, L: float | None = None) -> LayerField:
    """Superposed field of several sources (each periodic when ``L`` is finite)."""
    parts = [source_field(X, s, slab, eps, L) for s in sources]
    return LayerField({n: sum(p[n] for p in parts) for n in COMPONENTS})


def regular_at_source(source: Source, slab: Slab, eps: float, L: float | None = None) -> dict:
    """Regular part of ``source``'s own field (images included) at its own point.

    The half-space lattice remainder is the exact limit of :mod:`outer.lattice`; components
    that are odd about the source vanish by symmetry.
    """
    lam, L = _check(slab, eps, L)
    return {name: float(v[0]) for name, v in _regular_parts(source, slab, lam, [L]).items()}


def _regular_parts(source: Source, slab: Slab, lam: float, Ls: list) -> dict[str, np.ndarray]:
    """Every component of :func:`regular_at_source` for each period in ``Ls`` (validated).

    The modes of all periods are solved in one batched system and summed period by period.
    """
    H = min(ly.thickness for ly in slab.layers)
    quad = [_quadrature(L, H) for L in Ls]
    k = np.concatenate([q[0] for q in quad])
    wk = np.concatenate([q[1] for q in quad])
    owner = np.repeat(np.arange(len(Ls)), [q[0].size for q in quad])
    X2 = slab.face_X2(source.face)
    c = _modal_difference(k, lam, slab, source.face, source.kind)
    m = basis_exponents(k, lam)
    n_lay = len(slab.layers)
    i = 0 if source.face == "top" else n_lay - 1
    z = slab.interfaces()
    ref = np.array([z[i], z[i], z[i + 1], z[i + 1]])
    phi = np.exp(m * (X2 - ref))
    mu_s = slab.layers[i].modulus
    P = source.amplitude * _moment_per_amplitude(lam, source.kind) * mu_s
    w = _KIND_POWER[source.kind]
    comps = component_factors(k[:, None], m, lam)
    out = {}
    for name, trig in COMPONENTS.items():
        if trig == "sin":
            out[name] = np.zeros(len(Ls))
            continue
        comp = comps[name]
        per_k = wk * np.sum(c[:, 4 * i:4 * i + 4] * comp * phi, axis=1)
        modal = np.bincount(owner, weights=per_k, minlength=len(Ls))
        p = _POWER[name] + w - 2
        sign = -1.0 if (source.face == "bottom" and name in _ODD_UNDER_REFLECTION) else 1.0
        hs = sign * float(np.sum(_halfspace_component(lam, source.kind, name)))
        lattice = np.array([regular_lattice_sum(p, trig, L) for L in Ls])
        scale = mu_s if name == "q" else 1.0
        out[name] = P * scale * (modal + hs * lattice / mu_s)
    return out


def interaction_matrix(sources, slab: Slab, eps: float, L: float | None = None,
                       component: str = "u11") -> np.ndarray:
    """``M[i, j]``: ``component`` at source ``i``'s point due to source ``j`` (unit amplitude).

    Diagonal entries are regular parts (:func:`regular_at_source`); off-diagonal entries include
    ``j``'s periodic images. Sources on the same face must not coincide (mod ``L``).
    """
    return interaction_matrices(sources, slab, eps, L, (component,))[component]


def interaction_matrices(sources, slab: Slab, eps: float, L: float | None = None,
                         components=("u11",)) -> dict[str, np.ndarray]:
    """:func:`interaction_matrix` for several components at once, ``{component: M}``: each
    source's field is evaluated once for all of them."""
    sources = list(sources)
    n = len(sources)
    out = {c: np.zeros((n, n)) for c in components}
    for j, sj in enumerate(sources):
        unit = Source(sj.x1, sj.face, sj.kind, 1.0)
        for i, si in enumerate(sources):
            if i == j:
                reg = regular_at_source(unit, slab, eps, L)
                for c in components:
                    out[c][i, i] = reg[c]
                continue
            X = np.array([[si.x1], [slab.face_X2(si.face)]])
            f = source_field(X, unit, slab, eps, L)
            for c in components:
                out[c][i, j] = f[c][0]
    return out


def regular_surface_strain(slab: Slab, eps: float, L: float | None = None,
                           face: str = "top", kind: str = "dipole") -> float:
    """Regular surface-parallel strain ``u1,1`` at a periodic row of unit sources on ``face``."""
    return regular_at_source(Source(0.0, face, kind, 1.0), slab, eps, L)["u11"]


def regular_surface_strains(slab: Slab, eps: float, Ls, face: str = "top",
                            kind: str = "dipole") -> np.ndarray:
    """:func:`regular_surface_strain` for every period in ``Ls``, in one batched modal solve.

    Equal to the one-period function to round-off (tested); use it for sweeps over ``L``.
    """
    lam = 1.0 - check_strain(eps)
    Ls = [_check_period_or_none(L) for L in np.atleast_1d(np.asarray(Ls, dtype=float))]
    if not Ls:
        return np.zeros(0)
    return _regular_parts(Source(0.0, face, kind, 1.0), slab, lam, Ls)["u11"]

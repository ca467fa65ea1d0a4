"""The problem description: what is compressed, on what, how, and of which material.

Scaling: lengths by the reference thickness of the top layer (the slab, or the film on a
substrate); ``L`` is the reference period.

Every public function and command takes the same description, validated once, here:

- ``support``: the slab's bottom, ``'sliding'`` (``u2 = 0``, shear-free), ``'bonded'``
  (``u = 0``) or ``'free'`` (unsupported), or a :class:`outer.substrate.Substrate` ``(R, D)``:
  a film bonded to a substrate of modulus ratio ``R`` (a half-space, or a layer of depth ``D``
  on a rigid base). The name of a support is :attr:`Problem.support_name` (``'substrate'``
  for a film).
- ``faces``: ``'one'`` (sulci on the top face) or ``'both'`` (also on the bottom face, shifted
  by half a period; a traction-free bottom only).
- ``loading``: ``'compression'``, the layer (and its substrate) compressed together by the
  applied nominal strain ``eps``; or ``'growth'`` (a film on a substrate only): the film grows
  in-plane by ``g`` on a substrate that does not grow and is unstressed until the film pushes on
  it, the film's strain ``eps = 1 - 1/g`` (:mod:`outer.growth`). Lengths are then by the grown
  film's thickness and ``L`` is the grown film's reference period.
- ``material``: ``'neo-hookean'`` (incompressible, shear modulus 1), or a law of
  :mod:`outer.material` (:class:`~outer.material.Gent`, strain-stiffening: so far Biot's strain
  of its half-space, :mod:`outer.material_biot`, through :func:`sulcasym.linear_thresholds`, the
  slab's thresholds, :mod:`outer.material_layer`, and its dipole response,
  :mod:`outer.material_dipole`, through :meth:`Problem.regular_surface_strains`).

Examples
--------
>>> from outer.substrate import Substrate
>>> Problem(Substrate(2.0)).support_name
'substrate'
>>> Problem("free", "both").describe()
'free slab, sulci on both faces'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .layer import Source
from .modes import SUPPORTS, Slab
from .substrate import Substrate, stable_periods, wrinkling_curve, wrinkling_strain
from .thresholds import Threshold, buckling_strain, check_flat_stable, longest_stable_period
from .validate import check_choice

__all__ = ["Problem", "FACES", "SUPPORTS", "SUPPORT_NAMES", "LOADINGS", "MATERIALS", "L_RANGE"]

FACES = ("one", "both")
#: Names of the supports: the three slab supports and the film on a substrate.
SUPPORT_NAMES = SUPPORTS + ("substrate",)
LOADINGS = ("compression", "growth")
MATERIALS = ("neo-hookean",)
#: Default period range (thicknesses): searched for the selected wavelength, and where the
#: stable periods of a layer that has buckled at some periods are named.
L_RANGE = (0.25, 12.0)


@dataclass(frozen=True)
class Problem:
    """Support, faces, loading and material of a layer in compression (see the module).

    Parameters
    ----------
    support
        ``'sliding'``, ``'bonded'``, ``'free'`` or a :class:`~outer.substrate.Substrate`.
    faces
        ``'one'`` or ``'both'`` (``'both'`` needs ``support='free'``).
    loading
        ``'compression'`` or ``'growth'`` (``'growth'`` needs a
        :class:`~outer.substrate.Substrate`).
    material
        ``'neo-hookean'`` or an :class:`outer.material.Material` (``Gent(Jm)``).
    """

    support: str | Substrate = "sliding"
    faces: str = "one"
    loading: str = "compression"
    material: object = "neo-hookean"

    def __post_init__(self):
        if not isinstance(self.support, Substrate):
            object.__setattr__(self, "support", check_choice(self.support, "support", SUPPORTS))
        object.__setattr__(self, "faces", check_choice(self.faces, "faces", FACES))
        if self.faces == "both" and self.support != "free":
            raise ParameterError(
                f"faces = 'both' needs a traction-free bottom face (support = 'free'), got "
                f"support = {self.support_name!r}", parameter="faces")
        object.__setattr__(self, "loading", check_choice(self.loading, "loading", LOADINGS))
        if self.loading == "growth" and not isinstance(self.support, Substrate):
            raise ParameterError(
                f"loading = 'growth' is a film growing on a substrate: give a substrate "
                f"(support = 'substrate' with its modulus ratio), got support = {self.support_name!r}",
                parameter="loading")
        from .material import Material

        if not isinstance(self.material, Material):
            object.__setattr__(self, "material", check_choice(self.material, "material", MATERIALS))

    @property
    def support_name(self) -> str:
        """``'sliding'``, ``'bonded'``, ``'free'`` or ``'substrate'``."""
        return "substrate" if isinstance(self.support, Substrate) else self.support

    @property
    def substrate(self) -> Substrate | None:
        """The substrate of a film, ``None`` for a slab."""
        return self.support if isinstance(self.support, Substrate) else None

    @property
    def neo_hookean(self) -> bool:
        """``True`` for the neo-Hookean solid (the string, ``NeoHookean()`` or ``Gent(inf)``)."""
        import math

        return isinstance(self.material, str) or math.isinf(self.material.Jm)

    @property
    def growth(self) -> bool:
        """``True`` for a film grown on an unstressed substrate (``loading='growth'``)."""
        return self.loading == "growth"

    def regular_surface_strains(self, eps: float, Ls) -> np.ndarray:
        """The regular surface strain ``M(L)`` of a row of unit dipoles on the top face, one
        sulcus a period (``alpha = 1 / (a M)``): :func:`outer.layer.regular_surface_strains`,
        :func:`outer.growth.regular_surface_strains` for a grown film, or
        :func:`outer.material_dipole.regular_surface_strains` for a slab of a strain-stiffening
        law (a film of such a law is refused: not computed yet)."""
        if not self.neo_hookean:
            if self.substrate is not None:
                raise ParameterError("the dipole response of a film of a strain-stiffening "
                                     "material is not computed yet (for the slab supports: "
                                     "outer.material_dipole)", parameter="material")
            from .material_dipole import regular_surface_strains as material_strains

            return material_strains(self.material, self.support, eps, Ls)
        if self.growth:
            from .growth import regular_surface_strains as growth_strains

            return growth_strains(self.substrate, eps, Ls)
        from .layer import regular_surface_strains

        return regular_surface_strains(self.slab, eps, Ls)

    def wrinkling_strain(self, L: float) -> float:
        """The film's wrinkling strain at period ``L`` (``NaN`` if none below ``eps_B``)."""
        if self.growth:
            from .growth_wrinkling import wrinkling_strain as growth_wrinkling_strain

            return growth_wrinkling_strain(self.substrate, L)
        return wrinkling_strain(self.substrate, L)

    def critical_wrinkling(self):
        """The film's lowest wrinkling threshold over all periods
        (:func:`outer.substrate.critical_wrinkling` or
        :func:`outer.growth_wrinkling.critical_wrinkling`)."""
        if self.growth:
            from .growth_wrinkling import critical_wrinkling as growth_critical

            return growth_critical(self.substrate)
        from .substrate import critical_wrinkling

        return critical_wrinkling(self.substrate)

    @property
    def slab(self) -> Slab:
        """The layered slab of the outer problem (free top face)."""
        s = self.substrate
        return s.slab if s is not None else Slab(bottom=self.support)

    def sources(self, L: float) -> list[Source]:
        """Unit dipoles at the sulcus points of one period ``L``."""
        out = [Source(0.0, "top", "dipole", 1.0)]
        if self.faces == "both":
            out.append(Source(0.5 * L, "bottom", "dipole", 1.0))
        return out

    def describe(self) -> str:
        """A short phrase naming the layer and where its sulci are."""
        s = self.substrate
        if s is not None:
            return ("grown " if self.growth else "") + s.describe()
        return f"{self.support} slab, sulci on {'one face' if self.faces == 'one' else 'both faces'}"

    def to_json(self) -> dict:
        """The description as JSON fields (the same keys for every support; a ``None`` has its
        reason under ``notes``)."""
        s = self.substrate
        out = {"support": self.support_name, "faces": self.faces,
               "substrate_modulus": None if s is None else s.modulus,
               "substrate_depth": None if s is None else s.depth,
               "loading": self.loading,
               "material": self.material if isinstance(self.material, str) else self.material.name.lower()}
        if not self.neo_hookean:
            out["jm"] = self.material.Jm
        if s is None:
            out["notes"] = {"substrate_modulus": "a slab: no substrate",
                            "substrate_depth": "a slab: no substrate"}
        elif s.depth is None:
            out["notes"] = {"substrate_depth": "a half-space substrate"}
        return out

    def stable_windows(self, eps: float, L_min: float, L_max: float) -> list[tuple[float, float]]:
        """The intervals of ``L_min <= L <= L_max`` in which the flat layer is linearly stable
        at ``eps``: a supported slab is stable at every period, an unsupported one below its
        longest stable period (:func:`outer.thresholds.longest_stable_period`), a film where no
        harmonic of the period has wrinkled (:func:`outer.substrate.stable_periods`)."""
        s = self.substrate
        if s is not None and self.growth:
            from .growth_wrinkling import stable_periods as growth_stable_periods

            return growth_stable_periods(s, eps, L_min, L_max)
        if s is not None:
            return stable_periods(s, eps, L_min, L_max)
        hi = min(L_max, longest_stable_period(self.slab, eps))
        return [(L_min, hi)] if L_min < hi else []

    def check_flat_stable(self, L: float, eps: float, L_range: tuple[float, float] = L_RANGE) -> None:
        """Raise :class:`ParameterError` if the flat layer of period ``L`` is unstable at
        ``eps`` (:func:`outer.thresholds.check_flat_stable` for a slab; for a film, naming the
        stable windows of ``L_range``)."""
        s = self.substrate
        if s is None:
            check_flat_stable(self.slab, eps, L)
            return
        eps_w = self.wrinkling_strain(L)
        if eps_w == eps_w and eps_w <= eps:
            windows = self.stable_windows(eps, *L_range)
            where = ", ".join(f"{a:.4g} < L < {b:.4g}" for a, b in windows) or "none"
            raise ParameterError(
                f"the flat {'grown film' if self.growth else 'bilayer'} ({s.describe()}) of period L = {L:g} wrinkles at eps = "
                f"{eps_w:.6f}, below eps_c = {eps:.6f}, so creases cannot set in from the flat "
                f"state; valid: periods for which it is still flat at eps_c (in "
                f"{L_range[0]:g} <= L <= {L_range[1]:g}: {where})", parameter="L")

    def buckling(self, L: float, n_harmonics: int = 8):
        """The lowest linear threshold of the flat layer of period ``L`` over the harmonics
        ``k_n = 2 pi n / L``, ``n <= n_harmonics``, below Biot's: an
        :class:`outer.thresholds.Threshold` (``family`` ``'flexural'``, ``'extensional'``, ... for
        a slab, ``'wrinkling'`` for a film), or ``None`` if there is none."""
        s = self.substrate
        if s is None:
            return buckling_strain(self.slab, L, n_max=n_harmonics)
        ks = 2 * np.pi * np.arange(1, n_harmonics + 1) / L
        if self.growth:
            from .growth_wrinkling import wrinkling_curve as growth_wrinkling_curve

            e = growth_wrinkling_curve(s, ks)
        else:
            e = wrinkling_curve(s, ks)
        if not np.any(np.isfinite(e)):
            return None
        n = int(np.nanargmin(e))
        return Threshold(eps=float(e[n]), k=float(ks[n]), family="wrinkling")

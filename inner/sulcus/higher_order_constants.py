"""The crease's constants of the ``h**4`` and ``h**5`` terms, ``kappa_3`` and ``lambda4``, from
the isolated sulcus in a degree-3 and a degree-4 far field.

Scaling: computational unit = domain radius (``R = 1``, the unit disc); tip depths ``h`` are
fractions of it; strains nominal. ``kappa_3`` and ``lambda4`` are the constants of
:meth:`sulcasym.theory.next_order.NextOrderResult.quartic_term` and
:meth:`~sulcasym.theory.next_order.NextOrderResult.quintic_term` (logarithms referred to unit
length).

Procedure (:func:`compute_higher_order_constants`; the derivations are in
:mod:`inner.sulcus.far_field_response`):

1. **degree 3**: depth-controlled branches in the unit disc whose arc is clamped to ``A(eps) X +
   S F_3`` (the field following the strain), both signs of each amplitude ``S``; the odd part of
   the threshold shift per ``S h**2``, with each depth referred to the crease's local surface
   (:func:`~inner.sulcus.far_field_response.disc_c0` at the derived log slope ``c1``), gives
   ``c0`` and :func:`~inner.sulcus.far_field_response.kappa3_from_disc` gives ``kappa_3`` (the
   disc's own terms ``X1, X2`` on the mesh of the run);
2. **degree 4**: the same in ``S F_4`` with the arc transparent to the crease's dipole;
   :func:`~inner.sulcus.far_field_response.degree4_response_fit` with the disc's terms ``P``
   (held) and ``Q_d`` gives ``lambda4`` at each lower depth ``h_min``.

Value: ``kappa_3`` at the largest amplitude of :attr:`HigherOrderSettings.degree3_amplitudes`
and the lowest ``h_min``; ``lambda4`` likewise. Uncertainty: the largest of the change with the
amplitude, the spread over the lower depths ``h_min`` of the fit and (``lambda4``) the
difference from the fit with the disc's term ``P`` free, which trades ``P`` against the slope
(``d lambda4 / dP ~ -13``). It does not contain the terms the theory leaves out
(docs/next_order.md, "Not computed").

Cost (one core): about 20 s a branch with 8 sectors for degree 3, 50 s with 12 sectors for
degree 4 (one point at a time: the transparent arc moves with ``h``); :data:`FULL_HIGHER`
runs four and two branches, :data:`QUICK_HIGHER` two and two on coarser meshes.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np

from outer.fe.mesh import QuarterDiscSpec

from .domain import SulcusDomain
from .domain_correction import dirichlet_image_coefficients
from .far_field_response import (degree3_log_slope, degree4_disc_terms, degree4_log_coefficient,
                                 degree4_response_fit, disc_c0, disc_image_integrals, kappa3_from_disc,
                                 response_branches)

__all__ = ["HigherOrderSettings", "FULL_HIGHER", "QUICK_HIGHER", "compute_higher_order_constants",
           "degree3_constant", "degree4_constant"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class HigherOrderSettings:
    """What :func:`compute_higher_order_constants` runs (both discs of unit radius, innermost
    ring ``1e-5``, aspect 1.5)."""

    depths: tuple = (0.05, 0.04, 0.035, 0.03, 0.025, 0.02, 0.015)
    h_mins: tuple = (0.015, 0.02, 0.025)
    degree3_sectors: int = 8
    degree3_amplitudes: tuple = (0.005, 0.01)  # S (S R**2 at R = 1)
    degree4_sectors: int = 12
    degree4_amplitudes: tuple = (0.01,)  # S (S R**3 at R = 1)


FULL_HIGHER = HigherOrderSettings()
QUICK_HIGHER = HigherOrderSettings(depths=(0.05, 0.04, 0.03, 0.025, 0.02, 0.015), degree3_sectors=6,
                                   degree3_amplitudes=(0.01,), degree4_sectors=8)


def _disc(n_theta: int) -> QuarterDiscSpec:
    return QuarterDiscSpec(R=1.0, r_min=1e-5, n_theta=n_theta, aspect=1.5)


_SEED = QuarterDiscSpec(R=1.0, r_min=1e-3, n_theta=4, aspect=1.5)


def degree3_constant(branches, eps_c: float, a: float, dom: SulcusDomain, h_mins) -> dict:
    """``kappa_3`` per amplitude and lower depth from the degree-3 ``branches`` (clamped unit
    disc ``dom``; :class:`~inner.sulcus.far_field_response.ResponseBranches`)."""
    c1 = degree3_log_slope(a, eps_c)
    X1, X2 = disc_image_integrals(dom, eps_c)
    d0 = dirichlet_image_coefficients(dom, eps_c).d0
    h = np.array(branches.depths)
    rows = []
    for S in sorted({abs(s) for s in branches.eps}):
        y = branches.odd_shift(S) / (S * h**2)
        for hm in h_mins:
            c0 = disc_c0([(1.0, h, y)], c1, a, d0, 0.0, hm)
            rows.append({"amplitude": S, "h_min": hm, "c0": c0,
                         "kappa3": kappa3_from_disc(c0, c1, a, eps_c, X1, X2, 0.0),
                         "odd_over_S_h2": [float(v) for v in y]})
    return {"c1": c1, "disc_terms": {"X1": X1, "X2": X2, "d0": d0}, "fits": rows}


def degree4_constant(branches, eps_c: float, a: float, b: float, dom: SulcusDomain, h_mins) -> dict:
    """``lambda4`` per amplitude and lower depth from the degree-4 ``branches`` (unit disc
    ``dom``, arc transparent to the dipole)."""
    terms = degree4_disc_terms(dom, eps_c, a, b, 1.0)
    l4 = degree4_log_coefficient(b, eps_c)
    h = np.array(branches.depths)  # transparent arc: no image translation, h_in = h
    rows = []
    for S in sorted({abs(s) for s in branches.eps}):
        y = branches.odd_shift(S) / (S * h**2)
        for hm in h_mins:
            rows.append({"amplitude": S, **degree4_response_fit(h, y, l4, terms["P"], terms["Q_d"], hm),
                         "odd_over_S_h2": [float(v) for v in y]})
    return {"l4": l4, "disc_terms": terms, "fits": rows}


def _value_and_spread(rows: list, key: str, amplitude: float, h_min: float, extra: tuple = ()) -> tuple:
    """The value at (``amplitude``, ``h_min``) and its uncertainty: the largest deviation of the
    other rows (amplitudes, windows) and of the ``extra`` keys of that row."""
    ref = next(r for r in rows if r["amplitude"] == amplitude and r["h_min"] == h_min)
    v = float(ref[key])
    dev = [abs(float(r[key]) - v) for r in rows] + [abs(float(ref[k]) - v) for k in extra]
    return v, float(max(dev))


def compute_higher_order_constants(eps_c: float, a: float, b: float,
                                   settings: HigherOrderSettings = FULL_HIGHER, progress=None) -> dict:
    """Run both discs; returns ``kappa3``, ``lambda4``, their ``uncertainty``, the per-fit
    ``table`` and the settings and time (``seconds``). ``eps_c``, ``a``, ``b``: the inner
    constants the disc terms and the derived logarithms use (those computed just before)."""
    s = settings
    t0 = time.time()
    say = progress or (lambda m: log.info("%s", m))
    d3 = _disc(s.degree3_sectors)
    br3 = response_branches(d3, s.degree3_amplitudes, depths=s.depths, degree=3, eps_ref=None, seed_spec=_SEED,
                            progress=say)
    t3 = time.time() - t0
    deg3 = degree3_constant(br3, eps_c, a, SulcusDomain(d3), s.h_mins)
    d4 = _disc(s.degree4_sectors)
    br4 = response_branches(d4, s.degree4_amplitudes, depths=s.depths, degree=4, eps_ref=None, seed_spec=_SEED,
                            progress=say, transparent_a=a)
    deg4 = degree4_constant(br4, eps_c, a, b, SulcusDomain(d4), s.h_mins)
    k3, dk3 = _value_and_spread(deg3["fits"], "kappa3", max(s.degree3_amplitudes), min(s.h_mins))
    l4, dl4 = _value_and_spread(deg4["fits"], "lambda4", max(s.degree4_amplitudes), min(s.h_mins),
                                extra=("lambda4_P_free",))
    log.info("kappa_3 = %.3f +- %.2f, lambda4 = %.2f +- %.2f (%.0f s)", k3, dk3, l4, dl4, time.time() - t0)
    return {"kappa3": k3, "lambda4": l4, "uncertainty": {"kappa3": dk3, "lambda4": dl4},
            "table": {"degree3": {**deg3, "eps": {f"{k:+.6g}": list(v) for k, v in br3.eps.items()},
                                  "seconds": t3},
                      "degree4": {**deg4, "eps": {f"{k:+.6g}": list(v) for k, v in br4.eps.items()},
                                  "seconds": time.time() - t0 - t3},
                      "depths": list(s.depths), "settings": asdict(s)},
            "seconds": time.time() - t0}

"""One full slab simulation: nucleate, transfer, trace the branch both ways, fit ``alpha``.

Scaling: lengths by the reference slab thickness, stresses by the shear modulus; energies per
cell (half a period) unless said otherwise.

Expected runtime on one core: ``quick`` (~3e4 dofs) about 10-20 s, full resolution (~7e4
dofs, tip elements ~5e-7) about 25-60 s per branch (docs/performance.md).
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from outer.biot import eps_biot
from outer.errors import ConvergenceError, ParameterError
from outer.pattern import Pattern
from outer.validate import (check_bending_length, check_callable, check_choice, check_flag, check_instance,
                            check_int, check_modulus_ratio, check_real, check_segments, check_sequence,
                            check_simulation_period, check_strain, check_substrate_depth,
                            check_tip_depth, check_tip_element)

from .cell import CellState, SlabCell
from .branch import AlphaFit, branch_point, fit_alpha, fit_alpha_energy, nucleate, trace_depths, transfer
from .mesh import SlabMeshSpec
from .similarity import SimilarityPredictor
from ..core.newton import NewtonOptions

__all__ = ["SimulationSpec", "SimulationResult", "simulate"]

log = logging.getLogger(__name__)

@dataclass(frozen=True)
class SimulationSpec:
    """What to simulate and how finely; every field is checked here (:mod:`outer.validate`), so
    a spec that exists can be run.

    Parameters
    ----------
    support, L, faces
        The pattern: bottom support, reference period, ``'one'`` or ``'both'`` faces.
    quick
        Coarse meshes and fewer branch points (the CI setting).
    eps_nucleate
        Strain at which the crease is nucleated (default 0.37, or 0.36 for a free slab).
    h_fit
        Tip-depth range of the near-threshold fit (default: quick (0.012, 0.1), full
        (0.005, 0.1); the lower end keeps ``h >~ 100 r_min`` so that the tip is resolved).
    fit_order
        1: ``eps = eps_c + h**2/alpha``; 2 (default): with a ``c h**3`` correction (the O(h)
        relative corrections of the matching expansion, e.g. the outer field's shift of the
        surface at the tip, which is large for a free slab near flexural buckling).
    h_max
        Deepest point traced (for the bifurcation diagram), ``0 < h_max <= 1``, above the
        fit range's lower end.
    n_seg, r_min
        Fine-mesh resolution (defaults depend on ``quick``): ``n_seg`` even, ``2 <= n_seg <=
        256``; ``1e-8 <= r_min <= 0.1``.
    aspect
        Aspect ratio of the tip elements, ``0.1 <= aspect <= 10``.
    stability_every
        Count the unstable modes at every k-th point (0: never), ``0 <= stability_every <= 1000``.
    l_r
        Surface bending regularisation length (:mod:`inner.slab.bending`; 0: none, the mesh alone
        regularises the fold).
    substrate
        ``(R, D)``: a film on a substrate layer on a rigid base (``support='bonded'``,
        ``faces='one'``).
    loading
        ``'compression'`` or, with a substrate, ``'growth'``: the film grows by ``g = 1/(1 -
        eps)`` on an unstressed substrate (:class:`inner.slab.cell.SlabCell`); ``eps`` is then
        the film's strain and lengths are by the grown film's thickness.
    depth_strain
        ``'growth'`` only (and needed there): the film strain at which the substrate's depth
        is ``D`` (the cell is meshed in the grown film's frame, in which the unstressed
        substrate's depth is ``D (1 - depth_strain) / (1 - eps)``).
    """

    support: str = "sliding"
    L: float = 2.0
    faces: str = "one"
    quick: bool = False
    eps_nucleate: float | None = None
    h_fit: tuple | None = None
    fit_order: int = 2
    h_max: float = 0.25
    n_seg: int | None = None
    r_min: float | None = None
    aspect: float = 1.0
    stability_every: int = 0
    l_r: float = 0.0
    substrate: tuple | None = None  # (R, D): a film on a substrate (support 'bonded', faces 'one')
    loading: str = "compression"
    depth_strain: float | None = None

    def __post_init__(self):
        pattern = Pattern(self.support, self.L, self.faces)  # the support, faces and period rules
        set_ = functools.partial(object.__setattr__, self)
        set_("support", pattern.support)
        set_("faces", pattern.faces)
        set_("L", check_simulation_period(self.L))
        set_("quick", check_flag(self.quick, "quick"))
        if self.eps_nucleate is not None:
            set_("eps_nucleate", check_strain(self.eps_nucleate, "eps_nucleate"))
        if self.h_fit is not None:
            lo, hi = check_sequence(self.h_fit, "h_fit", check_tip_depth, length=2,
                                    what="tip depths (lo, hi)")
            if not lo < hi:
                raise ParameterError(f"h_fit = ({lo:g}, {hi:g}) must have lo < hi", parameter="h_fit")
            set_("h_fit", (lo, hi))
        set_("fit_order", check_int(self.fit_order, "fit_order", lo=1, hi=2,
                                    reason="1: eps_c + h**2/alpha; 2: with the c h**3 term"))
        set_("h_max", check_tip_depth(self.h_max, "h_max"))
        if not self.h_max > self.fit_range[0]:
            raise ParameterError(f"h_max = {self.h_max:g} must exceed the lower end of the fit "
                                 f"range, h = {self.fit_range[0]:g}", parameter="h_max")
        if self.n_seg is not None:
            set_("n_seg", check_segments(self.n_seg, "n_seg"))
        if self.r_min is not None:
            set_("r_min", check_tip_element(self.r_min, "r_min"))
        set_("aspect", check_real(self.aspect, "aspect", lo=0.1, hi=10.0,
                                  reason="the tip elements' aspect ratio"))
        set_("stability_every", check_int(self.stability_every, "stability_every", lo=0, hi=1000))
        set_("l_r", check_bending_length(self.l_r))
        if self.substrate is not None:
            if self.support != "bonded" or self.faces != "one":
                raise ParameterError("substrate = (R, D) is a film bonded to a substrate layer on a "
                                     "rigid base: it needs support = 'bonded' and faces = 'one', got "
                                     f"{self.support!r}, {self.faces!r}", parameter="substrate")
            R, D = check_sequence(self.substrate, "substrate", length=2, what="numbers (R, D)")
            set_("substrate", (check_modulus_ratio(R), check_substrate_depth(D)))
        set_("loading", check_choice(self.loading, "loading", ("compression", "growth")))
        if self.loading == "growth":
            if self.substrate is None:
                raise ParameterError("loading = 'growth' is a film growing on a substrate: give substrate "
                                     "= (R, D)", parameter="loading")
            if self.depth_strain is None:
                raise ParameterError("loading = 'growth' needs depth_strain, the film strain at which the "
                                     "substrate's depth is D", parameter="depth_strain")
            set_("depth_strain", check_strain(self.depth_strain, "depth_strain"))
        elif self.depth_strain is not None:
            raise ParameterError("depth_strain is for loading = 'growth' only", parameter="depth_strain")

    @property
    def cell_options(self) -> dict:
        """The :class:`inner.slab.cell.SlabCell` arguments of the problem beyond support, mesh
        and faces."""
        return {"substrate": self.substrate,
                "growth": self.depth_strain if self.loading == "growth" else None}

    @property
    def pattern(self) -> Pattern:
        """The simulated pattern (:class:`outer.pattern.Pattern`)."""
        return Pattern(self.support, self.L, self.faces)

    @property
    def eps_nuc(self) -> float:
        if self.eps_nucleate is not None:
            return float(self.eps_nucleate)
        return 0.36 if self.support == "free" else 0.37

    @property
    def fit_range(self) -> tuple:
        if self.h_fit is not None:
            return tuple(self.h_fit)
        return (0.012, 0.1) if self.quick else (0.005, 0.1)

    def fine_mesh(self) -> SlabMeshSpec:
        n_seg = self.n_seg or (6 if self.quick else 8)
        r_min = self.r_min or (1e-4 if self.quick else 1e-5)
        rb = r_min if self.faces == "both" else 0.05
        return SlabMeshSpec(L=self.L, r_min=r_min, r_min_bottom=rb, n_seg=n_seg, aspect=self.aspect)

    def nucleation_mesh(self) -> SlabMeshSpec:
        rb = 3e-3 if self.faces == "both" else 0.05
        return SlabMeshSpec(L=self.L, r_min=3e-3, r_min_bottom=rb, n_seg=4)

    def depth_grid(self) -> np.ndarray:
        """Tip depths ``q**-k`` commensurate with the fine mesh (``q`` its ring ratio), from
        half the fit range's lower end to ``h_max``: the mesh seen from the tip is then the
        same at every point, so the discretisation error of the crease is a constant offset
        of ``eps`` rather than noise in ``h`` (see :mod:`inner.slab.mesh`). (Steps of ``q**2``
        beyond the fit range, which the self-similar predictor converges as fast, save no
        measurable time: ``benchmarks/branch_choices.py``.)"""
        q = self.fine_mesh().ratio
        k_hi = int(np.floor(np.log(2.0 / self.fit_range[0]) / np.log(q)))
        k_lo = int(np.ceil(np.log(1.0 / self.h_max) / np.log(q)))
        return q ** -np.arange(k_lo, k_hi + 1, dtype=float)


@dataclass
class SimulationResult:
    """The traced branch (sorted by ``h``), the fit, and what produced them."""

    spec: SimulationSpec
    points: list
    fit: AlphaFit
    fit_energy: AlphaFit
    grid: np.ndarray
    cell: SlabCell = field(repr=False)
    states: dict = field(repr=False)
    seconds: float = 0.0
    n_dofs: int = 0
    tip_size: float = 0.0


def _settle(cell: SlabCell, st: CellState, rounds: int = 4, steps: int = 10, eta: float = 5.0,
            depth: float | None = None) -> CellState:
    """Bordered (depth-controlled, at ``depth`` or the state's own) solve of a freshly
    nucleated or re-regularised state; if it fails, relax with more damped steps at fixed
    ``eps`` and try again (a crease on the unstable part of a subcritical branch drifts slowly
    after the release)."""
    for k in range(rounds):
        try:
            return cell.solve(st, depth=cell.h(st) if depth is None else depth, options=NewtonOptions(max_iter=40))
        except ConvergenceError:
            if k == rounds - 1:
                raise
            for _ in range(steps):
                st = cell.solve(st, st.eps, eta=eta, z_prev=st.z)
            log.info("settling the nucleated crease: h = %.4f after %d more damped steps", cell.h(st), steps)
    raise AssertionError("unreachable")


def _switch_on_bending(spec: SimulationSpec, st: CellState, h0: float, fine: SlabCell, say) -> CellState:
    """Converge the transferred crease on the fine mesh; with ``l_r > 0`` first without the
    bending energy, then with ``l_r`` raised geometrically (factor 2) from about three tip
    elements to its value: the bending length sets the radius to which the fold rounds, so each
    step reshapes only the next scale out (switching ``l_r = 1e-3`` on at once inverts the tip
    elements)."""
    opt = NewtonOptions(max_iter=40)
    if spec.l_r == 0:
        return fine.solve(st, depth=h0, options=opt)
    st = SlabCell(spec.support, spec.fine_mesh(), spec.faces, **spec.cell_options).solve(
        st, depth=h0, options=opt)
    n = max(0, int(np.floor(np.log2(spec.l_r / (3 * fine.space.elem_h.min())))))
    for l_r in spec.l_r * 2.0 ** -np.arange(n, 0, -1):
        st = _settle(SlabCell(spec.support, spec.fine_mesh(), spec.faces, l_r=float(l_r),
                              **spec.cell_options), st, depth=h0)
        say(f"bending switched on: l_r = {l_r:.2e}, eps = {st.eps:.6f}")
    return _settle(fine, st, depth=h0)


def simulate(spec: SimulationSpec, progress=None, on_point=None) -> SimulationResult:
    """Run the branch of ``spec``; ``progress(message)`` is called after each stage/point and
    ``on_point(point)`` with each converged branch point as it is found (in the order traced:
    down from the nucleated depth, then up), so that a caller can save the branch as it grows.
    The arguments are checked before any work."""
    check_instance(spec, "spec", SimulationSpec)
    check_callable(progress, "progress")
    check_callable(on_point, "on_point")
    t_start = time.perf_counter()
    say = progress or (lambda m: None)
    tap = on_point or (lambda p: None)
    coarse = SlabCell(spec.support, spec.nucleation_mesh(), spec.faces, **spec.cell_options)
    say(f"nucleating on the coarse mesh ({coarse.n_dofs} dofs) at eps = {spec.eps_nuc}")
    st = nucleate(coarse, spec.eps_nuc, ell=0.08, n_push=10, n_hold=2, n_release=6, n_relax=4)
    st = _settle(coarse, st)
    h0 = coarse.h(st)
    fine = SlabCell(spec.support, spec.fine_mesh(), spec.faces, l_r=spec.l_r, **spec.cell_options)
    say(f"creased: h = {h0:.4f}, eps = {st.eps:.5f}; transfer to the fine mesh ({fine.n_dofs} dofs, "
        f"smallest element {fine.space.elem_h.min():.2e})")
    grid = spec.depth_grid()
    i0 = int(np.argmin(np.abs(np.log(grid / h0))))
    # the transferred crease converged directly at the nearest grid depth (the continuation's
    # steps are then powers of the ring ratio from the start: inner.slab.similarity)
    t0 = time.perf_counter()
    start = _switch_on_bending(spec, transfer(st, coarse, fine, depth=float(grid[i0])), float(grid[i0]), fine, say)
    first = branch_point(fine, start, time.perf_counter() - t0, spec.stability_every > 0)
    say(f"h={first.h:.5f} eps={first.eps:.6f} dE={first.energy_excess:.3e} its={first.iterations}")
    tap(first)
    predictor = SimilarityPredictor(fine)
    down_p, down_s = trace_depths(fine, start, grid[i0 + 1:], spec.stability_every, say,
                                  stop=lambda p, st: tap(p) and False, predictor=predictor)
    down_p, down_s = [first] + down_p, [start] + down_s
    eps_max = eps_biot()  # beyond Biot's strain the flat reference itself is unstable
    below = next((st for p, st in zip(down_p, down_s) if p.h < grid[i0] * (1 - 1e-12)), None)
    up_p, up_s = trace_depths(fine, start, grid[:i0][::-1], spec.stability_every, say, strict=False,
                              stop=lambda p, st: tap(p) or p.eps >= eps_max, prev=below,
                              predictor=predictor)
    pts = down_p[::-1] + up_p
    sts = down_s[::-1] + up_s
    on_grid = [p for p in pts if np.min(np.abs(np.log(grid / p.h))) < 1e-9]
    fit = fit_alpha([p.h for p in on_grid], [p.eps for p in on_grid], *spec.fit_range, order=spec.fit_order)
    say(f"alpha_fe = {fit.alpha:.4f} +- {fit.alpha_stderr:.1e}, eps_c_fe = {fit.eps_c:.5f}")
    fit_e = fit_alpha_energy([p.h for p in on_grid], [p.eps_energy_zero for p in on_grid], *spec.fit_range,
                             order=spec.fit_order)
    say(f"energy route: alpha_fe = {fit_e.alpha:.4f} +- {fit_e.alpha_stderr:.1e}, eps_c_fe = {fit_e.eps_c:.5f}")
    keep = {}
    for target in (spec.fit_range[1], 0.5 * (spec.fit_range[1] + spec.h_max), spec.h_max):
        i = int(np.argmin([abs(p.h - target) for p in pts]))
        keep[round(pts[i].h, 6)] = sts[i]
    return SimulationResult(spec=spec, points=pts, fit=fit, fit_energy=fit_e, grid=grid, cell=fine, states=keep,
                            seconds=time.perf_counter() - t_start, n_dofs=int(fine.n_dofs),
                            tip_size=float(fine.space.elem_h.min()))

"""Plane-strain incompressible neo-Hookean solid, mixed u-p, on the Q2/P1disc space.

Scaling: shear modulus 1; reference coordinates; lengths in the mesh's unit.

Notes
-----
With total displacement ``u`` (``x = X + u``), ``F = I + grad u`` and pressure ``p``, the
mixed energy is

    Pi(u, p) = int W(F) - p (det F - 1) dX,   W = 1/2 (|F|^2 - 2),

whose stationarity gives the nominal stress ``S = F - p cof F`` (``div S = 0``) and the
constraint ``det F = 1`` (weakly, against the P1disc pressures). In 2D ``cof F`` is *linear*
in ``F``: ``(cof G)_ij = e_ik e_jl G_kl`` with ``e = [[0, 1], [-1, 0]]``, so the tangent is

    K_uu[a i, b k] = int delta_ik (grad phi_a . grad phi_b) - p e_ik (grad phi_a x grad phi_b),
    K_up[a i, m]   = - int (cof F)_ij d_j phi_a psi_m,

independent of ``F`` in the ``uu`` block. All kernels are vectorised over elements and
quadrature points (einsum), then scattered into a fixed pattern.

An optional :class:`inner.bending.SurfaceBending` adds its quadratic surface energy to
``Pi``, the residual and the tangent (its constant matrix joins the fixed pattern).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from outer.fe.assembly import FixedPattern
from outer.fe.space import MixedSpace

from .bending import SurfaceBending

__all__ = ["NeoHookeMixed", "cof2", "det2"]

_E = np.array([[0.0, 1.0], [-1.0, 0.0]])


def cof2(F: np.ndarray) -> np.ndarray:
    """Cofactor of 2x2 tensors stored as (2, 2, ...)."""
    return np.stack([np.stack([F[1, 1], -F[1, 0]]), np.stack([-F[0, 1], F[0, 0]])])


def det2(F: np.ndarray) -> np.ndarray:
    """Determinant of 2x2 tensors stored as (2, 2, ...)."""
    return F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]


@dataclass
class NeoHookeMixed:
    """Energy, residual and tangent of the mixed neo-Hookean problem on a :class:`MixedSpace`.

    The state vector ``z`` holds ``u`` (interleaved) then ``p``; see :class:`MixedSpace`.
    """

    space: MixedSpace
    bending: SurfaceBending | None = None
    modulus: np.ndarray | None = None  # shear modulus per element (default 1 everywhere)
    pattern: FixedPattern = field(init=False, repr=False)
    mu: np.ndarray = field(init=False, repr=False)  # the per-element modulus used

    def __post_init__(self):
        s = self.space
        self.pattern = FixedPattern(s.dofs, s.n, None if self.bending is None else self.bending.matrix)
        self._D = np.einsum("eajq,ebjq,eq->eab", s.dphi, s.dphi, s.dx)
        self.mu = np.ones(s.dx.shape[0]) if self.modulus is None else np.asarray(self.modulus, float)
        self._cross = (
            np.einsum("eaq,ebq->eabq", s.dphi[:, :, 0], s.dphi[:, :, 1])
            - np.einsum("eaq,ebq->eabq", s.dphi[:, :, 1], s.dphi[:, :, 0])
        )

    # ---------------------------------------------------------------- pointwise fields
    def fields(self, z: np.ndarray):
        """``F`` (2, 2, nel, nq) and ``p`` (nel, nq) at quadrature points."""
        F = self.space.grad_u(z)
        F[0, 0] += 1.0
        F[1, 1] += 1.0
        return F, self.space.pressure(z)

    def energy_density(self, z: np.ndarray) -> np.ndarray:
        """``W(F) - p (J - 1)`` at quadrature points."""
        F, p = self.fields(z)
        return 0.5 * self.mu[:, None] * (np.einsum("ijeq,ijeq->eq", F, F) - 2.0) - p * (det2(F) - 1.0)

    def energy(self, z: np.ndarray) -> float:
        """Mixed energy ``Pi(u, p)`` (with the surface bending energy, if any)."""
        return float(np.sum(self.energy_density(z) * self.space.dx)) + self.bending_energy(z)

    def residual_scale(self) -> np.ndarray:
        """Natural size of each residual entry (:meth:`MixedSpace.dof_scale`); on nodes where a
        surface bending energy is stiffer than the bulk (element size ``h_n < l_r``) the force
        scale is the bending one, larger by ``(l_r / h_n)**3`` (its round-off floor in the
        residual grows by the same factor)."""
        s = self.space.dof_scale()
        if self.bending is not None:
            nh = self.space.node_h
            boost = np.maximum(1.0, (self.bending.l_r / nh) ** 3)
            on = np.zeros(nh.size, bool)
            for f in self.bending.faces:
                on[np.asarray(f, int)] = True
            s[: self.space.n_u] *= np.repeat(np.where(on, boost, 1.0), 2)
        return s

    def bending_energy(self, z: np.ndarray) -> float:
        """The surface bending energy (0 without a :class:`SurfaceBending`)."""
        return 0.0 if self.bending is None else self.bending.energy(z)

    # ---------------------------------------------------------------- residual, tangent
    def residual(self, z: np.ndarray) -> np.ndarray:
        """Gradient of ``Pi``: ``[int S : grad du ; -int (J - 1) dp]``."""
        s = self.space
        F, p = self.fields(z)
        S = self.mu[:, None] * F - p * cof2(F)
        ru = np.einsum("ijeq,eajq,eq->eai", S, s.dphi, s.dx).reshape(-1, 18)
        rp = -np.einsum("eq,ekq,eq->ek", det2(F) - 1.0, s.psi, s.dx)
        r = self.pattern.assemble_vector(np.hstack([ru, rp]))
        return r if self.bending is None else r + self.bending.residual(z)

    def element_tangents(self, z: np.ndarray) -> np.ndarray:
        """Element tangent matrices (nel, 21, 21)."""
        s = self.space
        F, p = self.fields(z)
        nel = F.shape[2]
        cp = np.einsum("eabq,eq->eab", self._cross, p * s.dx)
        kuu = np.einsum("ik,eab->eaibk", np.eye(2), self.mu[:, None, None] * self._D) - np.einsum(
            "ik,eab->eaibk", _E, cp)
        kup = -np.einsum("ijeq,eajq,emq,eq->eaim", cof2(F), s.dphi, s.psi, s.dx)
        ke = np.zeros((nel, 21, 21))
        ke[:, :18, :18] = kuu.reshape(nel, 18, 18)
        ke[:, :18, 18:] = kup.reshape(nel, 18, 3)
        ke[:, 18:, :18] = np.transpose(ke[:, :18, 18:], (0, 2, 1))
        return ke

    def tangent(self, z: np.ndarray) -> sp.csr_matrix:
        """Hessian of ``Pi`` in the fixed pattern (symmetric, indefinite)."""
        return self.pattern.assemble(self.element_tangents(z))

    def laplacian(self) -> sp.csr_matrix:
        """Vector Laplacian ``int grad du : grad dv`` on the u dofs, in the same pattern."""
        nel = self._D.shape[0]
        ke = np.zeros((nel, 21, 21))
        ke[:, :18, :18] = np.einsum("ik,eab->eaibk", np.eye(2), self._D).reshape(nel, 18, 18)
        return self.pattern.assemble(ke, with_extra=False)

    def min_det(self, z: np.ndarray) -> float:
        """Smallest ``det F`` over quadrature points (inversion check)."""
        F, _ = self.fields(z)
        return float(det2(F).min())

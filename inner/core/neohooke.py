"""Plane-strain incompressible neo-Hookean solid, mixed u-p, on the Q2/P1disc space.

Scaling: shear modulus 1; reference coordinates; lengths in the mesh's unit.

Notes
-----
With total displacement ``u`` (``x = X + u``), ``F = I + grad u`` and pressure ``p``, the
mixed energy is::

    Pi(u, p) = int W(F) - p (det F - 1) dX,   W = 1/2 (|F|^2 - 2),

whose stationarity gives the nominal stress ``S = F - p cof F`` (``div S = 0``) and the
constraint ``det F = 1`` (weakly, against the P1disc pressures). In 2D ``cof F`` is *linear*
in ``F``: ``(cof G)_ij = e_ik e_jl G_kl`` with ``e = [[0, 1], [-1, 0]]``, so the tangent is

    K_uu[a i, b k] = int delta_ik (grad phi_a . grad phi_b) - p e_ik (grad phi_a x grad phi_b),
    K_up[a i, m]   = - int (cof F)_ij d_j phi_a psi_m,

independent of ``F`` in the ``uu`` block. All kernels are vectorised over elements and
quadrature points (einsum), then scattered into a fixed pattern.

An optional quadratic surface energy (a :class:`SurfaceEnergy`, e.g. the slab's
:class:`inner.slab.bending.SurfaceBending`) adds to ``Pi``, the residual and the tangent (its
constant matrix joins the fixed pattern).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import scipy.sparse as sp

from outer.fe.assembly import FixedPattern
from outer.fe.space import MixedSpace
from outer.incremental import cofactor as cof2  # the 2D cofactor, linear in F

__all__ = ["NeoHookeMixed", "SurfaceEnergy", "det2"]

_E = np.array([[0.0, 1.0], [-1.0, 0.0]])


def det2(F: np.ndarray) -> np.ndarray:
    """Determinant of 2x2 tensors stored as (2, 2, ...)."""
    return F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]


class SurfaceEnergy(Protocol):
    """A quadratic energy ``1/2 x^T B x`` of the deformed positions of some faces' nodes.

    ``l_r`` is its length scale and ``faces`` the node arrays it acts on (they set the residual
    scale of :meth:`NeoHookeMixed.residual_scale`); ``matrix`` is the constant ``B``.
    """

    l_r: float
    faces: tuple
    matrix: sp.csr_matrix

    def energy(self, z: np.ndarray) -> float: ...

    def residual(self, z: np.ndarray) -> np.ndarray: ...


@dataclass
class NeoHookeMixed:
    """Energy, residual and tangent of the mixed neo-Hookean problem on a :class:`MixedSpace`.

    The state vector ``z`` holds ``u`` (interleaved) then ``p``; see :class:`MixedSpace`.
    """

    space: MixedSpace
    bending: SurfaceEnergy | None = None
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
        """The surface energy (0 without one)."""
        return 0.0 if self.bending is None else self.bending.energy(z)

    # ---------------------------------------------------------------- residual, tangent
    def residual(self, z: np.ndarray) -> np.ndarray:
        """Gradient of ``Pi``: ``[int S : grad du ; -int (J - 1) dp]``."""
        s = self.space
        F, p = self.fields(z)
        S = self.mu[:, None] * F - p * cof2(F)
        # batched products (2.3-2.6x the three-operand einsums at 2e5 dofs, same to 3e-16):
        # ru[e, a, i] = sum_(j q) dphi[e, a, j q] (S dx)[e, j q, i]; rp = -psi ((J - 1) dx)
        nel, nq = p.shape
        Sdx = (S * s.dx).transpose(2, 1, 3, 0).reshape(nel, 2 * nq, 2)
        ru = (s.dphi.reshape(nel, 9, 2 * nq) @ Sdx).reshape(nel, 18)
        rp = -(s.psi @ ((det2(F) - 1.0) * s.dx)[:, :, None])[:, :, 0]
        r = self.pattern.assemble_vector(np.hstack([ru, rp]))
        return r if self.bending is None else r + self.bending.residual(z)

    def element_tangents(self, z: np.ndarray) -> np.ndarray:
        """Element tangent matrices (nel, 21, 21).

        Written block by block into the element matrices: the ``uu`` block interleaves the
        components, ``K[2a+i, 2b+k] = delta_ik D_ab - e_ik C_ab`` with
        ``C_ab = int p (grad phi_a x grad phi_b)``, and ``K_up`` is one batched product per
        component, ``-(sum_j cof(F)_ij d_j phi_a) (psi_m dx)`` over quadrature points.
        """
        s = self.space
        F, p = self.fields(z)
        nel, nq = p.shape
        cp = (self._cross.reshape(nel, 81, nq) @ (p * s.dx)[:, :, None]).reshape(nel, 9, 9)
        wt = (s.psi * s.dx[:, None, :]).transpose(0, 2, 1)  # (nel, nq, 3)
        d1, d2 = s.dphi[:, :, 0], s.dphi[:, :, 1]  # (nel, 9, nq)
        ke = np.empty((nel, 21, 21))
        muD = self._D if self.modulus is None else self.mu[:, None, None] * self._D
        ke[:, 0:18:2, 0:18:2] = muD  # e_00 = e_11 = 0
        ke[:, 1:18:2, 1:18:2] = muD
        ke[:, 0:18:2, 1:18:2] = -cp  # e_01 = 1
        ke[:, 1:18:2, 0:18:2] = cp  # e_10 = -1
        # cof F = [[F11, -F10], [-F01, F00]]
        ke[:, 0:18:2, 18:] = (d2 * F[1, 0][:, None] - d1 * F[1, 1][:, None]) @ wt
        ke[:, 1:18:2, 18:] = (d1 * F[0, 1][:, None] - d2 * F[0, 0][:, None]) @ wt
        ke[:, 18:, :18] = ke[:, :18, 18:].transpose(0, 2, 1)
        ke[:, 18:, 18:] = 0.0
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

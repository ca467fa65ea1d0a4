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

*A reference that moves with the strain* (:class:`MovingReference`): elements whose stress-free
state is ``Y = A X``, ``A = diag(lam, 1/lam)``, ``lam = 1 - eps`` (the unstressed substrate of a
grown film, seen from the grown film's frame, :mod:`outer.growth`). Their elastic deformation is
``F A**-1`` (``det A = 1``: the constraint is unchanged), so

    W = mu/2 (tr(F B F^T) - 2),   B = A**-1 A**-T = diag(b_1, b_2) = diag(lam**-2, lam**2),

``S_ij = mu b_j F_ij - p cof(F)_ij`` and ``K_uu[a i, b k] = delta_ik mu sum_j b_j int d_j phi_a
d_j phi_b``. The strain then enters the equations themselves, not only the prescribed values:
the methods take ``eps``, and :meth:`NeoHookeMixed.strain_residual` and
:meth:`NeoHookeMixed.strain_energy` are the partial derivatives at fixed ``z`` (zero without a
moving reference) that the bordered Newton and the energy slope add.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import scipy.sparse as sp

from outer.fe.assembly import FixedPattern
from outer.fe.space import MixedSpace
from outer.incremental import cofactor as cof2  # the 2D cofactor, linear in F

__all__ = ["NeoHookeMixed", "MovingReference", "SurfaceEnergy", "det2"]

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


@dataclass(frozen=True)
class MovingReference:
    """The elements (a boolean mask) whose stress-free state is ``Y = A(eps) X`` (module notes)."""

    elements: np.ndarray

    @staticmethod
    def tensor(eps: float) -> np.ndarray:
        """``(b_1, b_2) = (lam**-2, lam**2)``."""
        lam = 1.0 - eps
        return np.array([lam**-2, lam**2])

    @staticmethod
    def tensor_derivative(eps: float) -> np.ndarray:
        """``d(b_1, b_2)/d eps = (2 lam**-3, -2 lam)``."""
        lam = 1.0 - eps
        return np.array([2.0 * lam**-3, -2.0 * lam])


@dataclass
class NeoHookeMixed:
    """Energy, residual and tangent of the mixed neo-Hookean problem on a :class:`MixedSpace`.

    The state vector ``z`` holds ``u`` (interleaved) then ``p``; see :class:`MixedSpace`.
    """

    space: MixedSpace
    bending: SurfaceEnergy | None = None
    modulus: np.ndarray | None = None  # shear modulus per element (default 1 everywhere)
    reference: MovingReference | None = None  # elements whose reference moves with eps
    pattern: FixedPattern = field(init=False, repr=False)
    mu: np.ndarray = field(init=False, repr=False)  # the per-element modulus used

    def __post_init__(self):
        s = self.space
        self.pattern = FixedPattern(s.dofs, s.n, None if self.bending is None else self.bending.matrix)
        self._D = np.einsum("eajq,ebjq,eq->eab", s.dphi, s.dphi, s.dx)
        if self.reference is not None:  # int d_j phi_a d_j phi_b for j = 1, 2, on the moving elements
            m = np.asarray(self.reference.elements, bool)
            self._moving = m
            self._Dj = [np.einsum("eaq,ebq,eq->eab", s.dphi[m, :, j], s.dphi[m, :, j], s.dx[m]) for j in (0, 1)]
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

    def _b(self, eps: float | None) -> np.ndarray | None:
        """``(b_1, b_2)`` of the moving elements at ``eps`` (None without a moving reference)."""
        if self.reference is None:
            return None
        if eps is None:
            raise ValueError("a model with a moving reference needs the strain eps")
        return self.reference.tensor(eps)

    def energy_density(self, z: np.ndarray, eps: float | None = None) -> np.ndarray:
        """``W(F) - p (J - 1)`` at quadrature points."""
        F, p = self.fields(z)
        FF = np.einsum("ijeq,ijeq->eq", F, F)
        b = self._b(eps)
        if b is not None:
            m = self._moving
            FF[m] = b[0] * (F[0, 0][m] ** 2 + F[1, 0][m] ** 2) + b[1] * (F[0, 1][m] ** 2 + F[1, 1][m] ** 2)
        return 0.5 * self.mu[:, None] * (FF - 2.0) - p * (det2(F) - 1.0)

    def energy(self, z: np.ndarray, eps: float | None = None) -> float:
        """Mixed energy ``Pi(u, p)`` (with the surface bending energy, if any)."""
        return float(np.sum(self.energy_density(z, eps) * self.space.dx)) + self.bending_energy(z)

    def strain_energy(self, z: np.ndarray, eps: float) -> float:
        """``dPi/d eps`` at fixed ``z``: ``int mu/2 tr(F dB F^T)`` over the moving elements (0
        without them)."""
        if self.reference is None:
            return 0.0
        F, _ = self.fields(z)
        m, db = self._moving, self.reference.tensor_derivative(eps)
        dens = db[0] * (F[0, 0][m] ** 2 + F[1, 0][m] ** 2) + db[1] * (F[0, 1][m] ** 2 + F[1, 1][m] ** 2)
        return float(np.sum(0.5 * self.mu[m, None] * dens * self.space.dx[m]))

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
    def _stress_scale(self, F: np.ndarray, b) -> np.ndarray:
        """``mu b_j F_ij`` (the neo-Hookean part of ``S``; ``b = 1`` off the moving elements)."""
        SF = self.mu[:, None] * F
        if b is not None:
            m = self._moving
            for j in (0, 1):
                SF[:, j, m] *= b[j]
        return SF

    def residual(self, z: np.ndarray, eps: float | None = None) -> np.ndarray:
        """Gradient of ``Pi``: ``[int S : grad du ; -int (J - 1) dp]``."""
        s = self.space
        F, p = self.fields(z)
        S = self._stress_scale(F, self._b(eps)) - p * cof2(F)
        # batched products (2.3-2.6x the three-operand einsums at 2e5 dofs, same to 3e-16):
        # ru[e, a, i] = sum_(j q) dphi[e, a, j q] (S dx)[e, j q, i]; rp = -psi ((J - 1) dx)
        nel, nq = p.shape
        Sdx = (S * s.dx).transpose(2, 1, 3, 0).reshape(nel, 2 * nq, 2)
        ru = (s.dphi.reshape(nel, 9, 2 * nq) @ Sdx).reshape(nel, 18)
        rp = -(s.psi @ ((det2(F) - 1.0) * s.dx)[:, :, None])[:, :, 0]
        r = self.pattern.assemble_vector(np.hstack([ru, rp]))
        return r if self.bending is None else r + self.bending.residual(z)

    def strain_residual(self, z: np.ndarray, eps: float) -> np.ndarray | None:
        """``dR/d eps`` at fixed ``z``: ``int mu dB_j F_ij d_j phi_a`` over the moving elements
        (None without them: the residual does not depend on ``eps`` itself)."""
        if self.reference is None:
            return None
        s = self.space
        F, _ = self.fields(z)
        m, db = self._moving, self.reference.tensor_derivative(eps)
        S = np.zeros_like(F)
        for j in (0, 1):
            S[:, j, m] = db[j] * self.mu[m, None] * F[:, j, m]
        nel, nq = s.dx.shape
        Sdx = (S * s.dx).transpose(2, 1, 3, 0).reshape(nel, 2 * nq, 2)
        ru = (s.dphi.reshape(nel, 9, 2 * nq) @ Sdx).reshape(nel, 18)
        return self.pattern.assemble_vector(np.hstack([ru, np.zeros((nel, 3))]))

    def element_tangents(self, z: np.ndarray, eps: float | None = None) -> np.ndarray:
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
        b = self._b(eps)
        if b is not None:
            m = self._moving
            muD = muD.copy()
            muD[m] = self.mu[m, None, None] * (b[0] * self._Dj[0] + b[1] * self._Dj[1])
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

    def tangent(self, z: np.ndarray, eps: float | None = None) -> sp.csr_matrix:
        """Hessian of ``Pi`` in the fixed pattern (symmetric, indefinite)."""
        return self.pattern.assemble(self.element_tangents(z, eps))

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

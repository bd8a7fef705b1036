"""Full-model reference: the E/T rigid body and its mounts assembled into the FE
model and solved without modal truncation (the paper's NASTRAN column of Table 2).

DOFs: the structure's N DOFs, then the engine's x_cg (3) and θ_cg (3). Each
mount is a zero-length spring between the engine point ``cg + offset`` and the
structure node of its attach point, with the relative displacement of Eq. (1)
minus the foundation displacement (Eq. 3): ``B = [−I at the node, I, T]``.

Damping: modal, ζ = ``system.modal_damping_ratio`` on every coupled mode of
the full model, i.e. Eq. (14) applied to the full model — the same damping
model as `simmount.response.harmonic_response(..., damping="modal")` applies to
the reduced system of Eq. (11), so both sides compare like with like.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from ..excitation import Unbalance, crank_speed, engine_load_shape, excitation_frequency, second_order_force
from ..kinematics import transformation_matrix
from ..model import MountSystem
from ..response import modal_frf
from .eigen import lowest_modes
from .frame import StructureModel

#: Largest model for which the forced response uses all modes (dense eigh).
FULL_SOLVE_LIMIT = 6000


@dataclass(frozen=True)
class FullModel:
    """Structure + engine + mounts, one sparse system.

    Attributes
    ----------
    fe : StructureModel
    system : MountSystem
        Engine, mounts and modal damping ratio (its foundation is not used).
    k, m : scipy.sparse.csr_matrix, shape (N + 6, N + 6)
    mount_b : ndarray, shape (n_mounts, 3, N + 6)
        Relative mount displacement x_m − x_mc per DOF vector.
    mount_k : ndarray, shape (n_mounts, 3, 3)
        Mount stiffness in vehicle axes [N/m].
    """

    fe: StructureModel
    system: MountSystem
    k: sp.csr_matrix
    m: sp.csr_matrix
    mount_b: np.ndarray
    mount_k: np.ndarray

    @property
    def n_dof(self) -> int:
        return int(self.k.shape[0])

    def coupled_freq_hz(self, n: int = 30) -> np.ndarray:
        """Lowest ``n`` natural frequencies of the coupled full model [Hz], shape (n,)."""
        return lowest_modes(self.k, self.m, n)[0]

    @cached_property
    def _all_modes(self) -> tuple:
        if self.n_dof > FULL_SOLVE_LIMIT:
            raise ValueError(
                f"full model has {self.n_dof} DOFs > {FULL_SOLVE_LIMIT}: forced response needs all modes; "
                "use a coarser mesh (elements_per_member)"
            )
        lam, u = scipy.linalg.eigh(self.k.toarray(), self.m.toarray(), check_finite=False)
        return np.sqrt(np.clip(lam, 0.0, None)), u

    def _engine_load(self, f6: np.ndarray) -> np.ndarray:
        load = np.zeros(self.n_dof)
        load[-6:] = f6
        return load

    def mount_forces(self, f6: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Forces transmitted to the structure for an engine load ``f6 e^{iΩt}``.

        Parameters
        ----------
        f6 : ndarray, shape (6,)
            (F_x, F_y, F_z [N], M_x, M_y, M_z [N m]) at the E/T CG.
        omega : ndarray, shape (S,)
            [rad/s].

        Returns
        -------
        ndarray, shape (n_mounts, 3, S), complex [N], vehicle axes.
        """
        wn, u = self._all_modes
        nm = self.mount_b.shape[0]
        out = self.mount_b.reshape(3 * nm, -1)
        zeta = np.full(wn.shape, self.system.modal_damping_ratio)
        defl = modal_frf(out, u, wn, zeta, self._engine_load(f6), np.asarray(omega, float)).reshape(nm, 3, -1)
        return np.einsum("mij,mjs->mis", self.mount_k, defl)

    def force_transmissibility(self, freq_hz, mount: str = "mount2", direction=(0.0, 0.0, 1.0)) -> np.ndarray:
        """|mount force| / |F| for a unit force at the E/T CG (Fig. 4), shape (S,).

        Same definition as `simmount.response.force_transmissibility` (magnitude
        √Σ|f_k|² of the force vector) with modal damping.
        """
        f6 = np.zeros(6)
        f6[:3] = direction
        i = self.system.mount_names.index(mount)
        f = self.mount_forces(f6, 2 * np.pi * np.atleast_1d(np.asarray(freq_hz, float)))[i]
        return np.sqrt(np.sum(np.abs(f) ** 2, axis=0))

    def unbalance_mount_forces(self, unbalance: Unbalance, speed_rpm) -> np.ndarray:
        """Transmitted forces for the 2nd-order unbalance, Eqs. (12)–(13).

        Returns
        -------
        ndarray, shape (n_mounts, 3, S), complex [N]
        """
        speed_rpm = np.atleast_1d(np.asarray(speed_rpm, float))
        amp = second_order_force(unbalance, crank_speed(speed_rpm))
        f = self.mount_forces(engine_load_shape(unbalance), excitation_frequency(speed_rpm))
        return f * amp[None, None, :]


def full_model(fe: StructureModel, system: MountSystem, tol_m: float = 1e-3) -> FullModel:
    """Assemble engine and mounts into the structure model.

    Parameters
    ----------
    fe : StructureModel
        Must have an attach point named after every mount's ``foundation_point``.
    system : MountSystem
    tol_m : float
        Largest allowed distance between a mount's engine point (cg + offset) and
        its attach point [m] (zero-length mounts).

    Raises
    ------
    KeyError
        A mount's foundation point is not an attach point of ``fe``.
    ValueError
        A mount's engine point is off its attach point by more than ``tol_m``.
    """
    n = fe.n_dof
    ntot = n + 6
    rows, cols, vals = [], [], []
    bs, ks = [], []
    for mt in system.mounts:
        if mt.foundation_point not in fe.attach_names:
            raise KeyError(f"structure has no attach point {mt.foundation_point!r} for mount {mt.name!r}")
        i = fe.attach_names.index(mt.foundation_point)
        p_eng = system.engine.cg + mt.offset
        if np.linalg.norm(p_eng - fe.attach_points[i]) > tol_m:
            raise ValueError(f"mount {mt.name!r}: engine point {p_eng} is not at attach point {fe.attach_points[i]}")
        dofs = np.concatenate([fe.attach_dofs[i], n + np.arange(6)])
        g = np.hstack([-np.eye(3), np.eye(3), transformation_matrix(mt.offset)])
        kk = mt.stiffness_matrix()
        ke = g.T @ kk @ g
        rr, cc = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        vals.append(ke.ravel())
        b = np.zeros((3, ntot))
        b[:, dofs] = g
        bs.append(b)
        ks.append(kk)
    kmount = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(ntot, ntot))
    k = sp.block_diag([fe.k, sp.csr_matrix((6, 6))]).tocsr() + kmount
    m = sp.block_diag([fe.m, sp.csr_matrix(system.engine.mass_matrix())]).tocsr()
    return FullModel(fe, system, k.tocsr(), m.tocsr(), np.array(bs), np.array(ks))
